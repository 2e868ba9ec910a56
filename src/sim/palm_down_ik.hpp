// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small damped-least-squares IK for set-ups and tests: a joint configuration with the palm centre E at a
// point of the table frame and the palm facing down (x_ee = -z_ws), the flange axis z_ee horizontal.
#include <optional>
#include <string>

#include "model/kinematics.hpp"
#include "model/table_frame.hpp"

namespace hfpc::sim {

/// Target orientation: x_ee = -z_ws, z_ee = (cos yaw, sin yaw, 0) rotated from -x_ws (pointing away from the robot).
Matrix3 palm_down_rotation_ws(double yaw_rad);

/// Solve for E at p_ee_ws with palm_down_rotation_ws(yaw_rad), starting at q_seed; nullopt when it does not
/// converge to 1e-9 m / 1e-9 rad inside the joint limits.
std::optional<JointVector> palm_down_configuration(const model::RobotModel& model, const model::TableFrame& table,
                                                   const Vector3& p_ee_ws, double yaw_rad, const JointVector& q_seed,
                                                   const std::string& contact_frame = model::kDefaultContactFrame);

/// A seed that converges for palm-down poses over the table near {ws} (x_ws, y_ws within about +-0.15 m, z_ws up
/// to 0.2 m) on the LWR4+: elbow up, wrist bent down. With yaw 0 the pose needs a6 near -2.5 rad (a6 = pi is out
/// of range). Other arms give theirs in their arm file (ik_seed_q_rad).
JointVector palm_down_seed();

}  // namespace hfpc::sim
