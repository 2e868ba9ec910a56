// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Pisa/IIT SoftHand's fingers as the simulator builds them (models/softhand.xml): 5 fingers, 19 joints, one
// motor. The adaptive synergy (Catalano et al., "Adaptive synergies for the design and control of the Pisa/IIT
// SoftHand", IJRR 2014; the public AdaptiveSynergyTransmission): one tendon of length L = R' q pulled by the
// motor, an elastic joint E per joint, so that tau_q = R' tau_syn - E q. In MuJoCo: a fixed tendon with the
// coefficients R, joint springs E and one servo on the tendon (src/sim/mjcf_builder.cpp).
#include <string>
#include <vector>

#include "model/kinematics.hpp"
#include "model/types.hpp"

namespace hfpc::sim {

enum class FingerJointKind { abduction, flexion };

struct SoftHandJoint {
  std::string name;  ///< "<finger>_<joint>", e.g. index_inner
  FingerJointKind kind = FingerJointKind::flexion;
  double reduction = 1.0;             ///< R_i: the joint's share of the tendon
  double stiffness_Nm_per_rad = 1.0;  ///< E_i, spring rest at q = 0 (open)
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double length_m = 0.0;  ///< to the next joint (or the tip), along the finger's x axis
  double mass_kg = 0.0;   ///< of the segment after the joint
};

struct SoftHandFinger {
  std::string name;
  Vector3 root_ee_m = Vector3::Zero();
  /// The finger's frame F in {ee}: x along the open finger, y the flexion axis; abduction turns about -z_F,
  /// which is the palm normal +x_ee, and flexion moves the tip towards +x_ee.
  Matrix3 R_ee_finger = Matrix3::Identity();
  std::vector<SoftHandJoint> joints;  ///< from the root
};

struct SoftHandMotor {
  double actuator_reduction = 4.5;      ///< tau_syn = reduction x motor torque
  double tendon_torque_limit_Nm = 3.0;  ///< the current limit, as the tendon torque tau_syn
  double servo_gain_Nm_per_rad = 50.0;  ///< position servo on the tendon length
  double servo_damping_Nms_per_rad = 0.5;
  double closing_time_s = 1.0;  ///< rate limit of the closure reference: 0 to 1 in this time
};

struct SoftHandModel {
  std::string name;
  std::string source;  ///< the file it was read from
  SoftHandMotor motor;
  double damping_Nms_per_rad = 0.02;
  double armature_kgm2 = 1e-4;
  double friction = 1.0;
  double radius_m = 0.007;
  std::vector<SoftHandFinger> fingers;

  /// Reads models/softhand.xml; throws std::runtime_error naming the file and the element on any problem.
  static SoftHandModel from_file(const std::string& path);

  int num_joints() const;
  /// Joint i in tendon order (fingers in file order, joints from the root).
  const SoftHandJoint& joint(int i) const;
  /// Joint angles of the hand with no contact in equilibrium under the tendon torque tau_syn: E q = R tau_syn
  /// (q = E^-1 R tau_syn), clamped at the joint limits.
  std::vector<double> free_equilibrium_q_rad(double tau_syn_Nm) const;
  /// L = R' q.
  double tendon_length_rad(const std::vector<double>& q_rad) const;
  /// L of the fully closed free hand: every flexion joint at its upper limit (the smallest tau_syn that does it).
  double closed_tendon_length_rad() const;
  /// The tendon torque that holds the free hand at closure sigma (0..1): R' q(tau) = sigma x L_closed, solved.
  double free_tendon_torque_Nm(double closure) const;
  /// Mass, CoM and inertia of all fingers at q (radians, tendon order), in {ee} about its origin's axes.
  model::BodyInertia inertia_in_ee(const std::vector<double>& q_rad) const;
  /// Pose of joint i's segment frame in {ee} at q (its origin on the joint, x along the segment).
  std::vector<Pose> segment_poses_ee(const std::vector<double>& q_rad) const;
  /// Inertia of one segment in its own frame (a solid cylinder of the finger's radius).
  model::BodyInertia segment_inertia(const SoftHandJoint& joint) const;
};

}  // namespace hfpc::sim
