// SPDX-License-Identifier: Apache-2.0
// The loop model of the z force loop (docs/control.md, "Loop model"): prints gain / phase / modulus margins of the
// hybrid gains (K_f 1, B_f 30, K_i 3) and of the report's eq. 8 gains over contact stiffness and plant timing,
// asserts the margins the hybrid gains were chosen for, and checks the frequency-domain prediction against the
// same loop simulated in the time domain (the critical gain, the oscillation frequency at it, stable/unstable).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "force_loop_model.hpp"

namespace hfpc::test {
namespace {

struct Timing {
  const char* name;
  int delay_cycles;
  double torque_tau_s;
  double sensor_rate_Hz;
};
// Nominal realistic plant (1 cycle, 1 ms, 500 Hz), the sweep's worst (2 cycles, 3 ms, 100 Hz) and best corners.
constexpr Timing kNominal{"nominal", 1, 0.001, 500.0};
constexpr Timing kWorst{"worst", 2, 0.003, 100.0};
constexpr Timing kBest{"best", 0, 0.0005, 1000.0};

ForceLoopParams params(double k_e, double K_f, double B_f, double K_i, const Timing& timing) {
  ForceLoopParams p;
  p.k_e_N_m = k_e;
  p.K_f = K_f;
  p.B_f = B_f;
  p.K_i = K_i;
  p.command_delay_cycles = timing.delay_cycles;
  p.torque_time_constant_s = timing.torque_tau_s;
  p.sensor_rate_Hz = timing.sensor_rate_Hz;
  return p;
}

LoopMargins print_margins(const char* label, const ForceLoopParams& p, const char* timing) {
  const LoopMargins m = LoopAnalysis(p).margins();
  std::printf("%-22s %-8s k_e %6.0f N/m: %s  GM %5.2f (%5.1f dB)  PM %5.1f deg  |1+L|min %.2f  wc %6.1f rad/s\n", label,
              timing, p.k_e_N_m, m.unstable_poles == 0 ? "stable  " : "UNSTABLE", m.gain_margin,
              20.0 * std::log10(m.gain_margin), m.phase_margin_deg, m.modulus_margin, m.crossover_rad_s);
  return m;
}

TEST(ForceLoopModel, HybridGainsKeepTheirMarginsFrom300To10000NPerM) {
  for (const Timing& timing : {kNominal, kBest, kWorst}) {
    for (double k_e : {300.0, 700.0, 1500.0, 3000.0, 10000.0}) {
      const LoopMargins m = print_margins("hybrid 1 / 30 / 3", params(k_e, 1.0, 30.0, 3.0, timing), timing.name);
      EXPECT_EQ(m.unstable_poles, 0) << timing.name << " " << k_e;
      if (std::string(timing.name) != kWorst.name || k_e <= 3000.0) {
        // The sweep's range (worst timing up to 3000 N/m) and the nominal plant up to the stiff tool.
        EXPECT_GE(m.gain_margin, 2.0) << timing.name << " " << k_e;
        EXPECT_GE(m.phase_margin_deg, 20.0) << timing.name << " " << k_e;
      }
    }
  }
}

TEST(ForceLoopModel, OscillationDampingKeepsTheLoopStable) {
  // The oscillation monitor raises B_f to 60 times the gain scale (docs/control.md, "Damping against a limit
  // cycle"); with the scheduling's scale 600 / k above 600 N/m. Stable over the sweep's range at every timing.
  for (const Timing& timing : {kNominal, kBest, kWorst}) {
    for (double k_e : {300.0, 700.0, 1500.0, 3000.0}) {
      const double scale = std::min(1.0, 600.0 / k_e);
      const double B_f = 30.0 + scale * 30.0;
      const LoopMargins m = print_margins("oscillation B_f", params(k_e, scale, B_f, 3.0 * scale, timing), timing.name);
      EXPECT_EQ(m.unstable_poles, 0) << timing.name << " " << k_e;
      EXPECT_GE(m.gain_margin, 1.25) << timing.name << " " << k_e;
      EXPECT_GE(m.phase_margin_deg, 10.0) << timing.name << " " << k_e;
    }
  }
}

TEST(ForceLoopModel, ReportGainsLoseStabilityOnStiffContacts) {
  for (double k_e : {300.0, 1500.0, 3000.0, 10000.0}) {
    print_margins("report ruler 2.5/45", params(k_e, 2.5, 45.0, 0.0, kNominal), kNominal.name);
    print_margins("report banana 2.5/85", params(k_e, 2.5, 85.0, 0.0, kNominal), kNominal.name);
  }
  // The report's ruler gains: comfortable on the soft hand, unstable once the contact is stiff.
  EXPECT_EQ(LoopAnalysis(params(300.0, 2.5, 45.0, 0.0, kNominal)).margins().unstable_poles, 0);
  EXPECT_GT(LoopAnalysis(params(10000.0, 2.5, 45.0, 0.0, kWorst)).margins().unstable_poles, 0);
}

// At 0.8 x the predicted critical actuator gain the simulated loop decays, at 1.25 x it grows, and it oscillates
// near the predicted phase-crossover frequency.
void expect_critical_gain_matches_time_domain(const ForceLoopParams& base) {
  const LoopMargins m = LoopAnalysis(base).margins();
  ASSERT_EQ(m.unstable_poles, 0);
  ASSERT_LT(m.gain_margin, 50.0);
  ForceLoopParams below = base, above = base;
  below.actuator_gain = 0.8 * m.gain_margin;
  above.actuator_gain = 1.25 * m.gain_margin;
  const LoopSimulation s_below = simulate(below, 8.0), s_above = simulate(above, 8.0);
  const double below_early = error_rms(s_below, 1.0, 2.0), below_late = error_rms(s_below, 6.0, 8.0);
  const double above_early = error_rms(s_above, 1.0, 2.0);
  const double above_late = s_above.diverged ? 1e9 : error_rms(s_above, 6.0, 8.0);
  // A loop that diverges within the first seconds is measured over what there is of it.
  const double t_end = s_above.t_s.empty() ? 0.0 : s_above.t_s.back();
  const double w_sim =
      t_end < 3.0 ? oscillation_rad_s(s_above, 0.1, t_end - 0.05) : oscillation_rad_s(s_above, 1.0, 3.0);
  std::printf(
      "k_e %6.0f K_f %.2f B_f %.0f K_i %.2f K_o %.0f (d_o %.1f, hand %.2f kg), d %d: g_c %.2f at %.1f rad/s; "
      "sim 0.8 g_c rms %.2e -> %.2e, 1.25 g_c %.2e -> %.2e at %.1f rad/s\n",
      base.k_e_N_m, base.K_f, base.B_f, base.K_i, base.observer_gain_per_s, base.observer_delay_cycles,
      base.hand_mass_kg, base.command_delay_cycles, m.gain_margin, m.phase_crossover_rad_s, below_early, below_late,
      above_early, above_late, w_sim);
  EXPECT_FALSE(s_below.diverged);
  EXPECT_LT(below_late, below_early) << "k_e " << base.k_e_N_m;
  EXPECT_GT(above_late, above_early) << "k_e " << base.k_e_N_m;
  EXPECT_NEAR(w_sim, m.phase_crossover_rad_s, 0.2 * m.phase_crossover_rad_s) << "k_e " << base.k_e_N_m;
}

TEST(ForceLoopModel, PredictedCriticalGainMatchesTheTimeDomainLoop) {
  for (const ForceLoopParams& base : {params(1500.0, 1.0, 30.0, 3.0, kNominal),
                                      params(10000.0, 1.0, 30.0, 3.0, kNominal), params(3000.0, 1.0, 30.0, 3.0, kWorst),
                                      params(300.0, 1.0, 30.0, 3.0, kNominal), params(300.0, 2.5, 85.0, 0.0, kNominal)})
    expect_critical_gain_matches_time_domain(base);
}

// The scenarios' loop (docs/control.md, "The observer in the loop model"): the software 8 Hz filter, the
// observer on the unfiltered record, the hand's inertia in the reading, the stiffness scheduling's gain scale.
ForceLoopParams scenario_loop(double k_e, const Timing& timing, double observer_gain_per_s = 200.0,
                              double observer_delay_cycles = 1.0, double hand_mass_kg = 0.75) {
  const double scale = std::min(1.0, 600.0 / k_e);
  ForceLoopParams p = params(k_e, scale, 30.0, 3.0 * scale, timing);
  p.software_filter = true;
  p.observer_gain_per_s = observer_gain_per_s;
  p.observer_delay_cycles = observer_delay_cycles;
  p.hand_mass_kg = hand_mass_kg;
  return p;
}

TEST(ForceLoopModel, PredictedCriticalGainWithTheObserverMatchesTheTimeDomainLoop) {
  constexpr Timing kSlowSensor{"2 cycles, 1.5 ms, 239 Hz", 2, 0.0015, 239.0};
  constexpr Timing kLateCommand{"2 cycles, 1 ms, 500 Hz", 2, 0.001, 500.0};
  for (const ForceLoopParams& base :
       {scenario_loop(2300.0, kSlowSensor, 200.0, 2.0), scenario_loop(1500.0, kSlowSensor, 100.0, 1.5),
        scenario_loop(300.0, kWorst, 200.0, 2.0), scenario_loop(3000.0, kLateCommand, 200.0, 2.0),
        scenario_loop(1500.0, kNominal, 200.0, 1.0, 0.3), scenario_loop(700.0, kNominal, 25.0, 1.0, 0.0)})
    expect_critical_gain_matches_time_domain(base);
}

TEST(ForceLoopModel, ModelIsConservativeForTheObserversFastMode) {
  // With the 0.75 kg hand at the nominal timing the critical mode lies near 250 rad/s, above a fifth of the control
  // rate, where treating the sampled reading as continuous (no aliases of the m_h zdd term) overstates the phase
  // lag: the time-domain loop is still stable at 1.2 x the predicted critical gain and grows by 1.6 x.
  const ForceLoopParams base = scenario_loop(1500.0, kNominal);
  const LoopMargins m = LoopAnalysis(base).margins();
  ASSERT_EQ(m.unstable_poles, 0);
  EXPECT_GT(m.phase_crossover_rad_s, 200.0);
  ForceLoopParams stable = base, grows = base;
  stable.actuator_gain = 1.2 * m.gain_margin;
  grows.actuator_gain = 1.6 * m.gain_margin;
  const LoopSimulation s_stable = simulate(stable, 6.0), s_grows = simulate(grows, 6.0);
  std::printf("nominal scenario loop: predicted g_c %.2f at %.0f rad/s; sim 1.2 g_c %.2e -> %.2e, 1.6 g_c %s\n",
              m.gain_margin, m.phase_crossover_rad_s, error_rms(s_stable, 0.5, 1.5), error_rms(s_stable, 4.0, 6.0),
              s_grows.diverged ? "diverges" : "bounded");
  EXPECT_FALSE(s_stable.diverged);
  EXPECT_LT(error_rms(s_stable, 4.0, 6.0), error_rms(s_stable, 0.5, 1.5));
  EXPECT_TRUE(s_grows.diverged || error_rms(s_grows, 4.0, 6.0) > error_rms(s_grows, 0.5, 1.5));
}

TEST(ForceLoopModel, ObserverIsStableOnlyBecauseTheSensorWeighsTheHandsInertia) {
  // r = K_o (m v_est - integral of (u - F)) holds (1 - H) m zdd, H the rate smoothing (the velocity lags, the
  // integral does not), and its cancellation feeds that acceleration back positively. The sensor between the arm and
  // the hand weighs m_h zdd, which the compensation removes only through the doubly smoothed acceleration: the rest
  // offsets most of the boost. Without it the linear loop at K_o 200 is unstable on every pad; with the 0.75 kg
  // hand it keeps GM >= 2 at the nominal timing from 300 to 10 000 N/m.
  for (double k_e : {300.0, 1500.0, 3000.0, 10000.0}) {
    const LoopMargins bare =
        print_margins("observer, no hand", scenario_loop(k_e, kNominal, 200.0, 1.0, 0.0), "nominal");
    const LoopMargins hand = print_margins("observer, 0.75 kg hand", scenario_loop(k_e, kNominal), "nominal");
    EXPECT_GT(bare.unstable_poles, 0) << k_e;
    EXPECT_EQ(hand.unstable_poles, 0) << k_e;
    EXPECT_GE(hand.gain_margin, 2.0) << k_e;
  }
  const LoopSimulation grows = simulate(scenario_loop(1500.0, kNominal, 200.0, 1.0, 0.0), 4.0, 0.01);
  EXPECT_TRUE(grows.diverged || error_rms(grows, 3.0, 4.0) > 10.0 * error_rms(grows, 0.2, 0.6));
}

// The scenarios' loop over the drags' sweep (docs/control.md, "The observer in the loop model"): the command delay
// the observer assumes (1 cycle) against the plant's 0-2, and the F/T rate, whose hold delays the observer's contact
// force. Printed as the table in the docs. Asserted: at the delay it assumes and F/T >= 500 Hz, GM >= 2.4 on every
// pad; two cycles leave GM < 1.4 at every rate and none at 100 Hz (the ruler sweep's worst draws), and assuming
// them raises it by 0.5 or more.
TEST(ForceLoopModel, ObserverMarginsOverTheSweepsCommandDelays) {
  for (int delay : {0, 1, 2}) {
    for (double sensor_rate_Hz : {1000.0, 500.0, 239.0, 100.0}) {
      std::printf("delay %d, F/T %4.0f Hz, torque lag 1 ms, GM (d_o 1 / d_o 2):", delay, sensor_rate_Hz);
      for (double k_e : {300.0, 3000.0}) {
        const Timing timing{"", delay, 0.001, sensor_rate_Hz};
        const LoopAnalysis assumed_1(scenario_loop(k_e, timing, 200.0, 1.0));
        const double gm_1 = assumed_1.gain_margin();
        const double gm_2 = LoopAnalysis(scenario_loop(k_e, timing, 200.0, 2.0)).gain_margin();
        std::printf("  %5.0f N/m %4.2f / %4.2f", k_e, gm_1, gm_2);
        if (delay == 1 && sensor_rate_Hz >= 500.0) {
          EXPECT_GE(gm_1, 2.4) << sensor_rate_Hz << " " << k_e;
        }
        if (delay == 2) {
          EXPECT_LT(gm_1, 1.4) << sensor_rate_Hz << " " << k_e;
          EXPECT_GT(gm_2, gm_1 + 0.5) << sensor_rate_Hz << " " << k_e;
          if (sensor_rate_Hz <= 100.0) {
            EXPECT_GT(assumed_1.unstable_poles(), 0) << k_e;
          }
        }
      }
      std::printf("\n");
    }
  }
}

TEST(ForceLoopModel, PredictedInstabilityOfTheReportGainsShowsInTheTimeDomainLoop) {
  // The report's ruler gains at 1500 N/m: the model counts right-half-plane poles, the simulated loop grows.
  const ForceLoopParams p = params(1500.0, 2.5, 45.0, 0.0, kNominal);
  const LoopMargins m = LoopAnalysis(p).margins();
  EXPECT_GT(m.unstable_poles, 0);
  const LoopSimulation s = simulate(p, 8.0, 0.01);
  const double early = error_rms(s, 0.5, 1.5), late = s.diverged ? 1e9 : error_rms(s, 6.0, 8.0);
  std::printf("report 2.5 / 45 at 1500 N/m: predicted %d RHP poles; simulated rms %.2e -> %.2e\n", m.unstable_poles,
              early, late);
  EXPECT_GT(late, 10.0 * early);
}

TEST(ForceLoopModel, IntegralRemovesTheSteadyBiasOfAConstantForce) {
  // Without integral, the model's DC loop gain gives the bias f / (Lambda_z K_f) of a constant force f; with it,
  // none: the integral's loop gain is unbounded at w -> 0.
  const ForceLoopParams with = params(1500.0, 1.0, 30.0, 3.0, kNominal);
  const ForceLoopParams without = params(1500.0, 1.0, 30.0, 0.0, kNominal);
  EXPECT_GT(std::abs(loop_gain(with, 1e-4)), 1e3);
  // L(0) = Lambda_z K_f - 1 without the integral: closed-loop sensitivity 1 / (Lambda_z K_f).
  EXPECT_NEAR(loop_gain(without, 1e-6).real(), with.mass_kg * with.K_f - 1.0, 1e-3);
}

// docs/control.md ("The hand's inertia in the compensation, and the ruler's tail"): with eq. 18's measured force the
// proportional force gain is Lambda_z K_f - 1, so lowering K_f (the stiffness scheduling) leaves a positive feedback
// of the lagged force and the gain margin tends to 1; with the reference force in its place the margins hardly
// depend on K_f. At the sweep's worst timing on the stiff pads of the ruler's tail.
TEST(ForceLoopModel, ScheduledForceGainLosesItsMarginOnlyWithTheMeasuredForceFedThrough) {
  for (double k_e : {2300.0, 2900.0}) {
    ForceLoopParams measured = params(k_e, 0.1, 30.0, 0.3, kWorst);
    const LoopMargins m_measured = print_margins("measured F, K_f 0.1", measured, kWorst.name);
    ForceLoopParams reference = measured;
    reference.measured_force_feedthrough = 0.0;
    const LoopMargins m_reference = print_margins("reference F, K_f 0.1", reference, kWorst.name);
    EXPECT_LT(m_measured.gain_margin, 1.2) << k_e;
    EXPECT_GT(m_reference.gain_margin, 2.5) << k_e;
    ForceLoopParams reference_03 = params(k_e, 0.3, 30.0, 3.0, kWorst);
    reference_03.measured_force_feedthrough = 0.0;
    const LoopMargins m_03 = print_margins("reference F, K_f 0.3", reference_03, kWorst.name);
    EXPECT_EQ(m_03.unstable_poles, 0) << k_e;
    EXPECT_GT(m_03.gain_margin, 3.0) << k_e;
    EXPECT_GT(m_03.phase_margin_deg, 30.0) << k_e;
  }
}

}  // namespace
}  // namespace hfpc::test
