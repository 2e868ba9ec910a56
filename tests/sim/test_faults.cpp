// SPDX-License-Identifier: Apache-2.0
// Injected faults (WorldConfig::faults): each does what it says, deterministically, and leaves everything else
// as it was. A faulty world is compared with a clean twin of the same seed: the sensor noise stream is the same,
// so every difference is the fault's.
#include <cmath>

#include <mujoco/mujoco.h>

#include "sim_test_support.hpp"

namespace hfpc::sim::test {
namespace {

constexpr int kCycles = 400;

/// Both robots at rest at q = 0 under the KRC's gravity compensation, stepped in lockstep.
struct Twins {
  explicit Twins(const WorldConfig& faulty_config) : clean(test_config()), faulty(faulty_config) {}
  void step() {
    clean.step_cycle();
    faulty.step_cycle();
  }
  SimulatedRobot clean;
  SimulatedRobot faulty;
};

WorldConfig with_faults(const FaultConfig& faults) {
  WorldConfig config = test_config();
  config.faults = faults;
  return config;
}

TEST(SimFaults, DefaultsAreOffAndChangeNothing) {
  FaultConfig inert;
  inert.ft_dropout_start_s = 100.0;  // enabled but never reached
  Twins t(with_faults(inert));
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const RobotMeasurement a = t.clean.measure(), b = t.faulty.measure();
    ASSERT_EQ(a.time_s, b.time_s);
    ASSERT_EQ(a.q_msr_rad, b.q_msr_rad);
    ASSERT_EQ(a.ft_raw_s, b.ft_raw_s);
  }
  const FaultEvents& e = t.faulty.fault_events();
  EXPECT_EQ(e.spike_count + e.glitch_count + e.skipped_count, 0u);
  EXPECT_FALSE(e.slipped);
}

TEST(SimFaults, SpikesAreSingleSamplesOfPlusMinus50NOnOneForceAxis) {
  FaultConfig faults;
  faults.ft_spike_rate_Hz = 10.0;
  Twins t(with_faults(faults));
  int spikes = 0, positive = 0;
  bool previous_spike = false;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const Wrench diff = t.faulty.measure().ft_raw_s - t.clean.measure().ft_raw_s;
    const bool spike = t.faulty.fault_events().ft_spike;
    EXPECT_FALSE(spike && previous_spike) << "cycle " << k << ": never two in a row";
    previous_spike = spike;
    if (spike) {
      ++spikes;
      int axis = -1;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(diff[i]) > 1.0) axis = i;
      }
      ASSERT_GE(axis, 0) << "cycle " << k;
      EXPECT_NEAR(std::abs(diff[axis]), 50.0, 1e-9);
      positive += diff[axis] > 0.0 ? 1 : 0;
      EXPECT_NEAR(diff.norm(), 50.0, 1e-9) << "one axis only";
    } else {
      EXPECT_EQ(diff.norm(), 0.0) << "cycle " << k << ": the spike lasts one sample";
    }
    // The cycle's mean record carries the same fault.
    const Wrench mean_diff = t.faulty.measure().ft_cycle_mean_s - t.clean.measure().ft_cycle_mean_s;
    EXPECT_NEAR((mean_diff - diff).norm(), 0.0, 1e-9) << "cycle " << k;
  }
  EXPECT_EQ(static_cast<std::uint64_t>(spikes), t.faulty.fault_events().spike_count);
  // 400 cycles x 3 ms x 10 Hz = 12 expected; Poisson: 4..24 covers > 99.9 %.
  EXPECT_GE(spikes, 4);
  EXPECT_LE(spikes, 24);
  EXPECT_GT(positive, 0);
  EXPECT_LT(positive, spikes);
}

TEST(SimFaults, SpikesNeverComeTwoInARowEvenAtAHighRate) {
  FaultConfig faults;
  faults.ft_spike_rate_Hz = 200.0;  // a spike drawn in 60 % of the cycles
  SimulatedRobot robot(with_faults(faults));
  bool previous_spike = false;
  for (int k = 0; k < kCycles; ++k) {
    robot.step_cycle();
    const bool spike = robot.fault_events().ft_spike;
    ASSERT_FALSE(spike && previous_spike) << "cycle " << k;
    previous_spike = spike;
  }
  // Alternation caps the count at half the cycles; 60 % draws with the veto give about 3/8 of them.
  EXPECT_GT(robot.fault_events().spike_count, kCycles / 4u);
  EXPECT_LE(robot.fault_events().spike_count, kCycles / 2u);
}

TEST(SimFaults, StaleDropoutRepeatsTheLastReadingForItsWindow) {
  FaultConfig faults;
  faults.ft_dropout_start_s = 0.3;
  faults.ft_dropout_duration_s = 0.05;
  Twins t(with_faults(faults));
  Wrench last_before = Wrench::Zero();
  int dropout_cycles = 0;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const RobotMeasurement m = t.faulty.measure();
    const bool in_window = m.time_s >= 0.3 - 1e-12 && m.time_s < 0.35 - 1e-12;
    EXPECT_EQ(t.faulty.fault_events().ft_dropout, in_window) << "t = " << m.time_s;
    if (in_window) {
      ++dropout_cycles;
      EXPECT_EQ(m.ft_raw_s, last_before) << "bit-identical during the dropout";
    } else {
      EXPECT_EQ(m.ft_raw_s, t.clean.measure().ft_raw_s);
      last_before = m.ft_raw_s;
    }
  }
  EXPECT_NEAR(dropout_cycles, 0.05 / 0.003, 1.0);
}

TEST(SimFaults, NanDropoutIsNanForItsWindowOnly) {
  FaultConfig faults;
  faults.ft_dropout_start_s = 0.2;
  faults.ft_dropout_duration_s = 0.05;
  faults.ft_dropout_mode = FtDropoutMode::nan;
  Twins t(with_faults(faults));
  int nan_cycles = 0;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const RobotMeasurement m = t.faulty.measure();
    if (t.faulty.fault_events().ft_dropout) {
      ++nan_cycles;
      EXPECT_TRUE(m.ft_raw_s.array().isNaN().all());
      EXPECT_TRUE(m.ft_cycle_mean_s.array().isNaN().all()) << "the cycle's mean drops out with the reading";
      EXPECT_TRUE(m.q_msr_rad.array().isFinite().all());
    } else {
      EXPECT_EQ(m.ft_raw_s, t.clean.measure().ft_raw_s);
      EXPECT_EQ(m.ft_cycle_mean_s, t.clean.measure().ft_cycle_mean_s);
    }
  }
  EXPECT_NEAR(nan_cycles, 0.05 / 0.003, 1.0);
}

TEST(SimFaults, DriftRampIsLinearThenHeldAndTheBiasZeroesWhatBuiltUp) {
  FaultConfig faults;
  faults.ft_drift_ramp_N = Vector3(0.0, 0.05, 0.2);
  faults.ft_drift_ramp_duration_s = 0.6;
  Twins t(with_faults(faults));
  double bias_time_s = -1.0;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    if (k == 300) {
      t.clean.ft_bias();
      t.faulty.ft_bias();
      bias_time_s = t.faulty.measure().time_s;
    }
    const RobotMeasurement m = t.faulty.measure();
    const Wrench diff = m.ft_raw_s - t.clean.measure().ft_raw_s;
    const auto ramp = [&](double time_s) { return faults.ft_drift_ramp_N * std::min(time_s / 0.6, 1.0); };
    Vector3 expected = ramp(m.time_s);
    if (bias_time_s >= 0.0) expected -= ramp(bias_time_s);
    EXPECT_NEAR((diff.head<3>() - expected).norm(), 0.0, 1e-12) << "t = " << m.time_s;
    EXPECT_EQ(diff.tail<3>().norm(), 0.0);
  }
  // After the bias (t = 0.903 s, the ramp already held): no drift left.
  EXPECT_NEAR((t.faulty.measure().ft_raw_s - t.clean.measure().ft_raw_s).norm(), 0.0, 1e-12);
}

TEST(SimFaults, EncoderGlitchIsASingleCycleJumpOfOneJoint) {
  FaultConfig faults;
  faults.encoder_glitch_rate_Hz = 10.0;
  faults.encoder_glitch_rad = 0.02;
  Twins t(with_faults(faults));
  int glitches = 0;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const JointVector diff = t.faulty.measure().q_msr_rad - t.clean.measure().q_msr_rad;
    const int joint = t.faulty.fault_events().encoder_glitch_joint;
    if (joint >= 0) {
      ++glitches;
      EXPECT_NEAR(std::abs(diff[joint]), 0.02, 1e-12);
      EXPECT_NEAR(diff.norm(), 0.02, 1e-12) << "one joint only";
    } else {
      EXPECT_EQ(diff.norm(), 0.0);
    }
    // The physics is unaffected: a measurement fault only.
    EXPECT_EQ(t.faulty.ground_truth().q_rad, t.clean.ground_truth().q_rad);
  }
  EXPECT_GE(glitches, 4);
  EXPECT_EQ(static_cast<std::uint64_t>(glitches), t.faulty.fault_events().glitch_count);
}

TEST(SimFaults, SkippedCyclesKeepThePreviousCommand) {
  FaultConfig faults;
  faults.skip_cycle_probability = 0.1;
  SimulatedRobot robot(with_faults(faults));
  JointVector previous = JointVector::Zero();
  int skipped = 0;
  const int cycles = 2000;
  for (int k = 0; k < cycles; ++k) {
    RobotCommand cmd;
    cmd.tau_add_Nm.setConstant(0.01 * std::sin(0.05 * k));
    cmd.tau_add_Nm[0] = 1e-3 * k;  // distinct every cycle
    robot.command(cmd);
    robot.step_cycle();
    if (robot.fault_events().command_skipped) {
      ++skipped;
      EXPECT_EQ(robot.applied_command_Nm(), previous);
    } else {
      EXPECT_EQ(robot.applied_command_Nm(), cmd.tau_add_Nm);
    }
    previous = robot.applied_command_Nm();
  }
  EXPECT_EQ(static_cast<std::uint64_t>(skipped), robot.fault_events().skipped_count);
  // Binomial(2000, 0.1): mean 200, sigma 13.4; +-5 sigma.
  EXPECT_NEAR(skipped, 200, 67);
}

TEST(SimFaults, TimestampJitterIsBoundedAndCentred) {
  FaultConfig faults;
  faults.timestamp_jitter_s = 0.0005;
  Twins t(with_faults(faults));
  double sum_s = 0.0, max_abs_s = 0.0;
  for (int k = 0; k < kCycles; ++k) {
    t.step();
    const double offset_s = t.faulty.measure().time_s - t.faulty.ground_truth().time_s;
    sum_s += offset_s;
    max_abs_s = std::max(max_abs_s, std::abs(offset_s));
    EXPECT_EQ(t.faulty.measure().ft_raw_s, t.clean.measure().ft_raw_s);
  }
  EXPECT_LE(max_abs_s, 0.0005);
  EXPECT_GT(max_abs_s, 0.0004);
  // Uniform on [-j, j]: sigma of the mean j / sqrt(3 n) = 1.4e-5 s.
  EXPECT_LT(std::abs(sum_s / kCycles), 7e-5);
}

TEST(SimFaults, SameSeedSameFaultsOtherSeedOtherFaults) {
  FaultConfig faults;
  faults.ft_spike_rate_Hz = 30.0;
  faults.encoder_glitch_rate_Hz = 30.0;
  faults.skip_cycle_probability = 0.2;
  faults.timestamp_jitter_s = 0.0003;
  WorldConfig a = with_faults(faults), c = with_faults(faults);
  c.seed = 2;
  SimulatedRobot robot_a(a), robot_b(a), robot_c(c);
  bool any_difference = false;
  for (int k = 0; k < 200; ++k) {
    robot_a.step_cycle();
    robot_b.step_cycle();
    robot_c.step_cycle();
    const RobotMeasurement ma = robot_a.measure(), mb = robot_b.measure(), mc = robot_c.measure();
    ASSERT_EQ(ma.time_s, mb.time_s);
    ASSERT_EQ(ma.q_msr_rad, mb.q_msr_rad);
    ASSERT_EQ(ma.ft_raw_s, mb.ft_raw_s);
    any_difference = any_difference || ma.time_s != mc.time_s;
  }
  EXPECT_EQ(robot_a.fault_events().skipped_count, robot_b.fault_events().skipped_count);
  EXPECT_TRUE(any_difference);
  // reset() starts the same fault sequence again.
  const std::uint64_t spikes = robot_a.fault_events().spike_count;
  robot_a.reset(JointVector::Zero());
  for (int k = 0; k < 200; ++k) robot_a.step_cycle();
  EXPECT_EQ(robot_a.fault_events().spike_count, spikes);
}

TEST(SimFaults, SuspendedFaultsDoNothingAndTheClockStartsAtTheOrigin) {
  FaultConfig faults;
  faults.ft_dropout_start_s = 0.1;
  faults.ft_spike_rate_Hz = 50.0;
  faults.skip_cycle_probability = 0.3;
  Twins t(with_faults(faults));
  t.faulty.suspend_faults();
  for (int k = 0; k < 100; ++k) {  // 0.3 s: the dropout time passes while suspended
    t.step();
    ASSERT_EQ(t.faulty.measure().ft_raw_s, t.clean.measure().ft_raw_s) << "cycle " << k;
  }
  EXPECT_EQ(t.faulty.fault_events().spike_count + t.faulty.fault_events().skipped_count, 0u);
  const double origin_s = t.faulty.measure().time_s;
  t.faulty.start_faults_at(origin_s);
  double first_dropout_s = -1.0;
  for (int k = 0; k < 100 && first_dropout_s < 0.0; ++k) {
    t.step();
    if (t.faulty.fault_events().ft_dropout) first_dropout_s = t.faulty.measure().time_s;
  }
  EXPECT_NEAR(first_dropout_s, origin_s + 0.1, 0.0031);
  EXPECT_GT(t.faulty.fault_events().spike_count, 0u);
}

/// The ruler resting on the table, pushed sideways by a constant 0.1 N at its centre: static friction holds it
/// (limit mu m g = 0.6 x 0.03 x 9.81 = 0.18 N) until the slip drops mu to 0.1 (limit 0.03 N).
TEST(SimFaults, ObjectSlipsWhenItsFrictionDrops) {
  FaultConfig faults;
  faults.slip_time_s = 0.6;
  faults.slip_friction = 0.1;
  WorldConfig config = with_faults(faults);
  config.object = ObjectKind::ruler;
  SimulatedRobot robot(config);
  const mjModel* m = robot.mj_model();
  const int ruler = mj_name2id(m, mjOBJ_BODY, "object");
  const int table = mj_name2id(m, mjOBJ_GEOM, "table_top");
  ASSERT_GE(ruler, 0);
  ASSERT_GE(table, 0);
  const double table_friction = m->geom_friction[3 * table];
  const auto run_until = [&](double t_end_s) -> Vector3 {
    while (robot.ground_truth().time_s < t_end_s - 1e-9) {
      robot.mj_data()->xfrc_applied[6 * ruler + 1] = robot.ground_truth().time_s > 0.2 ? 0.1 : 0.0;
      robot.step_cycle();
    }
    return robot.ground_truth().T_ws_object.translation();
  };
  const Vector3 p_settled = run_until(0.2);
  const Vector3 p_before = run_until(0.6 - 0.003);
  EXPECT_FALSE(robot.fault_events().slipped);
  EXPECT_LT((p_before - p_settled).norm(), 2e-4) << "static friction holds";
  const Vector3 p_after = run_until(1.0);
  EXPECT_TRUE(robot.fault_events().slipped);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * table], 0.1);
  // (0.1 N - 0.1 x 0.03 x 9.81 N) / 0.03 kg = 2.35 m/s^2 for 0.4 s: 0.19 m.
  EXPECT_GT(p_after.y() - p_before.y(), 0.05) << "slides along +y";
  robot.reset(JointVector::Zero());
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * table], table_friction) << "reset restores the friction";
}

TEST(SimFaults, BadFaultParametersNameTheKey) {
  const auto message = [](const FaultConfig& faults) {
    try {
      with_faults(faults).validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  FaultConfig f;
  f.skip_cycle_probability = 1.5;
  EXPECT_NE(message(f).find("faults.skip_cycle_probability"), std::string::npos) << message(f);
  f = {};
  f.timestamp_jitter_s = 0.01;
  EXPECT_NE(message(f).find("faults.timestamp_jitter_s"), std::string::npos) << message(f);
  f = {};
  f.ft_dropout_duration_s = 0.0;
  EXPECT_NE(message(f).find("faults.ft_dropout_duration_s"), std::string::npos) << message(f);
  EXPECT_THROW(ft_dropout_mode_from_string("zero"), std::invalid_argument);
  EXPECT_EQ(ft_dropout_mode_from_string("nan"), FtDropoutMode::nan);
}

}  // namespace
}  // namespace hfpc::sim::test
