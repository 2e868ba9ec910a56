// SPDX-License-Identifier: Apache-2.0
#pragma once
// The approach's path check (report section 5: IK, then a quintic in joint space). A rest-to-rest quintic moves
// every joint by the same share of its travel, so the path is the straight line from q_start to q_goal in joint
// space whatever the timing, and the hand's Cartesian path along it is not a straight line: on an arm whose start
// pose holds the hand at another attitude, the hand turns on the way down and its fingers can sweep below the
// pre-contact pose, into a table higher than believed. plan_approach() samples that path (forward kinematics of E
// and of the hand's points) and, when the hand goes lower than the pre-contact pose puts it, routes the approach
// through a waypoint straight above the pre-contact pose, from which the hand descends at a constant attitude.
// Configuration time (allocates): ContactTask::start() calls it.
#include <vector>

#include "control/approach_controller.hpp"
#include "model/kinematics.hpp"
#include "model/table_frame.hpp"

namespace hfpc::task {

/// A point fixed to the hand, in the contact frame E, and the radius of the body around it (a fingertip, a
/// capsule's end).
struct HandPoint {
  Vector3 p_ee_m = Vector3::Zero();
  double radius_m = 0.0;
};

/// The lowest height in {ws} that E and the hand's points reach along the straight joint-space path from q_start_rad
/// to q_goal_rad (samples + 1 evenly spaced configurations, both ends included); a point's height is its centre's
/// minus its radius.
double lowest_hand_z_ws_m(const model::RobotModel& model, model::RobotData& data, const model::TableFrame& table,
                          model::FrameId contact_frame, const std::vector<HandPoint>& hand_points_ee,
                          const JointVector& q_start_rad, const JointVector& q_goal_rad, int samples = 100);

/// The approach as planned: straight to the pre-contact pose, or through a waypoint above it.
struct ApproachPlan {
  control::Outcome outcome;
  JointVector q_goal_rad = JointVector::Zero();  ///< the pre-contact pose's IK solution
  bool via_waypoint = false;
  JointVector q_via_rad = JointVector::Zero();  ///< above the pre-contact pose, at its attitude
  double via_rise_m = 0.0;                      ///< the waypoint's height above the pre-contact pose
  double via_duration_s = 0.0;                  ///< to the waypoint; the descent takes the rest of the duration
  /// The lowest the hand may go: its lowest point at the pre-contact pose, or at the start where that is lower.
  double floor_z_ws_m = 0.0;
  double direct_lowest_z_ws_m = 0.0;  ///< the lowest along the straight path
  double lowest_z_ws_m = 0.0;         ///< the lowest along the path chosen
};

struct ApproachPathOptions {
  /// The hand may dip this far below its lowest point at the pre-contact pose (the descent's joint-space line
  /// bends the Cartesian one by well under a millimetre per 10 cm).
  double tolerance_m = 0.002;
  /// Waypoint heights above the pre-contact pose, tried in order (m).
  std::vector<double> rises_m = {0.05, 0.10, 0.15, 0.20, 0.25, 0.30};
  /// The share of the approach's duration spent reaching the waypoint; the straight descent takes the rest.
  double via_share = 2.0 / 3.0;
};

/// Plans the approach from q_start_rad to T_b_ee_goal over duration_s (the IK as ApproachController::plan_to
/// solves it, seeded at q_start_rad). Refuses (outcome.ok false) when the goal has no IK solution, or when the
/// straight path dips and no waypoint keeps the hand above the floor or the descent would be too fast.
ApproachPlan plan_approach(const model::RobotModel& model, const control::ApproachControllerConfig& approach,
                           const std::vector<HandPoint>& hand_points_ee, const JointVector& q_start_rad,
                           const Pose& T_b_ee_goal, double duration_s, const ApproachPathOptions& options = {});

}  // namespace hfpc::task
