// SPDX-License-Identifier: Apache-2.0
#include "task/approach_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "control/trajectory.hpp"

namespace hfpc::task {
namespace {

double lowest_at_q(const model::RobotModel& model, model::RobotData& data, const model::TableFrame& table,
                   model::FrameId contact_frame, const std::vector<HandPoint>& hand_points_ee, const JointVector& q) {
  model::forward_kinematics(model, data, q);
  const Pose T_ws_ee = table.pose_in_ws(model::frame_pose(model, data, contact_frame));
  double lowest = T_ws_ee.translation().z();
  for (const HandPoint& point : hand_points_ee)
    lowest = std::min(lowest, (T_ws_ee * point.p_ee_m).z() - point.radius_m);
  return lowest;
}

/// Peak joint speed of a rest-to-rest quintic over duration_s within the limits' share.
bool descent_within_speed(const model::RobotModel& model, const control::ApproachControllerConfig& approach,
                          const JointVector& q_from, const JointVector& q_to, double duration_s) {
  const JointVector peak_rad_s = (q_to - q_from).cwiseAbs() * control::kQuinticPeakRateFactor / duration_s;
  return (peak_rad_s.array() <= approach.velocity_limit_fraction * model.limits().velocity_max_rad_s.array()).all();
}

}  // namespace

double lowest_hand_z_ws_m(const model::RobotModel& model, model::RobotData& data, const model::TableFrame& table,
                          model::FrameId contact_frame, const std::vector<HandPoint>& hand_points_ee,
                          const JointVector& q_start_rad, const JointVector& q_goal_rad, int samples) {
  double lowest = std::numeric_limits<double>::infinity();
  const int n = std::max(samples, 1);
  for (int k = 0; k <= n; ++k) {
    const JointVector q = q_start_rad + (q_goal_rad - q_start_rad) * (static_cast<double>(k) / n);
    lowest = std::min(lowest, lowest_at_q(model, data, table, contact_frame, hand_points_ee, q));
  }
  return lowest;
}

ApproachPlan plan_approach(const model::RobotModel& model, const control::ApproachControllerConfig& approach,
                           const std::vector<HandPoint>& hand_points_ee, const JointVector& q_start_rad,
                           const Pose& T_b_ee_goal, double duration_s, const ApproachPathOptions& options) {
  ApproachPlan plan;
  const control::IkSolution goal = control::solve_ik(model, T_b_ee_goal, q_start_rad, approach);
  if (!goal.outcome.ok) {
    plan.outcome = goal.outcome;
    return plan;
  }
  plan.q_goal_rad = goal.q_rad;
  model::RobotData data(model);
  const model::TableFrame table = model::TableFrame::from_offset(approach.p_ws_b_m);
  const model::FrameId contact = model.frame_id(approach.palm_frame);
  auto lowest = [&](const JointVector& a, const JointVector& b) {
    return lowest_hand_z_ws_m(model, data, table, contact, hand_points_ee, a, b);
  };
  plan.floor_z_ws_m = std::min(lowest_at_q(model, data, table, contact, hand_points_ee, goal.q_rad),
                               lowest_at_q(model, data, table, contact, hand_points_ee, q_start_rad));
  plan.direct_lowest_z_ws_m = lowest(q_start_rad, goal.q_rad);
  plan.lowest_z_ws_m = plan.direct_lowest_z_ws_m;
  const double allowed_z_ws_m = plan.floor_z_ws_m - options.tolerance_m;
  if (plan.direct_lowest_z_ws_m >= allowed_z_ws_m) return plan;
  const double via_s = duration_s * options.via_share;
  for (const double rise_m : options.rises_m) {
    Pose T_b_via = T_b_ee_goal;
    T_b_via.translation() += table.T_b_ws().linear() * Vector3(0.0, 0.0, rise_m);
    const control::IkSolution via = control::solve_ik(model, T_b_via, q_start_rad, approach);
    if (!via.outcome.ok) continue;
    // The descent from the waypoint, seeded there: the same branch, a short joint motion.
    const control::IkSolution down = control::solve_ik(model, T_b_ee_goal, via.q_rad, approach);
    if (!down.outcome.ok || !descent_within_speed(model, approach, via.q_rad, down.q_rad, duration_s - via_s)) continue;
    const double lowest_z_ws_m = std::min(lowest(q_start_rad, via.q_rad), lowest(via.q_rad, down.q_rad));
    if (lowest_z_ws_m < allowed_z_ws_m) continue;
    plan.via_waypoint = true;
    plan.q_via_rad = via.q_rad;
    plan.q_goal_rad = down.q_rad;
    plan.via_rise_m = rise_m;
    plan.via_duration_s = via_s;
    plan.lowest_z_ws_m = lowest_z_ws_m;
    return plan;
  }
  plan.outcome = {false, control::ControlReason::ik_failed,
                  "the approach's joint-space path takes the hand " +
                      std::to_string(1e3 * (plan.floor_z_ws_m - plan.direct_lowest_z_ws_m)) +
                      " mm below the pre-contact pose, and no waypoint above that pose avoids it"};
  return plan;
}

}  // namespace hfpc::task
