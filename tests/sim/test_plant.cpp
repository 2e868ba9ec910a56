// SPDX-License-Identifier: Apache-2.0
// The realistic plant (WorldConfig::plant, docs/sim.md): each effect by an independent route, one effect on at a
// time, and the ideal profile as exactly the perfect twin.
#include <gtest/gtest.h>

#include <cmath>

#include <mujoco/mujoco.h>

#include "sim/ft_sensor_model.hpp"
#include "sim_test_support.hpp"
#include "support/alloc_counter.hpp"

namespace hfpc::sim::test {
namespace {

/// Realistic profile with every effect off: the starting point of the one-effect tests.
WorldConfig no_effects() {
  WorldConfig c = test_config();
  c.plant.profile = PlantProfile::realistic;
  PlantConfig& p = c.plant;
  p.inertials_urdf_path.clear();
  p.joint_coulomb_Nm.setZero();
  p.joint_viscous_Nms_per_rad.setZero();
  p.stiction_factor = 1.0;
  p.krc_payload_error_kg = 0.0;
  p.command_delay_cycles = 0;
  p.torque_time_constant_s = 0.0;
  p.timestamp_jitter_s = 0.0;
  p.lost_datagram_probability = 0.0;
  p.joint_position_resolution_rad = WorldConfig::kIdealJointResolution_rad;
  p.joint_torque_noise_sigma_Nm = 0.0;
  p.joint_torque_offset_Nm = 0.0;
  c.ft.sample_rate_Hz = 0.0;
  c.ft.latency_s = 0.0;
  c.ft.force_drift_N_per_sqrt_s = 0.0;
  return c;
}

/// A mid-workspace configuration with the hand free.
JointVector free_q() {
  JointVector q;
  q << 0.3, 0.5, -0.2, -1.2, 0.4, 0.8, -0.3;
  return q;
}

/// A command sequence that excites every joint a little.
JointVector wiggle(int k) {
  JointVector tau;
  for (int i = 0; i < kNumJoints; ++i) tau[i] = 0.3 * std::sin(0.05 * k + i);
  return tau;
}

TEST(Plant, IdealProfileIsExactlyTheRealisticOneWithEveryEffectOff) {
  WorldConfig ideal = test_config();
  ideal.plant.profile = PlantProfile::ideal;
  SimulatedRobot a(ideal);
  SimulatedRobot b(no_effects());
  a.reset(free_q());
  b.reset(free_q());
  for (int k = 0; k < 300; ++k) {
    RobotCommand cmd;
    cmd.tau_add_Nm = wiggle(k);
    a.command(cmd);
    b.command(cmd);
    a.step_cycle();
    b.step_cycle();
    const RobotMeasurement ma = a.measure(), mb = b.measure();
    ASSERT_EQ(ma.q_msr_rad, mb.q_msr_rad) << "cycle " << k;
    ASSERT_EQ(ma.tau_msr_Nm, mb.tau_msr_Nm) << "cycle " << k;
    ASSERT_EQ(ma.ft_raw_s, mb.ft_raw_s) << "cycle " << k;
    ASSERT_EQ(ma.time_s, mb.time_s) << "cycle " << k;
  }
  // And the echo of the effective values says so.
  const WorldConfig e = ideal.effective();
  EXPECT_EQ(e.plant.command_delay_cycles, 0);
  EXPECT_EQ(e.plant.joint_coulomb_Nm.norm(), 0.0);
  EXPECT_TRUE(e.plant.inertials_urdf_path.empty());
  EXPECT_EQ(e.ft.latency_s, 0.0);
}

TEST(Plant, RealisticDefaultsDifferFromTheIdealTwin) {
  WorldConfig realistic = test_config();
  realistic.plant.profile = PlantProfile::realistic;
  WorldConfig ideal = test_config();
  ideal.plant.profile = PlantProfile::ideal;
  SimulatedRobot a(realistic), b(ideal);
  a.reset(free_q());
  b.reset(free_q());
  for (int k = 0; k < 100; ++k) {
    a.step_cycle();
    b.step_cycle();
  }
  EXPECT_GT((a.ground_truth().q_rad - b.ground_truth().q_rad).norm(), 1e-6);
  // The KRC's model is the identified parameter set: heavier links than the controller's URDF.
  EXPECT_GT(a.krc_model().body_inertia(0).mass_kg, a.believed_model().body_inertia(0).mass_kg + 1.0);
}

TEST(Plant, CommandDelayShiftsTheAppliedTorqueByOneCycle) {
  WorldConfig c = no_effects();
  c.plant.command_delay_cycles = 1;
  SimulatedRobot robot(c);
  robot.reset(free_q());
  JointVector previous = JointVector::Zero();
  for (int k = 0; k < 50; ++k) {
    RobotCommand cmd;
    cmd.tau_add_Nm = wiggle(k);
    robot.command(cmd);
    robot.step_cycle();
    EXPECT_EQ(robot.applied_command_Nm(), previous) << "cycle " << k;
    previous = cmd.tau_add_Nm;
  }
}

TEST(Plant, TorqueLoopStepResponseFollowsItsTimeConstant) {
  WorldConfig c = no_effects();
  c.plant.torque_time_constant_s = 0.001;
  c.control_period_s = c.physics_timestep_s;  // see the response at every physics step
  SimulatedRobot robot(c);
  robot.reset(free_q());
  // Joint a1 turns about the vertical: the KRC's gravity term on it is zero, so the applied torque is the lag's
  // response to the step alone.
  RobotCommand cmd;
  cmd.tau_add_Nm[0] = 1.0;
  robot.command(cmd);
  double t_63_s = -1.0;
  for (int n = 1; n <= 20; ++n) {
    robot.step_cycle();
    const double t = n * c.physics_timestep_s;
    const double expected = 1.0 - std::exp(-t / c.plant.torque_time_constant_s);
    EXPECT_NEAR(robot.applied_joint_torque_Nm()[0], expected, 1e-9) << "t = " << t;
    if (t_63_s < 0.0 && robot.applied_joint_torque_Nm()[0] >= 1.0 - std::exp(-1.0) - 1e-12) t_63_s = t;
  }
  EXPECT_NEAR(t_63_s, c.plant.torque_time_constant_s, 0.5 * c.physics_timestep_s);
}

/// Joint a1's travel in `duration_s` under a constant added torque (gravity-free axis), the arm at rest first.
double a1_travel(const WorldConfig& c, double tau_Nm, double duration_s) {
  SimulatedRobot robot(c);
  robot.reset(free_q());
  RobotCommand cmd;
  cmd.tau_add_Nm[0] = tau_Nm;
  const double q0 = robot.ground_truth().q_rad[0];
  const int cycles = static_cast<int>(duration_s / c.control_period_s);
  for (int k = 0; k < cycles; ++k) {
    robot.command(cmd);
    robot.step_cycle();
  }
  return robot.ground_truth().q_rad[0] - q0;
}

TEST(Plant, FrictionHoldsAJointBelowBreakAwayAndLetsGoAbove) {
  WorldConfig c = no_effects();
  c.plant.joint_coulomb_Nm.setConstant(0.5);
  c.plant.stiction_factor = 1.2;  // break-away 0.6 Nm
  c.plant.joint_viscous_Nms_per_rad.setConstant(0.3);
  const double frictionless = a1_travel(no_effects(), 0.5, 0.5);
  const double held = a1_travel(c, 0.5, 0.5);
  const double released = a1_travel(c, 0.9, 0.5);
  EXPECT_GT(frictionless, 0.05);    // the same torque turns a free joint visibly
  EXPECT_LT(std::abs(held), 1e-4);  // below break-away: stuck (the soft constraint creeps < 0.1 mrad)
  EXPECT_GT(released, 0.02);        // above it: turns
  EXPECT_LT(released, frictionless * 1.8 * 0.9 / 0.5);  // but slower than without friction at that torque
}

TEST(Plant, LoadDataErrorShowsAsTheHandsMissingWeight) {
  WorldConfig c = no_effects();
  c.plant.krc_payload_error_kg = 0.065;
  c.pad.compliant = false;  // hand and pad one rigid payload
  c.ft.force_noise_sigma_N.setZero();
  c.ft.torque_noise_sigma_Nm.setZero();
  SimulatedRobot robot(c);
  const JointVector q0 = free_q();
  robot.reset(q0);
  // Hold q0 with a stiff joint PD on the true state (B(q) scaled, 30 rad/s, critically damped): at rest its
  // torque is what the KRC fails to compensate.
  const model::RobotModel& m = robot.believed_model();
  model::RobotData data(m);
  const double omega = 30.0;
  RobotCommand cmd;
  for (int k = 0; k < 1500; ++k) {
    const GroundTruth gt = robot.ground_truth();
    model::forward_kinematics(m, data, gt.q_rad);
    const JointVector a = omega * omega * (q0 - gt.q_rad) - 2.0 * omega * gt.qd_rad_s;
    cmd.tau_add_Nm = model::compute_mass_matrix(m, data) * a;
    robot.command(cmd);
    robot.step_cycle();
  }
  // Independent route: the missing weight as a wrench at S through the believed model's Jacobian.
  model::forward_kinematics(m, data, robot.ground_truth().q_rad);
  const model::FrameId s = m.frame_id("ft_sensor");
  Jacobian J_s;
  model::frame_jacobian(m, data, s, J_s);
  const Pose T_b_s = model::frame_pose(m, data, s);
  const model::BodyInertia hand = m.inertia_past_frame(s);
  const Vector3 weight_b = c.plant.krc_payload_error_kg * m.gravity_b();
  Wrench w_s;
  w_s << weight_b, (T_b_s.linear() * hand.com_m).cross(weight_b);
  const JointVector expected_Nm = -J_s.transpose() * w_s;
  EXPECT_LT((cmd.tau_add_Nm - expected_Nm).cwiseAbs().maxCoeff(), 2e-3)
      << "PD torque " << cmd.tau_add_Nm.transpose() << "\nexpected " << expected_Nm.transpose();
  EXPECT_GT(expected_Nm.cwiseAbs().maxCoeff(), 0.1);
  // The sensor weighs the true hand, heavier than the load data by the error.
  const double f_N = robot.measure().ft_raw_s.head<3>().norm();
  EXPECT_NEAR(f_N, (hand.mass_kg + c.plant.krc_payload_error_kg) * 9.81, 2e-3);
}

TEST(Plant, FtStreamIsHeldAtItsRateAndArrivesWithItsLatency) {
  FtSensorConfig config;
  config.force_noise_sigma_N.setZero();
  config.torque_noise_sigma_Nm.setZero();
  config.filter_cutoff_Hz = 0.0;  // the raw step, so only the timing shows
  config.sample_rate_Hz = 500.0;
  config.latency_s = 0.001;
  const double h = 0.0005;
  FtSensorModel sensor(config, h, 1);
  sensor.reset(Wrench::Zero(), 1);
  // Input: 0 until sample 7 (t = 3.5 ms), then a step to 1 N on fz; sample n is taken at t_n = n h.
  const auto input = [](int n) { return n >= 7 ? 1.0 : 0.0; };
  for (int n = 1; n <= 40; ++n) {
    Wrench w = Wrench::Zero();
    w[2] = input(n);
    sensor.sample(w);
    // Independent route: deliveries at every 2 ms; each carries what was sampled 1 ms before it.
    const double t = n * h;
    const int last_delivery_n = static_cast<int>(std::floor(t / 0.002 + 1e-9)) * 4;
    const double expected = last_delivery_n >= 4 ? input(last_delivery_n - 2) : 0.0;
    EXPECT_EQ(sensor.output()[2], expected) << "sample " << n;
  }
}

TEST(Plant, TheCycleKeepsEverySampleTheSensorStreamedAtItsRate) {
  // What krc-sim streams as a Net F/T box: each sample delivered during a cycle, at sample_rate_Hz, the last one
  // the reading of the measurement. 500 Hz against 3 ms cycles: 1 or 2 samples a cycle, 3 every 2 cycles.
  WorldConfig c = test_config();
  c.plant.profile = PlantProfile::realistic;  // the ideal profile samples every physics step
  c.ft.sample_rate_Hz = 500.0;
  SimulatedRobot robot(c);
  robot.reset(free_q());
  EXPECT_TRUE(robot.ft_samples_last_cycle().empty());
  std::size_t samples = 0;
  int cycles_whose_mean_differs = 0;
  constexpr int kCycles = 200;
  for (int k = 0; k < kCycles; ++k) {
    robot.step_cycle();
    const std::span<const Wrench> cycle = robot.ft_samples_last_cycle();
    ASSERT_GE(cycle.size(), 1u) << k;
    ASSERT_LE(cycle.size(), 2u) << k;
    const RobotMeasurement m = robot.measure();
    EXPECT_EQ(cycle.back(), m.ft_raw_s) << k;
    // The cycle's mean record: the two samples' midpoint, or the one sample itself.
    const Wrench mean_s = cycle.size() == 2 ? Wrench(0.5 * (cycle[0] + cycle[1])) : cycle[0];
    EXPECT_LT((m.ft_cycle_mean_s - mean_s).norm(), 1e-12) << k;
    cycles_whose_mean_differs += (m.ft_cycle_mean_s - m.ft_raw_s).norm() > 1e-9 ? 1 : 0;
    samples += cycle.size();
  }
  EXPECT_GT(cycles_whose_mean_differs, 0) << "the sensor noise makes two samples differ";
  EXPECT_EQ(robot.ft_deliveries(), samples);
  // A bias command zeroes the reading; the cycle's samples before it carry the old offset and leave the mean.
  while (robot.ft_samples_last_cycle().size() < 2) robot.step_cycle();
  robot.ft_bias();
  const RobotMeasurement biased = robot.measure();
  EXPECT_EQ(biased.ft_cycle_mean_s, biased.ft_raw_s);
  EXPECT_LT(biased.ft_raw_s.norm(), 1e-12);
  // 200 cycles of 3 ms at 500 Hz: 1.2 s, 600 samples (one either way at the ends).
  EXPECT_NEAR(static_cast<double>(samples), kCycles * c.control_period_s * 500.0, 1.0);
}

TEST(Plant, JointSensingIsQuantisedAndTheTorqueNoisyWithAnOffset) {
  WorldConfig c = no_effects();
  c.plant.joint_position_resolution_rad = 1e-5;
  c.plant.joint_torque_noise_sigma_Nm = 0.05;
  c.plant.joint_torque_offset_Nm = 0.1;
  SimulatedRobot robot(c);
  robot.reset(free_q());
  const int n = 2000;
  JointVector sum = JointVector::Zero(), sum_sq = JointVector::Zero();
  for (int k = 0; k < n; ++k) {
    robot.step_cycle();
    const RobotMeasurement m = robot.measure();
    for (int i = 0; i < kNumJoints; ++i) {
      const double steps = m.q_msr_rad[i] / 1e-5;
      ASSERT_NEAR(steps, std::round(steps), 1e-6);
      ASSERT_LE(std::abs(m.q_msr_rad[i] - robot.ground_truth().q_rad[i]), 0.5e-5 + 1e-12);
    }
    const JointVector e = m.tau_msr_Nm - robot.applied_joint_torque_Nm();
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double mean = sum[i] / n;
    const double sd = std::sqrt(sum_sq[i] / n - mean * mean);
    EXPECT_NEAR(mean, (i % 2 == 0 ? 0.1 : -0.1), 4.0 * 0.05 / std::sqrt(n)) << "joint " << i;
    EXPECT_NEAR(sd, 0.05, 0.005) << "joint " << i;
  }
}

TEST(Plant, TimeStampsJitterAndLostDatagramsKeepTheLastCommand) {
  WorldConfig c = no_effects();
  c.plant.timestamp_jitter_s = 1e-4;
  c.plant.lost_datagram_probability = 0.2;
  SimulatedRobot robot(c);
  robot.reset(free_q());
  int lost = 0, jittered = 0;
  const int n = 2000;
  JointVector previous = JointVector::Zero();
  for (int k = 0; k < n; ++k) {
    RobotCommand cmd;
    cmd.tau_add_Nm = wiggle(k);
    robot.command(cmd);
    robot.step_cycle();
    if (robot.applied_command_Nm() == cmd.tau_add_Nm) {
      previous = cmd.tau_add_Nm;
    } else {
      EXPECT_EQ(robot.applied_command_Nm(), previous) << "a lost command must leave the last one";
      ++lost;
    }
    const double offset = robot.measure().time_s - robot.ground_truth().time_s;
    EXPECT_LE(std::abs(offset), 1e-4 + 1e-12);
    if (std::abs(offset) > 1e-6) ++jittered;
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 0.03);
  EXPECT_GT(jittered, n * 9 / 10);
}

TEST(Plant, RealisticCycleDoesNotAllocate) {
  WorldConfig c = test_config();
  c.plant.profile = PlantProfile::realistic;
  SimulatedRobot robot(c);
  robot.reset(free_q());
  RobotCommand cmd;
  robot.step_cycle();
  const std::size_t before = hfpc::test::heap_allocation_count();
  for (int k = 0; k < 100; ++k) {
    cmd.tau_add_Nm = wiggle(k);
    robot.command(cmd);
    robot.step_cycle();
    const RobotMeasurement m = robot.measure();
    ASSERT_TRUE(m.q_msr_rad.allFinite());
  }
  EXPECT_EQ(hfpc::test::heap_allocation_count(), before);
}

TEST(Plant, BadPlantParametersGiveClearErrors) {
  const auto expect_invalid = [](WorldConfig c, const std::string& name) {
    try {
      c.validate();
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  WorldConfig c = test_config();
  c.plant.command_delay_cycles = 9;
  expect_invalid(c, "plant.command_delay_cycles");
  c = test_config();
  c.plant.joint_coulomb_Nm[3] = -0.1;
  expect_invalid(c, "plant.joint_coulomb_Nm[3]");
  c = test_config();
  c.plant.torque_time_constant_s = std::nan("");
  expect_invalid(c, "plant.torque_time_constant_s");
  c = test_config();
  c.ft.latency_s = 0.5;
  expect_invalid(c, "ft.latency_s");
  c = test_config();
  c.ft.sample_rate_Hz = 5000.0;  // above the 1 kHz physics rate
  expect_invalid(c, "ft.sample_rate_Hz");
  EXPECT_THROW(plant_profile_from_string("perfect"), std::invalid_argument);
  c = test_config();
  c.plant.joint_friction_scale = -0.5;
  expect_invalid(c, "plant.joint_friction_scale");
}

TEST(Plant, FrictionScaleMultipliesBothFrictionVectors) {
  WorldConfig c;
  c.plant.joint_friction_scale = 2.0;
  const WorldConfig e = c.effective();
  const PlantConfig defaults;
  EXPECT_EQ(e.plant.joint_coulomb_Nm, 2.0 * defaults.joint_coulomb_Nm);
  EXPECT_EQ(e.plant.joint_viscous_Nms_per_rad, 2.0 * defaults.joint_viscous_Nms_per_rad);
  EXPECT_EQ(e.plant.joint_friction_scale, 1.0);  // applied once: effective() of the result changes nothing
  EXPECT_EQ(e.effective().plant.joint_coulomb_Nm, e.plant.joint_coulomb_Nm);
}

}  // namespace
}  // namespace hfpc::sim::test
