// SPDX-License-Identifier: Apache-2.0
#pragma once
// An arm as hfpc drives it: its description (URDF), the frames the layers look up, its control period and
// torque-rate limit, its poses, its calibration pose grid, where the table stands, and its collision and visual
// geometry. The app reads it from an arm file (arms/*.yaml, app/arm_file.hpp); a library user fills it in code.
// Nothing in src/ names a link of a particular robot: every such name comes from here.
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "model/collision_geometry.hpp"
#include "model/robot_model.hpp"

namespace hfpc::model {

/// The frames of the arm's URDF the layers use.
struct ArmFrames {
  std::string base;            ///< {b}, the root of the chain
  std::string tip;             ///< the last link of the chain (links past it are ignored)
  std::string sensor;          ///< S, the F/T sensor centre
  std::string contact;         ///< E, the palm centre
  std::string elbow_height;    ///< the null-space task's height frame (report section 3.2.1: link 4)
  std::string elbow_attitude;  ///< the null-space task's attitude frame (report section 3.2.1: link 5)
};

/// The candidate poses of the D-optimal calibration design (report section 4.3): a grid of joint values
/// centre_rad + k step_rad, k = -steps .. steps per joint, kept where the hand is high and clear of the upper
/// arm (sensing::calibration_pose_candidates), and the home pose every design starts from.
struct CalibrationPoseGrid {
  JointVector home_q_rad = JointVector::Zero();
  JointVector centre_rad = JointVector::Zero();
  JointVector step_rad = JointVector::Zero();
  std::array<int, kNumJoints> steps{};
};

/// The simulator's drawing of the arm (visual only, no collision).
struct ArmVisual {
  double link_radius_m = 0.055;       ///< the capsule from each joint to the next
  double base_radius_m = 0.08;        ///< the base cylinder
  double base_half_height_m = 0.055;  ///< (m)
};

struct ArmDescription {
  std::string name;
  std::filesystem::path urdf_path;        ///< the controller's model and the simulated arm
  std::filesystem::path plant_urdf_path;  ///< the simulated arm's own inertials (world.plant.inertials: identified)
  ArmFrames frames;
  double control_period_s = 0.0;                    ///< the robot's fixed torque-interface cycle
  double torque_rate_limit_Nm_per_s = 0.0;          ///< the controllers' command rate limit
  JointVector home_q_rad = JointVector::Zero();     ///< the simulator's reset
  JointVector start_q_rad = JointVector::Zero();    ///< every scenario's start: the hand above the table
  JointVector ik_seed_q_rad = JointVector::Zero();  ///< the approach's IK seed (report section 5)
  CalibrationPoseGrid calibration;
  Vector3 table_p_ws_b_m = Vector3::Zero();  ///< {ws}'s origin in {b}: the believed table top (no rotation)
  double table_robot_side_x_b_m = 0.0;       ///< the robot-side end of the table top, x in {b}
  LinkCapsules link_capsules{};
  /// Pairs of bodies that always overlap (a compact wrist): not self-collision contacts.
  std::vector<std::pair<std::string, std::string>> self_collision_exclude;
  ArmVisual visual;

  ModelOptions model_options() const { return ModelOptions{frames.base, frames.tip}; }
  /// The fields that need the model: every frame and capsule link exists, the poses lie within the joint limits.
  /// Throws ModelError "<field>: ..." naming the field.
  void check_against(const RobotModel& model) const;
};

}  // namespace hfpc::model
