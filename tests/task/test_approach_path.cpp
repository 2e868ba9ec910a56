// SPDX-License-Identifier: Apache-2.0
// The approach's path check (task/approach_path.hpp): the lowest point of the hand along the joint-space quintic,
// and the waypoint above the pre-contact pose where it dips (issue 16: the Panda's fingers struck a higher table).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/trajectory.hpp"
#include "model/zyz.hpp"
#include "sim/softhand.hpp"
#include "support/robot_files.hpp"
#include "task/approach_path.hpp"

namespace hfpc::task {
namespace {

/// arms/panda.yaml's start pose and table, and drag_ruler's pre-contact pose (scenarios/drag_ruler.yaml).
const JointVector kPandaStartQ = (JointVector() << 0.019, -0.064, 0.021, -1.987, 0.062, 2.035, 0.892).finished();
const Vector3 kPandaTableInBase_m(-0.6, -0.2, 0.075);
/// arms/lwr4plus.yaml's.
const JointVector kLwrStartQ = (JointVector() << 0.525, 0.800, -0.272, -1.391, -1.549, 1.266, -0.949).finished();
const Vector3 kLwrTableInBase_m(-0.7, 0.0, 0.075);

Pose pre_contact_b(const Vector3& p_ws_b_m) {
  Pose T_ws_ee = Pose::Identity();
  T_ws_ee.linear() = model::zyz_to_rotation(Vector3(2.1416, M_PI / 2.0, 0.0));
  T_ws_ee.translation() = Vector3(0.03, 0.0, 0.033);
  return model::TableFrame::from_offset(p_ws_b_m).T_b_ws() * T_ws_ee;
}

/// The open SoftHand's segment ends in E (what `hfpc run` gives the task, app/run_prepare.cpp).
std::vector<HandPoint> softhand_points_ee() {
  const sim::SoftHandModel hand = sim::SoftHandModel::from_file(test::softhand_path());
  const std::vector<Pose> segments =
      hand.segment_poses_ee(std::vector<double>(static_cast<std::size_t>(hand.num_joints()), 0.0));
  std::vector<HandPoint> points;
  for (int i = 0; i < hand.num_joints(); ++i) {
    const Pose& T = segments[static_cast<std::size_t>(i)];
    points.push_back({T.translation(), hand.radius_m});
    points.push_back({T * Vector3(hand.joint(i).length_m, 0.0, 0.0), hand.radius_m});
  }
  return points;
}

control::ApproachControllerConfig approach_config(const Vector3& p_ws_b_m) {
  control::ApproachControllerConfig config;
  config.p_ws_b_m = p_ws_b_m;
  return config;
}

const model::RobotModel& panda_model() {
  static const model::RobotModel model = model::RobotModel::from_urdf_file(test::panda_urdf_path());
  return model;
}

/// The lowest hand point along the time-parametrised quintic itself, densely sampled in time: the independent
/// route to the straight-line sampling of lowest_hand_z_ws_m.
double lowest_along_quintic_m(const model::RobotModel& model, const Vector3& p_ws_b_m,
                              const std::vector<HandPoint>& points, const JointVector& q0, const JointVector& q1) {
  control::QuinticTrajectory<kNumJoints> quintic;
  quintic.plan(0.0, q0, JointVector::Zero(), JointVector::Zero(), q1, 3.0);
  model::RobotData data(model);
  const model::TableFrame table = model::TableFrame::from_offset(p_ws_b_m);
  const model::FrameId palm = model.frame_id("palm");
  control::ReferenceSample<kNumJoints> s;
  double lowest = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 3000; ++k) {
    quintic.sample(k * 1e-3, s);
    model::forward_kinematics(model, data, s.position);
    const Pose T_ws_ee = table.pose_in_ws(model::frame_pose(model, data, palm));
    lowest = std::min(lowest, T_ws_ee.translation().z());
    for (const HandPoint& p : points) lowest = std::min(lowest, (T_ws_ee * p.p_ee_m).z() - p.radius_m);
  }
  return lowest;
}

TEST(ApproachPath, LowestPointOfTheStraightJointPathIsTheQuinticsLowest) {
  const model::RobotModel& model = panda_model();
  const std::vector<HandPoint> points = softhand_points_ee();
  const control::IkSolution goal =
      control::solve_ik(model, pre_contact_b(kPandaTableInBase_m), kPandaStartQ, approach_config(kPandaTableInBase_m));
  ASSERT_TRUE(goal.outcome.ok) << goal.outcome.message;
  model::RobotData data(model);
  const double straight_m = lowest_hand_z_ws_m(model, data, model::TableFrame::from_offset(kPandaTableInBase_m),
                                               model.frame_id("palm"), points, kPandaStartQ, goal.q_rad);
  EXPECT_NEAR(straight_m, lowest_along_quintic_m(model, kPandaTableInBase_m, points, kPandaStartQ, goal.q_rad), 5e-4);
}

TEST(ApproachPath, PandaFingersSweepBelowThePreContactPoseAndAWaypointAvoidsIt) {
  const model::RobotModel& model = panda_model();
  const std::vector<HandPoint> points = softhand_points_ee();
  const ApproachPlan plan = plan_approach(model, approach_config(kPandaTableInBase_m), points, kPandaStartQ,
                                          pre_contact_b(kPandaTableInBase_m), 3.0);
  ASSERT_TRUE(plan.outcome.ok) << plan.outcome.message;
  // The start pose holds the fingers pointing down: on the straight joint path they pass more than 2 cm below
  // where the pre-contact pose holds the hand, into a table 2 cm higher than believed.
  EXPECT_LT(plan.direct_lowest_z_ws_m, plan.floor_z_ws_m - 0.02);
  EXPECT_NEAR(plan.floor_z_ws_m, 0.033, 0.005);  // palm down: the fingers level, E near the hand's lowest point
  ASSERT_TRUE(plan.via_waypoint);
  EXPECT_GE(plan.lowest_z_ws_m, plan.floor_z_ws_m - 0.002);
  EXPECT_NEAR(plan.via_duration_s, 2.0, 1e-12);
  // The waypoint straight above the pre-contact pose at its attitude, and both legs by the quintic itself.
  model::RobotData data(model);
  model::forward_kinematics(model, data, plan.q_via_rad);
  const Pose T_b_via = model::frame_pose(model, data, model.frame_id("palm"));
  const Pose T_b_goal = pre_contact_b(kPandaTableInBase_m);
  EXPECT_LT((T_b_via.translation() - T_b_goal.translation() - Vector3(0, 0, plan.via_rise_m)).norm(), 1e-4);
  EXPECT_LT((T_b_via.linear() - T_b_goal.linear()).norm(), 1e-3);
  const double leg1_m = lowest_along_quintic_m(model, kPandaTableInBase_m, points, kPandaStartQ, plan.q_via_rad);
  const double leg2_m = lowest_along_quintic_m(model, kPandaTableInBase_m, points, plan.q_via_rad, plan.q_goal_rad);
  EXPECT_GE(std::min(leg1_m, leg2_m), plan.floor_z_ws_m - 0.002);
}

TEST(ApproachPath, PalmAloneDoesNotDipOnThePanda) {
  // E itself stays above the pre-contact pose: what reaches down is the hand's fingers.
  const ApproachPlan plan = plan_approach(panda_model(), approach_config(kPandaTableInBase_m), {}, kPandaStartQ,
                                          pre_contact_b(kPandaTableInBase_m), 3.0);
  ASSERT_TRUE(plan.outcome.ok) << plan.outcome.message;
  EXPECT_FALSE(plan.via_waypoint);
  EXPECT_GE(plan.direct_lowest_z_ws_m, plan.floor_z_ws_m - 1e-9);
}

TEST(ApproachPath, AStartBelowThePreContactPoseSetsTheFloor) {
  // From the pre-contact pose's own q up 10 cm: the line between them stays above the lower end, the start.
  const model::RobotModel& model = test::lwr_model();
  const control::ApproachControllerConfig config = approach_config(kLwrTableInBase_m);
  const control::IkSolution low = control::solve_ik(model, pre_contact_b(kLwrTableInBase_m), kLwrStartQ, config);
  ASSERT_TRUE(low.outcome.ok) << low.outcome.message;
  Pose T_b_high = pre_contact_b(kLwrTableInBase_m);
  T_b_high.translation().z() += 0.10;
  const ApproachPlan plan = plan_approach(model, config, softhand_points_ee(), low.q_rad, T_b_high, 3.0);
  ASSERT_TRUE(plan.outcome.ok) << plan.outcome.message;
  EXPECT_FALSE(plan.via_waypoint);
  EXPECT_NEAR(plan.floor_z_ws_m, 0.033, 0.005);  // the start's lowest point, not the goal's 10 cm higher
}

TEST(ApproachPath, LwrStartPathStaysAboveThePreContactPose) {
  const ApproachPlan plan = plan_approach(test::lwr_model(), approach_config(kLwrTableInBase_m), softhand_points_ee(),
                                          kLwrStartQ, pre_contact_b(kLwrTableInBase_m), 3.0);
  ASSERT_TRUE(plan.outcome.ok) << plan.outcome.message;
  EXPECT_FALSE(plan.via_waypoint);
  EXPECT_GE(plan.direct_lowest_z_ws_m, plan.floor_z_ws_m - 0.002);
}

}  // namespace
}  // namespace hfpc::task
