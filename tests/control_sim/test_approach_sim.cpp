// SPDX-License-Identifier: Apache-2.0
// ApproachController closed loop in the MuJoCo world (issue 4): a goal 40 cm away reached in 3 s, never touching a
// joint limit; an unreachable goal is refused before anything moves; on every arm of arms/ (issue 16).
#include <algorithm>
#include <cstdio>

#include "control/approach_controller.hpp"
#include "control_sim_rig.hpp"

namespace hfpc::control_sim {
namespace {

/// Smallest distance of q to any joint position limit.
double limit_clearance_rad(const model::RobotModel& model, const JointVector& q) {
  const auto& limits = model.limits();
  return std::min((q - limits.position_min_rad).minCoeff(), (limits.position_max_rad - q).minCoeff());
}

class ApproachRig {
 public:
  ApproachRig(const TestArm& arm, const Vector3& p_start_ws)
      : robot_(world_config(arm, false)), data_(robot_.believed_model()) {
    robot_.reset(palm_down_q(arm, robot_, p_start_ws));
    controller_.configure(robot_.believed_model(), approach_config(arm));
    const control::Outcome activated = controller_.activate(robot_.measure());
    if (!activated.ok) throw std::runtime_error("ApproachRig: activation refused: " + activated.message);
  }
  /// Control cycles through app::run_control_loop until the robot's clock reaches t_end_s; after(measurement)
  /// sees each cycle once the controller has run, before the robot steps.
  template <class After>
  void run_until(double t_end_s, After&& after) {
    auto command_for = [this](const RobotMeasurement& measurement) {
      return controller_.update(measurement.time_s, robot_.config().control_period_s, measurement);
    };
    control_sim::run_until(robot_, t_end_s, command_for, after);
  }
  double time_s() const { return robot_.measure().time_s; }
  sim::SimulatedRobot& robot() { return robot_; }
  model::RobotData& data() { return data_; }
  control::ApproachController& controller() { return controller_; }

 private:
  sim::SimulatedRobot robot_;
  model::RobotData data_;
  control::ApproachController controller_;
};

class ApproachSim : public ::testing::TestWithParam<ArmCase> {
 protected:
  const TestArm& arm() const { return test_arm(GetParam()); }
};

TEST_P(ApproachSim, GoalFortyCentimetresAwayReachedInThreeSeconds) {
  const Vector3 p_start_ws(0.0, -0.2, 0.12), p_goal_ws(0.0, 0.2, 0.12);
  ApproachRig rig(arm(), p_start_ws);
  const std::string& palm = arm().arm().frames.contact;
  Pose T_ws_goal = Pose::Identity();
  T_ws_goal.translation() = p_goal_ws;
  T_ws_goal.linear() = sim::palm_down_rotation_ws(kWorkingYaw_rad);
  const Vector3 p_now_ws = true_pose_ws(rig.robot(), rig.data(), palm).translation();
  ASSERT_NEAR((p_goal_ws - p_now_ws).norm(), 0.40, 1e-6);
  const double t0 = rig.time_s(), motion_s = 2.5, reached_s = 3.0;
  const control::Outcome planned = rig.controller().plan_to_ws(t0, T_ws_goal, motion_s);
  ASSERT_TRUE(planned.ok) << planned.message;
  bool limit_hit = false, saturated = false;
  double min_clearance_rad = 10.0;
  const model::RobotModel& model = rig.robot().believed_model();
  rig.run_until(t0 + reached_s, [&](const RobotMeasurement& measurement) {
    limit_hit = limit_hit || measurement.joint_limit_hit;
    saturated = saturated || measurement.torque_saturated;
    min_clearance_rad = std::min(min_clearance_rad, limit_clearance_rad(model, measurement.q_msr_rad));
  });
  const Pose T_ws_ee = true_pose_ws(rig.robot(), rig.data(), palm);
  const double position_error_m = (T_ws_ee.translation() - p_goal_ws).norm();
  const double attitude_error_rad = rotation_angle_rad(T_ws_ee.linear(), T_ws_goal.linear());
  std::printf("approach 40 cm in %.1f s: error at %.1f s %.4f mm, %.4f deg; min limit clearance %.3f rad\n", motion_s,
              reached_s, 1e3 * position_error_m, attitude_error_rad / kDeg, min_clearance_rad);
  EXPECT_FALSE(limit_hit);
  EXPECT_FALSE(saturated);
  EXPECT_LT(position_error_m, 0.001);
  EXPECT_LT(attitude_error_rad, 0.5 * kDeg);
}

TEST_P(ApproachSim, UnreachableGoalIsRefusedBeforeMoving) {
  ApproachRig rig(arm(), Vector3(0.0, 0.0, 0.12));
  const JointVector q_start = rig.robot().ground_truth().q_rad;
  Pose T_ws_goal = Pose::Identity();
  T_ws_goal.translation() = Vector3(1.5, 0.0, 0.12);  // >= 2.1 m from the base: beyond either arm's 1.2 m reach
  T_ws_goal.linear() = sim::palm_down_rotation_ws(kWorkingYaw_rad);
  const control::Outcome planned = rig.controller().plan_to_ws(rig.time_s(), T_ws_goal, 3.0);
  EXPECT_FALSE(planned.ok);
  EXPECT_FALSE(planned.message.empty());
  std::printf("unreachable goal refused: %s (%s)\n", control::to_string(planned.reason), planned.message.c_str());
  const double t0 = rig.time_s();
  rig.run_until(t0 + 1.0, [](const RobotMeasurement& measurement) { EXPECT_FALSE(measurement.joint_limit_hit); });
  const double moved_rad = (rig.robot().ground_truth().q_rad - q_start).cwiseAbs().maxCoeff();
  std::printf("joint motion after the refusal: %.2e rad\n", moved_rad);
  EXPECT_LT(moved_rad, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Arms, ApproachSim, ::testing::Values(lwr_case(), panda_case()), arm_case_name);

}  // namespace
}  // namespace hfpc::control_sim
