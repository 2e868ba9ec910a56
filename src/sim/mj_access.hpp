// SPDX-License-Identifier: Apache-2.0
#pragma once
// Small reads of MuJoCo's model and data shared by the simulator's files. Internal to sim.
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "model/types.hpp"

namespace hfpc::sim::mj_access {

/// The id of a named element of the generated MJCF (a missing one is a builder bug: std::runtime_error).
inline int require_id(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("sim: generated MJCF lacks '") + name + "'");
  return id;
}

/// Pose of a body in the world frame (the robot base {b}).
inline Pose body_pose_b(const mjData* d, int body) {
  Pose T = Pose::Identity();
  T.translation() = Vector3(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  return T;
}

/// Pose of a site in the world frame (the robot base {b}).
inline Pose site_pose_b(const mjData* d, int site) {
  Pose T = Pose::Identity();
  T.translation() = Vector3(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
  return T;
}

}  // namespace hfpc::sim::mj_access
