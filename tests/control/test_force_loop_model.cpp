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

TEST(ForceLoopModel, PredictedCriticalGainMatchesTheTimeDomainLoop) {
  // For several loops: at 0.8 x the predicted critical actuator gain the simulated loop decays, at 1.25 x it grows,
  // and it oscillates near the predicted phase-crossover frequency.
  const ForceLoopParams cases[] = {params(1500.0, 1.0, 30.0, 3.0, kNominal), params(10000.0, 1.0, 30.0, 3.0, kNominal),
                                   params(3000.0, 1.0, 30.0, 3.0, kWorst), params(300.0, 1.0, 30.0, 3.0, kNominal),
                                   params(300.0, 2.5, 85.0, 0.0, kNominal)};
  for (const ForceLoopParams& base : cases) {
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
    const double w_sim = oscillation_rad_s(s_above, 1.0, 3.0);
    std::printf(
        "k_e %6.0f K_f %.1f B_f %.0f K_i %.0f: g_c %.2f at %.1f rad/s; sim 0.8 g_c rms %.2e -> %.2e, "
        "1.25 g_c %.2e -> %.2e at %.1f rad/s\n",
        base.k_e_N_m, base.K_f, base.B_f, base.K_i, m.gain_margin, m.phase_crossover_rad_s, below_early, below_late,
        above_early, above_late, w_sim);
    EXPECT_FALSE(s_below.diverged);
    EXPECT_LT(below_late, below_early) << "k_e " << base.k_e_N_m;
    EXPECT_GT(above_late, above_early) << "k_e " << base.k_e_N_m;
    EXPECT_NEAR(w_sim, m.phase_crossover_rad_s, 0.2 * m.phase_crossover_rad_s) << "k_e " << base.k_e_N_m;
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
