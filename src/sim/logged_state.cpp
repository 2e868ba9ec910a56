// SPDX-License-Identifier: Apache-2.0
#include "sim/logged_state.hpp"

#include <stdexcept>

#include <mujoco/mujoco.h>

#include "sim/mjcf_builder.hpp"

namespace hfpc::sim {

namespace {

int qpos_of_joint(const mjModel* m, const char* name) {
  const int joint = mj_name2id(m, mjOBJ_JOINT, name);
  return joint < 0 ? -1 : m->jnt_qposadr[joint];
}

}  // namespace

void show_logged_state(SimulatedRobot& robot, const LoggedState& state) {
  robot.reset(state.q_rad);
  const mjModel* m = robot.mj_model();
  mjData* d = robot.mj_data();
  const int object_qpos = qpos_of_joint(m, "object_free");
  if (state.object && object_qpos >= 0) {
    const Pose& T_b_ws = robot.table_frame().T_b_ws();
    const Vector3 p_b = T_b_ws * state.object->p_ws_m;
    const Eigen::Quaterniond q_b(T_b_ws.linear() * Eigen::AngleAxisd(state.object->yaw_rad, Vector3::UnitZ()));
    for (int k = 0; k < 3; ++k) d->qpos[object_qpos + k] = p_b[k];
    d->qpos[object_qpos + 3] = q_b.w();
    d->qpos[object_qpos + 4] = q_b.x();
    d->qpos[object_qpos + 5] = q_b.y();
    d->qpos[object_qpos + 6] = q_b.z();
  }
  // The slides count travel and compression as negative positions (SimulatedRobot::ground_truth).
  const int button_qpos = qpos_of_joint(m, mjcf_names::button_joint);
  if (button_qpos >= 0) d->qpos[button_qpos] = -state.button_travel_m;
  const int pad_qpos = qpos_of_joint(m, mjcf_names::pad_joint);
  if (pad_qpos >= 0) d->qpos[pad_qpos] = -state.pad_compression_m;
  mj_forward(m, d);
}

Vector3 palm_position_world_m(const SimulatedRobot& robot) {
  const mjModel* m = robot.mj_model();
  const int site = mj_name2id(m, mjOBJ_SITE, mjcf_names::palm_site);
  if (site < 0) throw std::runtime_error("sim::palm_position_world_m: the model has no palm site");
  const mjData* d = robot.mj_data();
  return Vector3(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
}

}  // namespace hfpc::sim
