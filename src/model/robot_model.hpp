// SPDX-License-Identifier: Apache-2.0
#pragma once
// The immutable robot model (Pinocchio's Model): kinematic tree of a 7-joint arm parsed from URDF, with every
// link that hangs on a joint through fixed joints merged into that joint's body and kept as a named frame.
#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/hand_frames.hpp"
#include "model/types.hpp"

namespace hfpc::model {

/// Thrown while building a model: names the file and what is wrong with it.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointLimits {
  JointVector position_min_rad;
  JointVector position_max_rad;
  JointVector velocity_max_rad_s;
  JointVector torque_max_Nm;
};

/// Mass, centre of mass and rotational inertia about the centre of mass, in the owning body's frame.
struct BodyInertia {
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();
  Matrix3 inertia_com_kgm2 = Matrix3::Zero();
};

/// Combine two inertias given in the same frame (parallel-axis theorem).
BodyInertia combine(const BodyInertia& a, const BodyInertia& b);
/// Express an inertia given in frame {c} in frame {p}, where T_p_c is the pose of {c} in {p}.
BodyInertia transform(const BodyInertia& inertia_c, const Pose& T_p_c);

/// Index of a named frame in a RobotModel.
using FrameId = int;

/// A named frame rigidly attached to a body (body -1 is the fixed base).
struct Frame {
  std::string name;
  int body = -1;
  Pose T_body_frame = Pose::Identity();
  int parent = -1;                         ///< the frame of the parent link; -1 for the base link
  Pose T_parent_frame = Pose::Identity();  ///< the URDF joint origin from the parent link (at q = 0)
  BodyInertia link_inertia;                ///< the link's own inertial, in its frame (the simulator builds from it)
};

struct ModelOptions {
  /// The root of the chain; empty: the URDF's root link.
  std::string base_link;
  /// The last link of the chain; links past it are ignored.
  std::string tip_link = kDefaultContactFrame;
  Vector3 gravity_b = Vector3(0.0, 0.0, -9.81);
};

class RobotModel {
 public:
  /// Parse a URDF file; throws ModelError naming the file and the problem.
  static RobotModel from_urdf_file(const std::filesystem::path& urdf_path, const ModelOptions& options = {});
  /// Parse URDF text; `source_name` names it in errors.
  static RobotModel from_urdf_string(const std::string& urdf_xml, const std::string& source_name,
                                     const ModelOptions& options = {});

  /// Frame id by link name; throws ModelError listing the known frames when absent.
  FrameId frame_id(std::string_view name) const;
  bool has_frame(std::string_view name) const;
  const Frame& frame(FrameId id) const { return frames_[static_cast<std::size_t>(id)]; }
  const std::vector<Frame>& frames() const { return frames_; }

  const JointLimits& limits() const { return limits_; }
  const std::array<std::string, kNumJoints>& joint_names() const { return joint_names_; }
  const std::array<std::string, kNumJoints>& body_names() const { return body_names_; }
  /// Pose of joint i's frame at q_i = 0 in its parent body's frame (the URDF joint origin).
  const Pose& joint_origin(int joint) const { return joint_origin_[static_cast<std::size_t>(joint)]; }
  /// Joint axis in its own frame (unit vector).
  const Vector3& joint_axis(int joint) const { return joint_axis_[static_cast<std::size_t>(joint)]; }
  /// Inertia of body i (its link merged with every fixed child), in body i's frame.
  const BodyInertia& body_inertia(int body) const { return body_inertia_[static_cast<std::size_t>(body)]; }
  const Vector3& gravity_b() const { return gravity_b_; }
  const std::string& source() const { return source_; }

  /// Inertia of everything rigidly attached past `frame` on its body (e.g. the hand past the sensor
  /// centre S), expressed in that frame: the part of the body whose links descend from `frame`'s link.
  BodyInertia inertia_past_frame(FrameId id) const;

 private:
  RobotModel() = default;

  std::string source_;
  std::array<std::string, kNumJoints> joint_names_;
  std::array<std::string, kNumJoints> body_names_;
  std::array<Pose, kNumJoints> joint_origin_;
  std::array<Vector3, kNumJoints> joint_axis_;
  std::array<BodyInertia, kNumJoints> body_inertia_;
  JointLimits limits_;
  Vector3 gravity_b_ = Vector3(0.0, 0.0, -9.81);
  std::vector<Frame> frames_;
  /// For each frame: the inertia of its link and every link fixed below it, in the frame's own axes.
  std::vector<BodyInertia> frame_subtree_inertia_;
};

}  // namespace hfpc::model
