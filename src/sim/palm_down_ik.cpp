// SPDX-License-Identifier: Apache-2.0
#include "sim/palm_down_ik.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace hfpc::sim {

Matrix3 palm_down_rotation_ws(double yaw_rad) {
  const Vector3 x_ee(0.0, 0.0, -1.0);
  const Vector3 z_ee(-std::cos(yaw_rad), -std::sin(yaw_rad), 0.0);
  Matrix3 R;
  R << x_ee, z_ee.cross(x_ee), z_ee;
  return R;
}

std::optional<JointVector> palm_down_configuration(const model::RobotModel& model, const model::TableFrame& table,
                                                   const Vector3& p_ee_ws, double yaw_rad, const JointVector& q_seed,
                                                   const std::string& contact_frame) {
  const model::FrameId palm = model.frame_id(contact_frame);
  model::RobotData data(model);
  const Vector3 p_target_b = table.point_in_b(p_ee_ws);
  const Matrix3 R_target_b = table.T_b_ws().linear() * palm_down_rotation_ws(yaw_rad);
  const auto& lim = model.limits();
  JointVector q = q_seed;
  Jacobian J;
  constexpr double kDamping = 1e-4;
  for (int iter = 0; iter < 500; ++iter) {
    model::forward_kinematics(model, data, q);
    const Pose T = model::frame_pose(model, data, palm);
    Vector6 err;
    err.head<3>() = p_target_b - T.translation();
    const Matrix3 R_err = R_target_b * T.linear().transpose();
    const Eigen::AngleAxisd aa(R_err);
    err.tail<3>() = aa.angle() * aa.axis();
    if (err.head<3>().norm() < 1e-9 && err.tail<3>().norm() < 1e-9) {
      for (int i = 0; i < kNumJoints; ++i)
        if (q[i] < lim.position_min_rad[i] || q[i] > lim.position_max_rad[i]) return std::nullopt;
      return q;
    }
    model::frame_jacobian(model, data, palm, J);
    // Damped least squares plus a pull towards the seed in the null space (stay near the seed's posture); the
    // pull stops near the goal, where the damped projector would otherwise leave a residual.
    const double pull = err.norm() > 1e-3 ? 0.2 : 0.0;
    const Matrix6 JJt = J * J.transpose() + kDamping * Matrix6::Identity();
    const Eigen::Matrix<double, kNumJoints, 6> J_pinv = J.transpose() * JJt.ldlt().solve(Matrix6::Identity());
    JointVector dq = J_pinv * err + (JointMatrix::Identity() - J_pinv * J) * (pull * (q_seed - q));
    const double step = dq.norm();
    if (step > 0.3) dq *= 0.3 / step;
    q += dq;
  }
  return std::nullopt;
}

}  // namespace hfpc::sim
