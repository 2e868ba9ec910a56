// SPDX-License-Identifier: Apache-2.0
#pragma once
// Kinematics and dynamics of the serial chain over a preallocated workspace (Pinocchio's Model/Data split).
// Every function here is allocation-free; all vectors are in base axes {b} unless a name says otherwise.
#include <array>

#include "model/robot_model.hpp"

namespace hfpc::model {

/// Per-state workspace. Create once per model, reuse every cycle.
struct RobotData {
  explicit RobotData(const RobotModel& model);

  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  std::array<Pose, kNumJoints> T_b_body;         ///< pose of each body (joint) frame
  std::array<Vector3, kNumJoints> axis_b;        ///< joint axis z_i
  std::array<Vector3, kNumJoints> com_b;         ///< body centre of mass
  std::array<Matrix3, kNumJoints> inertia_b;     ///< body rotational inertia about its CoM
  std::array<Vector3, kNumJoints> omega_b;       ///< body angular velocity
  std::array<Vector3, kNumJoints> omega_dot_b;   ///< body angular acceleration at qdd = 0
  std::array<Vector3, kNumJoints> origin_vel_b;  ///< velocity of the body frame origin
  std::array<Vector3, kNumJoints> origin_acc_b;  ///< acceleration of the body frame origin at qdd = 0
  JointMatrix mass_matrix = JointMatrix::Zero();
  JointVector coriolis = JointVector::Zero();
  JointVector gravity = JointVector::Zero();
  // scratch for the recursive Newton-Euler passes
  std::array<Vector3, kNumJoints> rnea_force_b;
  std::array<Vector3, kNumJoints> rnea_moment_b;
  std::array<Vector3, kNumJoints> lin_acc_b;
  std::array<Vector3, kNumJoints> ang_acc_b;
};

/// Body poses, axes and inertias at q. Everything below needs this first.
void forward_kinematics(const RobotModel& model, RobotData& data, const JointVector& q);
/// forward_kinematics plus body velocities and velocity-product accelerations (for Jdot qd).
void forward_kinematics(const RobotModel& model, RobotData& data, const JointVector& q, const JointVector& qd);

/// Pose of a frame in {b}.
Pose frame_pose(const RobotModel& model, const RobotData& data, FrameId frame);
/// Geometric Jacobian of a frame: twist [v_origin; omega] in base axes = J qd.
void frame_jacobian(const RobotModel& model, const RobotData& data, FrameId frame, Jacobian& J_b);
/// Jdot qd of a frame: the frame origin's linear and the body's angular acceleration at qdd = 0, base axes.
/// Needs forward_kinematics with qd.
Vector6 frame_jdot_qd(const RobotModel& model, const RobotData& data, FrameId frame);
/// Twist of a frame [v_origin; omega] in base axes. Needs forward_kinematics with qd.
Twist frame_twist(const RobotModel& model, const RobotData& data, FrameId frame);

/// Joint-space inertia B(q) by composite rigid bodies, into data.mass_matrix.
const JointMatrix& compute_mass_matrix(const RobotModel& model, RobotData& data);
/// Coriolis/centrifugal vector C(q, qd) qd into data.coriolis. Needs forward_kinematics with qd.
const JointVector& compute_coriolis(const RobotModel& model, RobotData& data);
/// Gravity torques G(q) into data.gravity. Needs forward_kinematics.
const JointVector& compute_gravity(const RobotModel& model, RobotData& data);
/// Inverse dynamics tau = B qdd + C qd + G (recursive Newton-Euler). Needs forward_kinematics with qd.
JointVector inverse_dynamics(const RobotModel& model, RobotData& data, const JointVector& qdd,
                             bool with_gravity = true);
/// Potential energy of all bodies in the gravity field (zero at the base origin).
double potential_energy(const RobotModel& model, const RobotData& data);
/// Kinetic energy 1/2 qd' B qd. Needs forward_kinematics with qd and compute_mass_matrix.
double kinetic_energy(const RobotData& data);

/// Every model term one cycle of report eq. 18 needs, in one pass over the chain.
struct CycleFrames {
  FrameId sensor;  ///< S
  FrameId palm;    ///< E
  FrameId link4;
  FrameId link5;
};
struct CycleTerms {
  Pose T_b_s, T_b_ee, T_b_l4, T_b_l5;
  Jacobian J_s, J_ee, J_l4, J_l5;  ///< geometric, base axes
  Vector6 jdot_qd_ee = Vector6::Zero();
  Vector6 jdot_qd_s = Vector6::Zero();
  JointMatrix mass_matrix = JointMatrix::Zero();
  JointVector coriolis = JointVector::Zero();
};
void compute_cycle_terms(const RobotModel& model, RobotData& data, const CycleFrames& frames, const JointVector& q,
                         const JointVector& qd, CycleTerms& out);

/// Where a controller takes its cycle terms from: compute_cycle_terms (this library) unless `compute` is set, as by
/// tests/support/kdl_cycle_terms.hpp's second-library route. A plain function and context: no allocation, no virtual
/// call.
struct CycleTermsSource {
  void (*compute)(void* context, const JointVector& q, const JointVector& qd, CycleTerms& out) = nullptr;
  void* context = nullptr;
};

}  // namespace hfpc::model
