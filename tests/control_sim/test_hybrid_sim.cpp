// SPDX-License-Identifier: Apache-2.0
// HybridController closed loop in the MuJoCo world (issue 4): free-space regulation, an internal-motion
// disturbance on the elbow, pressing the flat table at 3 N without and with sensor noise, on every arm of arms/
// (issue 16: the LWR4+ at 3 ms, the Panda at 1 ms, each from its arm file).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>

#include "control/hybrid_controller.hpp"
#include "control_sim_rig.hpp"
#include "support/alloc_counter.hpp"

namespace hfpc::control_sim {
namespace {

/// One simulated robot driven by the hybrid controller through the FRI-like interface.
class HybridRig {
 public:
  HybridRig(const TestArm& arm, const sim::WorldConfig& world, const Vector3& p_start_ws,
            const control::HybridControllerConfig& config)
      : robot_(world),
        data_(robot_.believed_model()),
        sensing_(robot_.believed_model(), arm.arm().frames, config.velocity_smoothing_time_constant_s) {
    const JointVector q0 = palm_down_q(arm, robot_, p_start_ws);
    robot_.reset(q0);
    sensing_.reset(q0);
    controller_.configure(robot_.believed_model(), config);
    const RobotMeasurement measurement = robot_.measure();
    const control::Outcome activated =
        controller_.activate(measurement, sensing_.update(measurement, world.control_period_s));
    if (!activated.ok) throw std::runtime_error("HybridRig: activation refused: " + activated.message);
  }

  /// Control cycles through app::run_control_loop until the robot's clock reaches t_end_s; after(measurement)
  /// sees each cycle once the controller has run, before the robot steps.
  template <class After>
  void run_until(double t_end_s, After&& after) {
    auto command_for = [this](const RobotMeasurement& measurement) {
      const double dt = dt_s();
      const hfpc::test::AllocationScope allocations;
      const Wrench& contact_wrench_s = sensing_.update(measurement, dt);
      const RobotCommand command = controller_.update(measurement.time_s, dt, measurement, contact_wrench_s);
      control_allocations_ += allocations.count();
      return command;
    };
    control_sim::run_until(robot_, t_end_s, command_for, after);
  }
  /// n control cycles.
  void run_cycles(int n) {
    run_until(time_s() + (n - 0.5) * dt_s(), [](const RobotMeasurement&) {});
  }
  /// The control cycles of duration_s (a whole number of cycles).
  void run_for(double duration_s) {
    run_until(time_s() + duration_s - 0.5 * dt_s(), [](const RobotMeasurement&) {});
  }

  double dt_s() const { return robot_.config().control_period_s; }
  double time_s() const { return robot_.measure().time_s; }
  sim::SimulatedRobot& robot() { return robot_; }
  model::RobotData& data() { return data_; }
  control::HybridController& controller() { return controller_; }
  const SensingChain& sensing() const { return sensing_; }
  /// Heap allocations made by the sensing chain and the controller inside cycle() (must stay 0).
  std::size_t control_allocations() const { return control_allocations_; }

 private:
  sim::SimulatedRobot robot_;
  model::RobotData data_;
  SensingChain sensing_;
  control::HybridController controller_;
  std::size_t control_allocations_ = 0;
};

control::HybridControllerConfig position_only_config(const TestArm& arm) {
  control::HybridControllerConfig config = hybrid_config(arm);
  config.force_controlled = {false, false, false, false, false, false};
  return config;
}

class HybridSim : public ::testing::TestWithParam<ArmCase> {
 protected:
  const TestArm& arm() const { return test_arm(GetParam()); }
};

TEST_P(HybridSim, FreeSpaceRegulationFiveCentimetresTenDegrees) {
  HybridRig rig(arm(), world_config(arm(), false), Vector3(0.0, 0.0, 0.10), position_only_config(arm()));
  rig.run_cycles(1);
  const Vector6 x_start = rig.controller().status().x_ws;
  Vector6 goal = x_start;
  goal.head<3>() += Vector3(0.03, 0.0, 0.04);  // 5 cm
  goal(3) += 10.0 * kDeg;                      // yaw (psi) by 10 degrees
  const double motion_s = 2.0;
  const double t0 = rig.time_s();
  rig.controller().set_pose_target(t0, goal, motion_s);
  double max_tracking_m = 0.0;
  bool saturated = false;
  rig.run_until(t0 + motion_s + 1.5, [&](const RobotMeasurement& measurement) {
    const control::HybridStatus& s = rig.controller().status();
    ASSERT_EQ(s.reason, control::ControlReason::ok);
    max_tracking_m = std::max(max_tracking_m, (s.x_ws - s.x_ref_ws).head<3>().norm());
    saturated = saturated || measurement.torque_saturated;
  });
  const Pose T_ws_ee = true_pose_ws(rig.robot(), rig.data(), arm().arm().frames.contact);
  const double position_error_m = (T_ws_ee.translation() - goal.head<3>()).norm();
  const double attitude_error_rad = rotation_angle_rad(T_ws_ee.linear(), model::zyz_to_rotation(goal.tail<3>()));
  std::printf("free space: max tracking %.3f mm, final %.4f mm, %.4f deg\n", 1e3 * max_tracking_m,
              1e3 * position_error_m, attitude_error_rad / kDeg);
  EXPECT_FALSE(saturated);
  EXPECT_EQ(rig.control_allocations(), 0u);
  EXPECT_LT(max_tracking_m, 0.002);
  EXPECT_LT(position_error_m, 0.0005);
  EXPECT_LT(attitude_error_rad, 0.2 * kDeg);
}

TEST_P(HybridSim, ElbowPushLeavesTheHandAndReturnsTheInternalMotion) {
  HybridRig rig(arm(), world_config(arm(), false), Vector3(0.0, 0.0, 0.10), position_only_config(arm()));
  sim::SimulatedRobot& robot = rig.robot();
  const std::string& palm = arm().arm().frames.contact;
  const int link4_body = mj_name2id(robot.mj_model(), mjOBJ_BODY, arm().arm().frames.elbow_height.c_str());
  ASSERT_GE(link4_body, 0);
  rig.run_for(0.3);
  const Pose T_ws_ee_start = true_pose_ws(robot, rig.data(), palm);
  const std::string& elbow = arm().arm().frames.elbow_height;
  const Vector3 p_ws_elbow_start = true_pose_ws(robot, rig.data(), elbow).translation();
  const double z_l4_des_m = rig.controller().status().z_l4_des_m;
  const double phi_l5_des_rad = rig.controller().status().x_im[5];
  const ElbowPush push{arm(), robot, rig.data(), link4_body, 20.0};  // N
  const double t_push = rig.time_s(), push_s = 0.3, settle_s = 3.0;
  double max_hand_m = 0.0, max_hand_rad = 0.0, max_elbow_m = 0.0, max_l4_m = 0.0, max_l5_rad = 0.0;
  mjData* d = robot.mj_data();
  rig.run_until(t_push + push_s + settle_s, [&](const RobotMeasurement& measurement) {
    const bool pushing = measurement.time_s < t_push + push_s;
    push.apply(d, pushing);
    const control::HybridStatus& s = rig.controller().status();
    ASSERT_EQ(s.reason, control::ControlReason::ok);
    const Pose T_ws_ee = true_pose_ws(robot, rig.data(), palm);
    max_hand_m = std::max(max_hand_m, (T_ws_ee.translation() - T_ws_ee_start.translation()).norm());
    max_hand_rad = std::max(max_hand_rad, rotation_angle_rad(T_ws_ee.linear(), T_ws_ee_start.linear()));
    const Vector3 p_ws_elbow = true_pose_ws(robot, rig.data(), elbow).translation();
    max_elbow_m = std::max(max_elbow_m, (p_ws_elbow - p_ws_elbow_start).norm());
    max_l4_m = std::max(max_l4_m, std::abs(s.x_im[2] - z_l4_des_m));
    max_l5_rad = std::max(max_l5_rad, std::abs(model::wrap_angle(s.x_im[5] - phi_l5_des_rad)));
  });
  const control::HybridStatus& s = rig.controller().status();
  const double final_l4_m = std::abs(s.x_im[2] - z_l4_des_m);
  const double final_l5_rad = std::abs(model::wrap_angle(s.x_im[5] - phi_l5_des_rad));
  const double final_elbow_m = (true_pose_ws(robot, rig.data(), elbow).translation() - p_ws_elbow_start).norm();
  std::printf(
      "elbow push %.1f N for %.1f s: hand max %.4f mm, %.3f deg; elbow max %.2f mm, after %.1f s %.4f mm; link-4 "
      "height max %.2f mm, after %.4f mm; link-5 phi max %.3f deg, after %.4f deg\n",
      push.force_b.norm(), push_s, 1e3 * max_hand_m, max_hand_rad / kDeg, 1e3 * max_elbow_m, settle_s,
      1e3 * final_elbow_m, 1e3 * max_l4_m, 1e3 * final_l4_m, max_l5_rad / kDeg, final_l5_rad / kDeg);
  // The push really moved the elbow (mostly sideways: on the Panda its height by 1.5 mm only), and it came back.
  EXPECT_GT(max_elbow_m, 0.003);
  EXPECT_LT(final_elbow_m, 0.1 * max_elbow_m);
  EXPECT_LT(max_hand_m, 0.001);
  EXPECT_LT(final_l4_m, 0.1 * max_l4_m);
  EXPECT_LT(final_l5_rad, 0.1 * max_l5_rad + 1e-4);
}

struct PressResult {
  double max_true_error_N = 0.0;      ///< steady state, ground-truth contact force vs set point
  double max_measured_error_N = 0.0;  ///< steady state, compensated measurement vs set point
  double rms_true_error_N = 0.0;
  double min_pad_compression_m = 1.0;  ///< from the first contact on
  double min_steady_pad_compression_m = 1.0;
  int cycles_without_contact = 0;  ///< from the first contact on
  bool saturated = false;
  std::size_t control_allocations = 0;
};

/// Press the table at 3 N; with `integral` the force integral switches on at the first touch, as ContactTask does.
PressResult press_table(const TestArm& arm, const sim::WorldConfig& world, bool integral = false) {
  HybridRig rig(arm, world, Vector3(0.0, 0.0, 0.01), hybrid_config(arm));
  const double force_N = 3.0, ramp_s = 1.0, settle_s = 3.0, hold_s = 3.0;
  const double t0 = rig.time_s();
  rig.controller().set_pressing_force(t0, force_N, ramp_s);
  PressResult r;
  bool touched = false;
  double sum_sq = 0.0;
  int samples = 0;
  rig.run_until(t0 + settle_s + hold_s, [&](const RobotMeasurement& measurement) {
    r.saturated = r.saturated || measurement.torque_saturated;
    const sim::GroundTruth truth = rig.robot().ground_truth();
    if (integral && !touched && truth.pad_compression_m > 0.0) rig.controller().set_force_integral(true);
    touched = touched || truth.pad_compression_m > 0.0;
    if (touched) {
      r.min_pad_compression_m = std::min(r.min_pad_compression_m, truth.pad_compression_m);
      if (truth.hand_contact_count == 0) ++r.cycles_without_contact;
    }
    if (measurement.time_s < t0 + settle_s) return;
    r.min_steady_pad_compression_m = std::min(r.min_steady_pad_compression_m, truth.pad_compression_m);
    const double true_error_N = truth.contact_wrench_ws_at_palm[2] - force_N;
    const double measured_N = rig.sensing().compensator().wrench_at_contact_ws(rig.robot().table_frame())[2];
    r.max_true_error_N = std::max(r.max_true_error_N, std::abs(true_error_N));
    r.max_measured_error_N = std::max(r.max_measured_error_N, std::abs(measured_N - force_N));
    sum_sq += true_error_N * true_error_N;
    ++samples;
  });
  r.rms_true_error_N = std::sqrt(sum_sq / samples);
  r.control_allocations = rig.control_allocations();
  return r;
}

TEST_P(HybridSim, PressesTheTableAtThreeNewtonsNoiseOff) {
  const PressResult r = press_table(arm(), world_config(arm(), false));
  std::printf(
      "press 3 N, noise off: steady max |err| true %.4f N, measured %.4f N, RMS %.4f N; min pad compression "
      "%.2f mm (steady %.3f mm)\n",
      r.max_true_error_N, r.max_measured_error_N, r.rms_true_error_N, 1e3 * r.min_pad_compression_m,
      1e3 * r.min_steady_pad_compression_m);
  EXPECT_LT(r.max_true_error_N, 0.05);
  EXPECT_LT(r.max_measured_error_N, 0.05);
  EXPECT_GT(r.min_pad_compression_m, 0.0);
  EXPECT_EQ(r.cycles_without_contact, 0);
  EXPECT_FALSE(r.saturated);
  EXPECT_EQ(r.control_allocations, 0u);
}

TEST_P(HybridSim, PressesTheTableAtThreeNewtonsWithSensorNoise) {
  const PressResult r = press_table(arm(), world_config(arm(), true));
  std::printf(
      "press 3 N, default noise, 8 Hz filter: steady RMS %.4f N, max %.4f N; min pad compression %.2f mm "
      "(steady %.3f mm)\n",
      r.rms_true_error_N, r.max_true_error_N, 1e3 * r.min_pad_compression_m, 1e3 * r.min_steady_pad_compression_m);
  EXPECT_LT(r.rms_true_error_N, 0.15);
  EXPECT_GT(r.min_pad_compression_m, 0.0);
  EXPECT_EQ(r.cycles_without_contact, 0);
  EXPECT_FALSE(r.saturated);
  EXPECT_EQ(r.control_allocations, 0u);
}

// Arm links 10 % heavier than the URDF: the robot's gravity compensation (URDF values) leaves a torque the
// controller does not model. The force law of eq. 8 has no integral term, so this shows as a steady force bias;
// it must stay bounded, without loss of contact.
TEST_P(HybridSim, HeavierLinksGiveABoundedSteadyForceBias) {
  sim::WorldConfig world = world_config(arm(), false);
  world.mismatch.link_mass_scale = 1.1;
  // Eq. 8 alone leaves the unmodelled weight as a bias f / (Lambda_z K_f); the force integral removes it.
  const PressResult r = press_table(arm(), world, true);
  std::printf("press 3 N, links +10 %% mass: steady max |err| true %.4f N, measured %.4f N, RMS %.4f N\n",
              r.max_true_error_N, r.max_measured_error_N, r.rms_true_error_N);
  EXPECT_LT(r.max_true_error_N, 0.25);
  EXPECT_GT(r.min_pad_compression_m, 0.0);
  EXPECT_EQ(r.cycles_without_contact, 0);
  EXPECT_FALSE(r.saturated);
}

INSTANTIATE_TEST_SUITE_P(Arms, HybridSim, ::testing::Values(lwr_case(), panda_case()), arm_case_name);

}  // namespace
}  // namespace hfpc::control_sim
