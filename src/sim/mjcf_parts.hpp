// SPDX-License-Identifier: Apache-2.0
#pragma once
// The MJCF writer's pieces, shared by its files: the XML stream, the collision bits, the hand (mjcf_hand.cpp)
// and the scene around the arm (mjcf_scene.cpp). Internal to sim; the entry points are in mjcf_builder.hpp.
#include <sstream>
#include <string>

#include "model/robot_model.hpp"
#include "model/types.hpp"
#include "sim/softhand.hpp"
#include "sim/world_config.hpp"

namespace hfpc::sim::mjcf_detail {

class Xml {
 public:
  Xml() { out_.precision(17); }
  std::ostringstream& out() { return out_; }
  void vec(const Vector3& v) { out_ << v.x() << ' ' << v.y() << ' ' << v.z(); }
  void pose_attrs(const Pose& T) {
    const Eigen::Quaterniond q(T.linear());
    out_ << " pos=\"";
    vec(T.translation());
    out_ << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << '"';
  }
  void inertial(const model::BodyInertia& in) {
    const Matrix3& I = in.inertia_com_kgm2;
    out_ << "<inertial pos=\"";
    vec(in.com_m);
    out_ << "\" mass=\"" << in.mass_kg << "\" fullinertia=\"" << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' '
         << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
  }

 private:
  std::ostringstream out_;
};

/// Collision bits. Bit 0: the ordinary world (pad, table, objects, floor). Bit 1: the arm's collision capsules,
/// which only the obstacles (table, objects, button housing: conaffinity 11) accept, so MuJoCo never pairs a
/// capsule with the pad, the floor or another capsule. Bit 2: self-collision (capsules accept capsules). Bit 3:
/// the SoftHand's fingers, which touch only the obstacles (not the pad, the floor, the arm or each other).
constexpr const char* kObstacleCollision = " contype=\"1\" conaffinity=\"11\"";
constexpr const char* kFingerCollision = " contype=\"8\" conaffinity=\"0\"";

/// Visual-only capsule from a to b (contype 0: drawn, never collides).
void visual_capsule(Xml& xml, const Vector3& a, const Vector3& b, double radius, const char* rgba);

/// The pad box (outer surface at x = 0) in the pad body's frame, which sits at E.
model::BodyInertia pad_inertia_in_pad(const PadConfig& pad);

/// The palm pad's body at E (T_hand_palm in the hand body), on its slide joint when compliant.
void emit_pad(Xml& xml, const WorldConfig& config, const Pose& T_hand_palm);

/// The SoftHand's fingers (models/softhand.xml) fixed to the hand body at E: one body per joint, hinge at its
/// origin, a capsule segment along its x axis, the joint's spring E (rest open) and the tendon's coefficient R.
void emit_fingers(Xml& xml, const SoftHandModel& hand, const Pose& T_hand_palm);

/// The synergy: a fixed tendon L = R' q and the motor, a position servo on L with its torque limit (the current
/// limit); it only pulls, the springs open the hand. ctrl is the reference length, closure x L_closed.
void emit_synergy(Xml& xml, const SoftHandModel& hand);

/// <mujoco>, the options, the lights, the floor, the camera and the table: everything up to the arm's base.
void emit_header(Xml& xml, const WorldConfig& config);
/// The grasp's camera, aimed at the palm pad (a body of the arm's world only, not of the empty scene).
void emit_grasp_camera(Xml& xml, const WorldConfig& config);

/// The scenario's object on the table (button, banana, ruler, card), if any.
void emit_object(Xml& xml, const WorldConfig& config);

}  // namespace hfpc::sim::mjcf_detail
