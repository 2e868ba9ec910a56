// SPDX-License-Identifier: Apache-2.0
#include "control/operational_space.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "model/zyz.hpp"

namespace hfpc::control {

bool compute_operational_state(const model::CycleTerms& terms, const model::TableFrame& table, const JointVector& qd,
                               double min_abs_sin_theta, OperationalState& out) {
  const Pose T_ws_ee = table.pose_in_ws(terms.T_b_ee);
  const Vector3 zyz = model::rotation_to_zyz(T_ws_ee.linear());
  out.x_ws.head<3>() = T_ws_ee.translation();
  out.x_ws.tail<3>() = zyz;
  out.abs_sin_theta = model::zyz_singularity_measure(zyz);
  const Jacobian J_ee_ws = table.jacobian_in_ws(terms.J_ee);
  if (!model::analytic_jacobian(J_ee_ws, zyz, min_abs_sin_theta, out.J_A_ws)) return false;
  const Vector6 twist_ws = J_ee_ws * qd;
  const Vector6 jdot_qd_ws = table.twist_in_ws(terms.jdot_qd_ee);
  if (!model::analytic_jdot_qd(twist_ws, jdot_qd_ws, zyz, min_abs_sin_theta, out.J_A_dot_qd_ws)) return false;
  out.xdot_ws.noalias() = out.J_A_ws * qd;
  return true;
}

bool compute_inner_loop_matrices(const JointMatrix& B, const Jacobian& J_S_b, const Jacobian& J_A_ws,
                                 double min_eigenvalue, InnerLoopMatrices& out) {
  const Eigen::LLT<JointMatrix> B_llt(B);
  out.B_inv = B_llt.solve(JointMatrix::Identity());
  const JacobianT B_inv_J_S_T = out.B_inv * J_S_b.transpose();
  const Matrix6 lambda_S_inv = J_S_b * B_inv_J_S_T;
  const Eigen::LLT<Matrix6> lambda_S_inv_llt(lambda_S_inv);
  const bool positive_definite = lambda_S_inv_llt.info() == Eigen::Success;
  if (positive_definite) out.lambda_S = lambda_S_inv_llt.solve(Matrix6::Identity());
  // For a positive-definite Lambda_S, lambda_min(Lambda_S^-1) = 1 / lambda_max(Lambda_S) >= 1 / trace(Lambda_S): the
  // eigensolver (a fifth of the cycle) only runs when that bound does not already clear the threshold.
  const double lower_bound = positive_definite ? 1.0 / out.lambda_S.trace() : 0.0;
  out.min_eig_lambda_S_inv =
      lower_bound >= min_eigenvalue
          ? lower_bound
          : Eigen::SelfAdjointEigenSolver<Matrix6>(lambda_S_inv, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!(positive_definite && out.min_eig_lambda_S_inv >= min_eigenvalue)) return false;
  // Lambda_A^-1 = J_A B^-1 J_S' (report section 3.1). J_A = M J_S with M = blkdiag(I, T^-1) R_ws_b [I, -(p_E -
  // p_S)^; 0, I] invertible, so Lambda_A = Lambda_S M^-1 and ws_xdd = J_A B^-1 J_S' gamma + J_A_dot qd holds exactly.
  const Matrix6 lambda_A_inv = J_A_ws * B_inv_J_S_T;
  out.lambda_A = lambda_A_inv.partialPivLu().solve(Matrix6::Identity());
  out.Jbar_S.noalias() = B_inv_J_S_T * out.lambda_S;
  out.null_projector = JointMatrix::Identity();
  out.null_projector.noalias() -= J_S_b.transpose() * out.Jbar_S.transpose();
  return true;
}

JointVector inner_loop_torque(const JointVector& coriolis, const Jacobian& J_S_b, const InnerLoopMatrices& m,
                              const Vector6& a_cmd_ws, const Vector6& J_A_dot_qd_ws, const Wrench& w_S_b,
                              const JointVector& gamma_0) {
  const Vector6 gamma = m.lambda_A * (a_cmd_ws - J_A_dot_qd_ws) + w_S_b;
  JointVector tau = coriolis;
  tau.noalias() += J_S_b.transpose() * gamma;
  tau.noalias() += m.null_projector * gamma_0;
  return tau;
}

JointVector internal_motion_torque(const model::CycleTerms& terms, const JointVector& qd, double z_l4_des_m,
                                   double phi_l5_des_rad, const InternalMotionGains& gains, double min_abs_sin_theta,
                                   InternalMotionState& state) {
  Jacobian J_im = Jacobian::Zero();
  J_im.topRows<3>() = terms.J_l4.topRows<3>();
  const Vector3 zyz_l5 = model::rotation_to_zyz(terms.T_b_l5.linear());
  Matrix3 T_inv;
  const bool attitude_ok = model::zyz_rate_matrix_inverse(zyz_l5, min_abs_sin_theta, T_inv);
  if (attitude_ok) J_im.bottomRows<3>().noalias() = T_inv * terms.J_l5.bottomRows<3>();
  state.x_im.head<3>() = terms.T_b_l4.translation();
  state.x_im.tail<3>() = zyz_l5;
  state.xdot_im.noalias() = J_im * qd;
  Vector6 command = -gains.k_d * state.xdot_im;
  command(2) += gains.k_p_z * (z_l4_des_m - state.x_im(2));
  if (attitude_ok) command(5) += gains.k_p_att * model::wrap_angle(phi_l5_des_rad - zyz_l5(2));
  return J_im.transpose() * command;
}

Wrench hand_wrench_at_s_b(const model::CycleTerms& terms, const Wrench& contact_wrench_s) {
  const Matrix3& R_b_s = terms.T_b_s.linear();
  Wrench w_S_b;
  w_S_b.head<3>() = -(R_b_s * contact_wrench_s.head<3>());
  w_S_b.tail<3>() = -(R_b_s * contact_wrench_s.tail<3>());
  return w_S_b;
}

Vector6 dual_force_ws(const model::CycleTerms& terms, const model::TableFrame& table, const Wrench& w_S_b,
                      const Vector3& zyz_ws) {
  const Vector6 w_E_ws =
      table.wrench_in_ws(model::shift_wrench(w_S_b, terms.T_b_ee.translation() - terms.T_b_s.translation()));
  Vector6 force_ws;
  force_ws.head<3>() = w_E_ws.head<3>();
  force_ws.tail<3>() = model::zyz_rate_matrix(zyz_ws).transpose() * w_E_ws.tail<3>();
  return force_ws;
}

JointVector joint_posture_torque(const JointVector& q, const JointVector& qd, const JointVector& q_ref,
                                 const JointPostureGains& gains) {
  return gains.K_q_Nm_per_rad * (q_ref - q) - gains.D_q_Nms_per_rad * qd;
}

}  // namespace hfpc::control
