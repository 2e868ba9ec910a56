// SPDX-License-Identifier: Apache-2.0
#pragma once
// The math of report section 3 as small functions over fixed-size types: operational state of E in {ws} (eq. 1,
// 11), the inner loop of eq. 18 with Khatib's dynamically consistent inverse (eqs. 15-17) and the internal-motion
// wrench gamma_0 of section 3.2.1 and eq. 8's force feedback F. Allocation-free; no state.
#include "model/kinematics.hpp"
#include "model/table_frame.hpp"

namespace hfpc::control {

using JacobianT = Eigen::Matrix<double, kNumJoints, 6>;

/// Operational state of E in {ws}: x = [r; Phi] (eq. 1), xdot = J_A qd, J_A and J_A_dot qd (eq. 11), all in ws.
struct OperationalState {
  Vector6 x_ws = Vector6::Zero();
  Vector6 xdot_ws = Vector6::Zero();
  Jacobian J_A_ws = Jacobian::Zero();
  Vector6 J_A_dot_qd_ws = Vector6::Zero();
  double abs_sin_theta = 0.0;
};
/// False (state partly filled: x, abs_sin_theta) when |sin theta| < min_abs_sin_theta.
bool compute_operational_state(const model::CycleTerms& terms, const model::TableFrame& table, const JointVector& qd,
                               double min_abs_sin_theta, OperationalState& out);

/// Everything of eq. 18 that depends on the configuration only.
struct InnerLoopMatrices {
  JointMatrix B_inv = JointMatrix::Zero();
  Matrix6 lambda_S = Matrix6::Zero();                ///< (J_S B^-1 J_S')^-1
  Matrix6 lambda_A = Matrix6::Zero();                ///< (J_A B^-1 J_S')^-1 (report section 3.1)
  JacobianT Jbar_S = JacobianT::Zero();              ///< B^-1 J_S' Lambda_S
  JointMatrix null_projector = JointMatrix::Zero();  ///< I - J_S' Jbar_S'
  /// The smallest eigenvalue of J_S B^-1 J_S' (1/kg, 1/(kg m^2) mixed) when it is below the threshold; above it, the
  /// lower bound 1 / trace(Lambda_S) when that bound already clears the threshold.
  double min_eig_lambda_S_inv = 0.0;
};
/// False when the smallest eigenvalue of J_S B^-1 J_S' is below min_eigenvalue or it is not positive-definite
/// (matrices then not usable).
bool compute_inner_loop_matrices(const JointMatrix& B, const Jacobian& J_S_b, const Jacobian& J_A_ws,
                                 double min_eigenvalue, InnerLoopMatrices& out);

/// Eq. 18: tau = C qd + J_S' (Lambda_A a - Lambda_A J_A_dot qd + w_S) + (I - J_S' Jbar_S') gamma_0, w_S the wrench of
/// the hand on the environment at S in base axes.
JointVector inner_loop_torque(const JointVector& coriolis, const Jacobian& J_S_b, const InnerLoopMatrices& m,
                              const Vector6& a_cmd_ws, const Vector6& J_A_dot_qd_ws, const Wrench& w_S_b,
                              const JointVector& gamma_0);

/// w_S of eqs. 9 and 18: the wrench of the hand on the environment at S in base axes, from the sensed wrench
/// (environment on hand, sensor axes; model/robot_io.hpp).
Wrench hand_wrench_at_s_b(const model::CycleTerms& terms, const Wrench& contact_wrench_s);

/// Force feedback F of eq. 8: w_S moved to E, in ws axes and in the coordinates dual to x = [r; Phi],
/// F = [f_ws; T(Phi)' tau_E,ws] (so F' xdot is power); Phi = x_ws.tail<3>() of the operational state.
Vector6 dual_force_ws(const model::CycleTerms& terms, const model::TableFrame& table, const Wrench& w_S_b,
                      const Vector3& zyz_ws);

/// Internal-motion controller of section 3.2.1 (the elbow_height_roll null-space task): x_im = [p_l4 in b; ZYZ of
/// R_b_l5].
/// Defaults: the report's k_d; k_p_z and k_p_att raised from the authors' public ROS package (2017) (0.001, 3), which
/// do not bring link 4 or link 5 back after an elbow push at all on this model (docs/control.md, "Null space").
struct InternalMotionGains {
  double k_p_z = 500.0;    ///< N/m on the link-4 height
  double k_p_att = 100.0;  ///< Nm/rad on link-5 phi
  double k_d = 10.0;       ///< on every x_im rate
};
struct InternalMotionState {
  Vector6 x_im = Vector6::Zero();
  Vector6 xdot_im = Vector6::Zero();
};
/// gamma_0 = J_im' (K_p (x_im,des - x_im) - K_d xdot_im), K_p = diag(0, 0, k_p_z, 0, 0, k_p_att), K_d = k_d I;
/// x_im,des = [*, *, z_l4_des, *, *, phi_l5_des]. The attitude rows are dropped where link 5's ZYZ is singular.
JointVector internal_motion_torque(const model::CycleTerms& terms, const JointVector& qd, double z_l4_des_m,
                                   double phi_l5_des_rad, const InternalMotionGains& gains, double min_abs_sin_theta,
                                   InternalMotionState& state);

/// The joint_posture null-space task (issue 16): gamma_0 = K_q (q_ref - q) - D_q qd, q_ref the posture at activation,
/// through the same projector as the elbow task. Needs no frames and has no ZYZ singularity.
struct JointPostureGains {
  double K_q_Nm_per_rad = 20.0;
  double D_q_Nms_per_rad = 5.0;
};
JointVector joint_posture_torque(const JointVector& q, const JointVector& qd, const JointVector& q_ref,
                                 const JointPostureGains& gains);

}  // namespace hfpc::control
