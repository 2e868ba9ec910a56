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

/// Solve for E at p_ee_ws with palm_down_rotation_ws(yaw_rad), starting at q_seed (an arm's own: its arm file's
/// ik_seed_q_rad, model::ArmDescription); nullopt when it does not converge to 1e-9 m / 1e-9 rad inside the joint
/// limits.
std::optional<JointVector> palm_down_configuration(const model::RobotModel& model, const model::TableFrame& table,
                                                   const Vector3& p_ee_ws, double yaw_rad, const JointVector& q_seed,
                                                   const std::string& contact_frame = model::kDefaultContactFrame);

}  // namespace hfpc::sim
