// SPDX-License-Identifier: Apache-2.0
// Supervisor limits one by one (just inside passes, just outside trips), the signal checks (non-finite, stale,
// watchdog), the F/T spike filter and the allocation-free check.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/robot_model.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_files.hpp"
#include "task/supervisor.hpp"

namespace hfpc::task {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A nominal pressing cycle: joints mid-range at rest, a noisy F/T reading, 3 N pressed at a 3 N set point,
/// the palm on the table inside the box. Each step() advances cycle and time stamp by one period.
struct Bench {
  explicit Bench(SupervisorConfig config = {}) {
    config.link_capsules = hfpc::test::lwr_link_capsules();
    supervisor.configure(model, config);
    status.phase = Phase::task;
    status.x_ws << 0.0, 0.0, 0.01, -1.57, 1.57, 0.0;
    status.pressing_force_N = 3.0;
    status.pressing_force_ref_N = 3.0;
    status.contact_wrench_ee_ws[2] = 3.0;
    measurement.q_msr_rad << 0.1, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0;
  }
  SupervisorVerdict step() {
    ++measurement.cycle;
    measurement.time_s += dt_s;
    if (noisy_ft) {
      for (int i = 0; i < 6; ++i) measurement.ft_raw_s[i] = ft_base_s[i] + 0.02 * noise(rng);
    }
    return supervisor.check(measurement.time_s, dt_s, measurement, status, command);
  }
  /// step() n times; true when every verdict was ok.
  bool run(int n) {
    bool all_ok = true;
    for (int k = 0; k < n; ++k) all_ok = step().ok() && all_ok;
    return all_ok;
  }

  model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  Supervisor supervisor;
  double dt_s = 0.003;
  RobotMeasurement measurement;
  TaskStatus status;
  RobotCommand command;
  bool noisy_ft = true;
  Wrench ft_base_s = (Wrench() << 0.1, -0.2, 6.0, 0.01, 0.02, 0.0).finished();
  std::mt19937_64 rng{42};
  std::normal_distribution<double> noise{0.0, 1.0};
};

void expect_fault(const SupervisorVerdict& v, FaultCode code, int joint = -2) {
  EXPECT_EQ(v.code, code) << "got '" << v.reason << "', expected '" << to_string(code) << "'";
  EXPECT_STREQ(v.reason, to_string(code));
  if (joint != -2) {
    EXPECT_EQ(v.joint, joint);
  }
}

TEST(Supervisor, NominalCyclesPass) {
  Bench b;
  EXPECT_TRUE(b.run(1000));
  EXPECT_FALSE(b.supervisor.faulted());
}

TEST(Supervisor, ContactForceLimitIsTheLargerOfFactorTimesSetPointAndFloor) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  // Set point 3 N: max(3 x 3, 15) = 15 N.
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 14.99;
  EXPECT_TRUE(b.step().ok());
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 15.01;
  const SupervisorVerdict v = b.step();
  expect_fault(v, FaultCode::contact_force);
  EXPECT_DOUBLE_EQ(v.limit, 15.0);
  // Set point 8 N: 24 N.
  b.status.pressing_force_ref_N = 8.0;
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 23.99;
  EXPECT_TRUE(b.step().ok());
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 24.01;
  expect_fault(b.step(), FaultCode::contact_force);
  // Force not controlled (NaN set point): the floor alone.
  b.status.pressing_force_ref_N = kNaN;
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 14.99;
  EXPECT_TRUE(b.step().ok());
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 15.01;
  expect_fault(b.step(), FaultCode::contact_force);
  // A lateral force counts too (the norm of the contact force).
  b.status.pressing_force_N = b.status.contact_wrench_ee_ws[2] = 3.0;
  b.status.contact_wrench_ee_ws[0] = 15.0;
  expect_fault(b.step(), FaultCode::contact_force);
  // A configured floor and factor.
  SupervisorConfig config;
  config.contact_force_factor = 2.0;
  config.contact_force_floor_N = 5.0;
  Bench c(config);
  c.status.pressing_force_N = c.status.contact_wrench_ee_ws[2] = 5.99;
  EXPECT_TRUE(c.step().ok());
  c.status.pressing_force_N = c.status.contact_wrench_ee_ws[2] = 6.01;
  expect_fault(c.step(), FaultCode::contact_force);
}

TEST(Supervisor, JointTorqueLimitPerJoint) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  const JointVector& limit = b.model.limits().torque_max_Nm;
  for (int i = 0; i < kNumJoints; ++i) {
    for (const double sign : {1.0, -1.0}) {
      b.measurement.tau_msr_Nm[i] = sign * (0.95 * limit[i] - 1e-6);
      EXPECT_TRUE(b.step().ok()) << "joint " << i;
      b.measurement.tau_msr_Nm[i] = sign * (0.95 * limit[i] + 1e-6);
      expect_fault(b.step(), FaultCode::joint_torque, i);
      b.measurement.tau_msr_Nm[i] = 0.0;
      EXPECT_TRUE(b.step().ok());
    }
  }
}

TEST(Supervisor, RobotSaturationFlagTripsUnlessDisabled) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  b.measurement.torque_saturated = true;
  expect_fault(b.step(), FaultCode::robot_saturation);
  SupervisorConfig config;
  config.abort_on_robot_saturation = false;
  Bench c(config);
  c.measurement.torque_saturated = true;
  EXPECT_TRUE(c.run(3));
}

TEST(Supervisor, TorqueRateLimitPerJoint) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  for (int i = 0; i < kNumJoints; ++i) {
    const double max_step_Nm = 1500.0 * b.dt_s;
    b.command.tau_add_Nm[i] += 0.999 * max_step_Nm;
    EXPECT_TRUE(b.step().ok()) << "joint " << i;
    b.command.tau_add_Nm[i] -= 1.001 * max_step_Nm;
    const SupervisorVerdict v = b.step();
    expect_fault(v, FaultCode::torque_rate, i);
    EXPECT_NEAR(v.value, -1.001 * 1500.0, 1e-6);
    EXPECT_TRUE(b.step().ok()) << "a constant command has zero rate";
  }
}

TEST(Supervisor, JointPositionMarginPerJoint) {
  // One joint at a time at its limit: a2 there lays the arm into the table, which the link clearance would report.
  SupervisorConfig config;
  config.link_clearance_min_m = 0.0;
  Bench b(config);
  ASSERT_TRUE(b.run(2));
  const auto& lim = b.model.limits();
  const double margin = b.supervisor.config().joint_position_margin_rad;
  for (int i = 0; i < kNumJoints; ++i) {
    const double q_nominal = b.measurement.q_msr_rad[i];
    b.measurement.q_msr_rad[i] = lim.position_max_rad[i] - margin - 1e-6;
    EXPECT_TRUE(b.step().ok()) << "joint " << i;
    b.measurement.q_msr_rad[i] = lim.position_max_rad[i] - margin + 1e-6;
    expect_fault(b.step(), FaultCode::joint_position, i);
    b.measurement.q_msr_rad[i] = lim.position_min_rad[i] + margin + 1e-6;
    EXPECT_TRUE(b.step().ok()) << "joint " << i;
    b.measurement.q_msr_rad[i] = lim.position_min_rad[i] + margin - 1e-6;
    expect_fault(b.step(), FaultCode::joint_position, i);
    b.measurement.q_msr_rad[i] = q_nominal;
  }
}

TEST(Supervisor, JointVelocityLimitPerJoint) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  const JointVector& limit = b.model.limits().velocity_max_rad_s;
  for (int i = 0; i < kNumJoints; ++i) {
    for (const double sign : {1.0, -1.0}) {
      b.status.qd_estimate_rad_s[i] = sign * (0.9 * limit[i] - 1e-6);
      EXPECT_TRUE(b.step().ok()) << "joint " << i;
      b.status.qd_estimate_rad_s[i] = sign * (0.9 * limit[i] + 1e-6);
      expect_fault(b.step(), FaultCode::joint_velocity, i);
      b.status.qd_estimate_rad_s[i] = 0.0;
    }
  }
  // The public kuka-lwr URDF (CentroEPiaggio/kuka-lwr): joint a4 (index 4) may turn at 204 deg/s.
  EXPECT_NEAR(limit[4], 204.0 * M_PI / 180.0, 1e-9);
}

TEST(Supervisor, WorkspaceBoxPerAxisAfterTheApproach) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  const SupervisorConfig& c = b.supervisor.config();
  for (int a = 0; a < 3; ++a) {
    const double nominal = b.status.x_ws[a];
    b.status.x_ws[a] = c.workspace_max_ws_m[a] - 1e-6;
    EXPECT_TRUE(b.step().ok()) << "axis " << a;
    b.status.x_ws[a] = c.workspace_max_ws_m[a] + 1e-6;
    expect_fault(b.step(), FaultCode::workspace, a);
    b.status.x_ws[a] = c.workspace_min_ws_m[a] + 1e-6;
    EXPECT_TRUE(b.step().ok()) << "axis " << a;
    b.status.x_ws[a] = c.workspace_min_ws_m[a] - 1e-6;
    expect_fault(b.step(), FaultCode::workspace, a);
    // The approach starts wherever the robot is.
    b.status.phase = Phase::approach;
    EXPECT_TRUE(b.step().ok());
    b.status.phase = Phase::task;
    b.status.x_ws[a] = nominal;
  }
  SupervisorConfig always;
  always.workspace_after_approach_only = false;
  Bench d(always);
  d.status.phase = Phase::approach;
  d.status.x_ws[2] = 2.0;
  expect_fault(d.step(), FaultCode::workspace, 2);
}

TEST(Supervisor, ControllerReasonsTrip) {
  const std::pair<control::ControlReason, FaultCode> cases[] = {
      {control::ControlReason::zyz_singularity, FaultCode::zyz_singularity},
      {control::ControlReason::lambda_singular, FaultCode::lambda_singular},
      {control::ControlReason::non_finite, FaultCode::controller_non_finite},
  };
  for (const auto& [reason, code] : cases) {
    Bench b;
    ASSERT_TRUE(b.run(2));
    b.status.control_reason = reason;
    expect_fault(b.step(), code);
    b.status.control_reason = control::ControlReason::ok;
    EXPECT_TRUE(b.step().ok());
  }
}

TEST(Supervisor, NonFiniteSignalsTrip) {
  {
    Bench b;
    b.measurement.q_msr_rad[3] = kNaN;
    expect_fault(b.step(), FaultCode::non_finite_joint, 3);
  }
  {
    Bench b;
    b.measurement.tau_msr_Nm[6] = std::numeric_limits<double>::infinity();
    expect_fault(b.step(), FaultCode::non_finite_joint, 6);
  }
  {
    Bench b;
    b.noisy_ft = false;
    b.measurement.ft_raw_s[4] = kNaN;
    expect_fault(b.step(), FaultCode::non_finite_ft);
  }
  {
    Bench b;
    b.command.tau_add_Nm[1] = kNaN;
    expect_fault(b.step(), FaultCode::non_finite_command, 1);
  }
  {
    Bench b;
    ASSERT_TRUE(b.run(2));
    b.measurement.time_s = kNaN;
    expect_fault(b.supervisor.check(0.0, 0.003, b.measurement, b.status, b.command), FaultCode::non_finite_joint);
  }
}

TEST(Supervisor, StaleFtAfterTheConfiguredRepeatsAndOffForANoiseFreeSensor) {
  for (const int cycles : {5, 3, 12}) {
    SupervisorConfig config;
    config.ft_stale_s = cycles * 0.003;
    Bench b(config);
    ASSERT_TRUE(b.run(10));
    b.noisy_ft = false;  // the last reading now repeats bit for bit
    ASSERT_TRUE(b.run(cycles - 2)) << cycles << " cycles";
    expect_fault(b.step(), FaultCode::stale_ft);
    b.noisy_ft = true;
    EXPECT_TRUE(b.step().ok());
  }
  SupervisorConfig off;
  off.ft_stale_s = 0.0;
  Bench b(off);
  b.noisy_ft = false;
  EXPECT_TRUE(b.run(100));
}

TEST(Supervisor, StaleFtIsATimeWhateverTheControlPeriod) {
  // The default 15 ms is 5 readings at 3 ms and 15 at 1 ms: the same time, three times the cycles.
  EXPECT_EQ(stale_ft_readings(0.015, 0.003), 5);
  EXPECT_EQ(stale_ft_readings(0.015, 0.001), 15);
  EXPECT_EQ(stale_ft_readings(0.016, 0.003), 6);  // at least the time asked for
  EXPECT_EQ(stale_ft_readings(0.001, 0.003), 2);  // never a single reading
  EXPECT_EQ(stale_ft_readings(0.0, 0.003), 0);    // off
  for (const double dt : {0.003, 0.001}) {
    Bench b;
    b.dt_s = dt;
    ASSERT_TRUE(b.run(10));
    b.noisy_ft = false;
    int ok_cycles = 0;
    while (b.step().ok() && ok_cycles < 100) ++ok_cycles;
    // The first repeated reading is the last good one's second copy: stale after 15 ms of identical readings.
    EXPECT_NEAR((ok_cycles + 2) * dt, 0.015, 1e-12) << "dt = " << dt;
  }
}

TEST(Supervisor, StaleJointDataWhenCycleOrTimeStampDoesNotAdvance) {
  Bench b;
  ASSERT_TRUE(b.run(3));
  // The same datagram again.
  expect_fault(b.supervisor.check(b.measurement.time_s, b.dt_s, b.measurement, b.status, b.command),
               FaultCode::stale_joint);
  ASSERT_TRUE(b.run(1));
  // Cycle advances, time stamp does not.
  b.measurement.time_s -= b.dt_s;
  expect_fault(b.step(), FaultCode::stale_joint);
}

TEST(Supervisor, WatchdogOnLateOrMissedCycles) {
  Bench b;
  ASSERT_TRUE(b.run(3));
  b.measurement.time_s += 0.49 * b.dt_s;  // gap 1.49 dt
  EXPECT_TRUE(b.step().ok());
  b.measurement.time_s += 0.51 * b.dt_s;  // gap 1.51 dt
  const SupervisorVerdict late = b.step();
  expect_fault(late, FaultCode::watchdog);
  EXPECT_NEAR(late.value, 1.51 * b.dt_s, 1e-12);
  EXPECT_NEAR(late.limit, 1.5 * b.dt_s, 1e-15);
  ASSERT_TRUE(b.run(1));
  // A missed datagram: the cycle counter jumps by two (time stamp regular).
  ++b.measurement.cycle;
  expect_fault(b.step(), FaultCode::watchdog);
}

TEST(Supervisor, FirstFaultIsLatchedWithItsTime) {
  Bench b;
  ASSERT_TRUE(b.run(5));
  EXPECT_TRUE(std::isnan(b.supervisor.first_fault_time_s()));
  b.status.qd_estimate_rad_s[2] = 10.0;
  const double t_fault_s = b.measurement.time_s + b.dt_s;
  expect_fault(b.step(), FaultCode::joint_velocity, 2);
  b.status.qd_estimate_rad_s[2] = 0.0;
  b.status.x_ws[2] = 5.0;
  expect_fault(b.step(), FaultCode::workspace);
  EXPECT_TRUE(b.supervisor.faulted());
  EXPECT_EQ(b.supervisor.first_fault().code, FaultCode::joint_velocity);
  EXPECT_DOUBLE_EQ(b.supervisor.first_fault_time_s(), t_fault_s);
  b.supervisor.reset();
  EXPECT_FALSE(b.supervisor.faulted());
}

TEST(Supervisor, SpikeFilterReplacesSingleOutliersAndAcceptsAStepAfterTwoSamples) {
  Bench b;
  Supervisor& s = b.supervisor;
  Wrench w = b.ft_base_s;
  EXPECT_EQ(s.filter_ft(w), w);
  // Small changes pass unchanged.
  Wrench w2 = w;
  w2[2] += 0.4;
  EXPECT_EQ(s.filter_ft(w2), w2);
  // A single +50 N sample is replaced by the previous one; the next normal sample passes.
  Wrench spike = w2;
  spike[0] += 50.0;
  EXPECT_EQ(s.filter_ft(spike), w2);
  Wrench w3 = w2;
  w3[1] -= 0.1;
  EXPECT_EQ(s.filter_ft(w3), w3);
  EXPECT_EQ(s.rejected_ft_samples(), 1u);
  // A torque spike alone is an outlier too.
  Wrench torque_spike = w3;
  torque_spike[5] += 1.0;
  EXPECT_EQ(s.filter_ft(torque_spike), w3);
  EXPECT_EQ(s.filter_ft(w3), w3);
  // A persistent 8 N step: held for one sample, accepted on the second.
  Wrench step1 = w3;
  step1[2] += 8.0;
  Wrench step2 = step1;
  step2[2] += 0.05;
  EXPECT_EQ(s.filter_ft(step1), w3);
  EXPECT_EQ(s.filter_ft(step2), step2);
  // Two different outliers in a row (e.g. +50 then -50) are both rejected.
  Wrench up = step2, down = step2;
  up[2] += 50.0;
  down[2] -= 50.0;
  EXPECT_EQ(s.filter_ft(up), step2);
  EXPECT_EQ(s.filter_ft(down), step2);
  // NaN is never accepted.
  Wrench nan_sample = step2;
  nan_sample[3] = kNaN;
  EXPECT_EQ(s.filter_ft(nan_sample), step2);
  EXPECT_EQ(s.filter_ft(nan_sample), step2);
  EXPECT_EQ(s.rejected_ft_samples(), 7u);
}

TEST(Supervisor, EncoderGlitchReplacedByTheLinearPredictionOnlyForOneSample) {
  Bench b;
  Supervisor& s = b.supervisor;
  JointVector q0;
  q0 << 0.1, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0;
  const JointVector qd_rad_per_cycle = JointVector::LinSpaced(-2e-3, 2e-3);
  const auto at = [&](int k) { return JointVector(q0 + k * qd_rad_per_cycle); };
  // Steady motion passes unchanged.
  for (int k = 0; k < 10; ++k) ASSERT_EQ(s.filter_q(at(k)), at(k)) << k;
  // One glitched joint for one cycle: replaced by 2 q[k-1] - q[k-2], the motion goes on.
  JointVector glitched = at(10);
  glitched[2] += 0.01;
  EXPECT_NEAR((s.filter_q(glitched) - at(10)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_EQ(s.filter_q(at(11)), at(11));
  // A change of 0.9 x the threshold from the prediction passes (a persistent one: the motion continues).
  JointVector shift = JointVector::Zero();
  shift[5] = 0.9 * b.supervisor.config().q_glitch_rad;
  const auto shifted = [&](int k) { return JointVector(at(k) + shift); };
  EXPECT_EQ(s.filter_q(shifted(12)), shifted(12));
  EXPECT_EQ(s.filter_q(shifted(13)), shifted(13));
  EXPECT_EQ(s.filter_q(shifted(14)), shifted(14));
  EXPECT_EQ(s.rejected_q_samples(), 1u);
  // A persistent offset: replaced once, accepted on the second sample.
  JointVector offset1 = shifted(15), offset2 = shifted(16);
  offset1[0] += 0.02;
  offset2[0] += 0.02;
  EXPECT_NE(s.filter_q(offset1), offset1);
  EXPECT_EQ(s.filter_q(offset2), offset2);
  // ... and the prediction restarts from measured samples: the motion after it passes, no rejection cascade.
  for (int k = 17; k < 30; ++k) {
    JointVector q = shifted(k);
    q[0] += 0.02;
    ASSERT_EQ(s.filter_q(q), q) << k;
  }
  // NaN: replaced by the prediction, every time.
  JointVector nan_q = shifted(30);
  nan_q[0] += 0.02;
  nan_q[4] = kNaN;
  EXPECT_TRUE(s.filter_q(nan_q).allFinite());
  EXPECT_TRUE(s.filter_q(nan_q).allFinite());
  EXPECT_EQ(s.rejected_q_samples(), 4u);
}

TEST(Supervisor, TwoGlitchesInARowDoNotStartARejectionCascade) {
  Bench b;
  Supervisor& s = b.supervisor;
  const auto at = [](int k) { return JointVector(JointVector::Constant(0.1) + k * JointVector::Constant(1e-3)); };
  for (int k = 0; k < 5; ++k) s.filter_q(at(k));
  for (int k = 5; k < 7; ++k) {
    JointVector glitched = at(k);
    glitched[3] += 0.01;
    s.filter_q(glitched);
  }
  int last_wrong = -1;
  for (int k = 7; k < 40; ++k) {
    if ((s.filter_q(at(k)) - at(k)).cwiseAbs().maxCoeff() > 1e-12) last_wrong = k;
  }
  EXPECT_LE(last_wrong, 10) << "the output follows the measurement again within a few cycles";
  EXPECT_LE(s.rejected_q_samples(), 3u);
}

TEST(Supervisor, RawSpikeDoesNotTripTheCheck) {
  Bench b;
  ASSERT_TRUE(b.run(5));
  b.noisy_ft = false;
  b.measurement.ft_raw_s[2] += 50.0;
  EXPECT_TRUE(b.step().ok());
}

TEST(Supervisor, BadConfigNamesTheField) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  const auto message = [&](const SupervisorConfig& config) {
    try {
      Supervisor s;
      s.configure(model, config);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SupervisorConfig c;
  c.contact_force_factor = 0.5;
  EXPECT_NE(message(c).find("contact_force_factor"), std::string::npos) << message(c);
  c = {};
  c.link_clearance_min_m = -0.01;
  EXPECT_NE(message(c).find("link_clearance_min_m"), std::string::npos) << message(c);
  c = {};
  c.table_b_m.max_m.z() = c.table_b_m.min_m.z();
  EXPECT_NE(message(c).find("table_b_m"), std::string::npos) << message(c);
  c = {};
  c.workspace_max_ws_m[1] = c.workspace_min_ws_m[1];
  EXPECT_NE(message(c).find("workspace_max_ws_m[1]"), std::string::npos) << message(c);
  c = {};
  c.ft_stale_s = -0.003;
  EXPECT_NE(message(c).find("ft_stale_s"), std::string::npos) << message(c);
  c = {};
  c.watchdog_factor = kNaN;
  EXPECT_NE(message(c).find("watchdog_factor"), std::string::npos) << message(c);
}

/// The independent route: the clearance of every checked capsule at q by dense sampling of its axis (point-box
/// distances), by capsule name.
std::map<std::string, double> sampled_clearances(const model::RobotModel& model, const JointVector& q,
                                                 const model::AlignedBox& box) {
  model::RobotData data(model);
  model::forward_kinematics(model, data, q);
  std::map<std::string, double> out;
  for (const model::LinkCapsule& c : hfpc::test::lwr_link_capsules()) {
    if (!c.measured()) continue;
    const Pose T = model::frame_pose(model, data, model.frame_id(c.link));
    const Vector3 a = T * c.a_link_m, b = T * c.b_link_m;
    double best_m = 1e9;
    for (int i = 0; i <= 4000; ++i) {
      const Vector3 p = a + (i / 4000.0) * (b - a);
      best_m = std::min(best_m, (box.min_m - p).cwiseMax(p - box.max_m).cwiseMax(0.0).norm() - c.radius_m);
    }
    out[c.name] = best_m;
  }
  return out;
}

TEST(Supervisor, LinkClearanceNamesTheLinkAndCanBeOff) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  EXPECT_GT(b.supervisor.link_clearance_m(), b.supervisor.config().link_clearance_min_m);
  // A grid of arm postures over the table (a2 tips the arm, a4 and a6 bend the elbow and the wrist): wherever the
  // sampling finds a checked part under 2 cm the supervisor trips naming the closest (to the sampling step), and
  // nowhere else; the wrist side (link 5, wrist, flange, sensor) is named too, not links 1-4 only.
  const model::AlignedBox& table = b.supervisor.config().table_b_m;
  std::set<std::string> named;
  int trips = 0;
  for (const double a2 : {1.2, 1.4, 1.6, 1.8, 2.0}) {
    for (const double a4 : {-1.2, -0.6, 0.0, 0.6, 1.2}) {
      for (const double a6 : {-1.2, 0.0, 1.2}) {
        JointVector q;
        q << 0.0, a2, 0.0, a4, 0.0, a6, 0.0;
        Bench bq;
        bq.measurement.q_msr_rad = q;
        const SupervisorVerdict v = bq.step();
        const std::map<std::string, double> sampled = sampled_clearances(bq.model, q, table);
        double min_m = 1e9;
        for (const auto& [name, clearance_m] : sampled) min_m = std::min(min_m, clearance_m);
        if (min_m > 0.0201) {
          EXPECT_TRUE(v.ok()) << q.transpose() << ": " << v.reason;
          continue;
        }
        if (min_m > 0.0199) continue;  // at the limit, within the sampling step
        ++trips;
        ASSERT_EQ(v.code, FaultCode::link_clearance) << q.transpose();
        EXPECT_NEAR(v.value, min_m, 1e-4) << q.transpose();  // sampling step <= 0.2 m / 4000
        const std::string reason(v.reason);
        const std::string name = reason.substr(0, reason.find(' '));
        EXPECT_EQ(reason, name + " too close to the table");
        ASSERT_TRUE(sampled.count(name)) << reason;
        EXPECT_NEAR(sampled.at(name), min_m, 2e-4) << q.transpose() << ": " << reason;
        named.insert(name);
      }
    }
  }
  EXPECT_GE(trips, 10);
  EXPECT_TRUE(named.count("link_4")) << "link 4 named in no posture";
  EXPECT_TRUE(named.count("link_5") || named.count("wrist") || named.count("flange") || named.count("ft_sensor"))
      << "no wrist-side part named";
  b.measurement.q_msr_rad << 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(b.step().code, FaultCode::link_clearance);
  // Lowering the believed table below the arm clears it; switching the check off too.
  SupervisorConfig low;
  low.table_b_m.min_m.z() = -0.5;
  low.table_b_m.max_m.z() = -0.45;
  Bench b_low(low);
  b_low.measurement.q_msr_rad = b.measurement.q_msr_rad;
  EXPECT_TRUE(b_low.run(3));
  SupervisorConfig off;
  off.link_clearance_min_m = 0.0;
  Bench b_off(off);
  b_off.measurement.q_msr_rad = b.measurement.q_msr_rad;
  EXPECT_TRUE(b_off.run(3));
  EXPECT_FALSE(std::isfinite(b_off.supervisor.link_clearance_m()));
}

TEST(Supervisor, LinkClearanceFollowsTheSurfaceFoundAtContact) {
  // A posture whose closest part is above the table's top face: the surface the palm found 15 mm lower (or
  // higher) than believed moves the believed table with it, so the clearance grows (shrinks) by exactly that.
  JointVector q;
  q << 0.0, 1.4, 0.0, -0.6, 0.0, 0.0, 0.0;  // link 4 over the table, 6 cm above its top
  Bench nominal;
  nominal.measurement.q_msr_rad = q;
  nominal.step();
  const double clearance_m = nominal.supervisor.link_clearance_m();
  ASSERT_TRUE(std::isfinite(clearance_m));
  ASSERT_GT(clearance_m, 0.02);
  for (const double error_m : {-0.015, 0.015}) {
    Bench shifted;
    shifted.measurement.q_msr_rad = q;
    shifted.status.surface_height_error_m = error_m;
    shifted.step();
    EXPECT_NEAR(shifted.supervisor.link_clearance_m(), clearance_m - error_m, 1e-9) << error_m;
  }
  // A surface found higher by that clearance less 1 cm puts the believed table within the limit: it stops.
  Bench raised;
  raised.measurement.q_msr_rad = q;
  raised.status.surface_height_error_m = clearance_m - 0.01;
  EXPECT_EQ(raised.step().code, FaultCode::link_clearance);
}

TEST(Supervisor, CheckAndFilterAllocateNothing) {
  Bench b;
  ASSERT_TRUE(b.run(2));
  test::AllocationScope scope;
  int faults = 0;
  for (int k = 0; k < 1000; ++k) {
    b.supervisor.filter_ft(b.measurement.ft_raw_s);
    b.supervisor.filter_q(b.measurement.q_msr_rad);
    b.status.pressing_force_N = (k % 100 == 0) ? 20.0 : 3.0;  // include the fault path
    faults += b.step().ok() ? 0 : 1;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(faults, 10);
}

}  // namespace
}  // namespace hfpc::task
