// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared fixtures of the model tests: the LWR4+ model and random states inside the joint limits.
#include <random>
#include <string>

#include "model/kinematics.hpp"
#include "support/robot_files.hpp"

namespace hfpc::model::test {

inline const RobotModel& lwr() { return hfpc::test::lwr_model(); }

/// Uniform inside 95 % of the position limits.
inline JointVector random_q(std::mt19937& rng) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    std::uniform_real_distribution<double> u(0.95 * lwr().limits().position_min_rad[j],
                                             0.95 * lwr().limits().position_max_rad[j]);
    q[j] = u(rng);
  }
  return q;
}

/// Standard normal joint rates, rad/s.
inline JointVector random_qd(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  JointVector qd;
  for (int j = 0; j < kNumJoints; ++j) qd[j] = n(rng);
  return qd;
}

/// Rotation vector of R (log map): R = exp(skew(result)).
inline Vector3 rotation_log(const Matrix3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline constexpr int kNumRandomStates = 100;

}  // namespace hfpc::model::test
