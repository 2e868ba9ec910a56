// SPDX-License-Identifier: Apache-2.0
// SimulatedRobot's ground truth: the poses, the contact forces and the links' clearance to the world, read off
// MuJoCo for the logs and the safety verdicts (never for the controller).
#include <algorithm>
#include <cmath>
#include <limits>

#include <mujoco/mujoco.h>

#include "sim/contact_filter.hpp"
#include "sim/mj_access.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::sim {

using mj_access::body_pose_b;
using mj_access::require_id;
using mj_access::site_pose_b;

void SimulatedRobot::init_link_clearance_geoms() {
  geom_link_capsule_.assign(static_cast<std::size_t>(m_->ngeom), -1);
  geom_is_obstacle_.assign(static_cast<std::size_t>(m_->ngeom), 0);
  if (!config_.link_geometry) return;
  const model::LinkCapsules& capsules = config_.link_capsules;
  for (int k = 0; k < model::kNumLinkCapsules; ++k) {
    const model::LinkCapsule& c = capsules[static_cast<std::size_t>(k)];
    if (c.measured()) geom_link_capsule_[static_cast<std::size_t>(require_id(m_, mjOBJ_GEOM, c.name.c_str()))] = k;
  }
  geom_is_obstacle_[static_cast<std::size_t>(require_id(m_, mjOBJ_GEOM, mjcf_names::table_geom))] = 1;
  const int housing = mj_name2id(m_, mjOBJ_BODY, "button_base");
  for (int g = 0; g < m_->ngeom; ++g) {
    const int body = m_->geom_bodyid[g];
    if ((object_body_ >= 0 && body == object_body_) || (housing >= 0 && body == housing))
      geom_is_obstacle_[static_cast<std::size_t>(g)] = 1;
  }
  clearance_pairs_.clear();
  clearance_contacts_.resize(mjMAXCONPAIR);
  for (int capsule = 0; capsule < m_->ngeom; ++capsule) {
    const int link = geom_link_capsule_[static_cast<std::size_t>(capsule)];
    if (link < 0) continue;
    for (int obstacle = 0; obstacle < m_->ngeom; ++obstacle) {
      if (!geom_is_obstacle_[static_cast<std::size_t>(obstacle)]) continue;
      // MuJoCo's narrow-phase table is filled for type1 <= type2 (mj_collideGeoms orders the pair the same way).
      const bool capsule_first = m_->geom_type[capsule] <= m_->geom_type[obstacle];
      const ClearancePair pair{capsule_first ? capsule : obstacle, capsule_first ? obstacle : capsule, link};
      if (mjCOLLISIONFUNC[m_->geom_type[pair.geom1]][m_->geom_type[pair.geom2]] == nullptr)
        throw std::runtime_error("SimulatedRobot: MuJoCo has no narrow phase for a link capsule and geom " +
                                 std::to_string(obstacle));
      clearance_pairs_.push_back(pair);
    }
  }
}

void SimulatedRobot::link_clearance(GroundTruth& gt) const {
  gt.min_link_clearance_m = kLinkClearanceRange_m;
  gt.closest_link = -1;
  gt.link_contact_count = 0;
  gt.link_clearance_m.fill(kLinkClearanceRange_m);
  // Distances: MuJoCo's narrow phase for each capsule-obstacle pair at the range as margin (contacts closer than
  // the margin, each with its signed distance), on the geometry of the last step.
  for (const ClearancePair& pair : clearance_pairs_) {
    const int found = mjCOLLISIONFUNC[m_->geom_type[pair.geom1]][m_->geom_type[pair.geom2]](
        m_, d_, clearance_contacts_.data(), pair.geom1, pair.geom2, kLinkClearanceRange_m);
    double& per_link_m = gt.link_clearance_m[static_cast<std::size_t>(pair.link)];
    for (int c = 0; c < found; ++c) {
      const double dist_m = clearance_contacts_[static_cast<std::size_t>(c)].dist;
      per_link_m = std::min(per_link_m, dist_m);
      if (dist_m < gt.min_link_clearance_m) {
        gt.min_link_clearance_m = dist_m;
        gt.closest_link = pair.link;
      }
    }
  }
  // Contacts: the pairs MuJoCo's collision detection found touching (margin 0) and passed to the solver.
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const bool link1 = geom_link_capsule_[static_cast<std::size_t>(con.geom1)] >= 0;
    const bool link2 = geom_link_capsule_[static_cast<std::size_t>(con.geom2)] >= 0;
    if ((link1 && geom_is_obstacle_[static_cast<std::size_t>(con.geom2)]) ||
        (link2 && geom_is_obstacle_[static_cast<std::size_t>(con.geom1)]))
      ++gt.link_contact_count;
  }
}

GroundTruth SimulatedRobot::ground_truth() const {
  GroundTruth gt;
  gt.time_s = d_->time;
  for (int i = 0; i < kNumJoints; ++i) {
    gt.q_rad[i] = d_->qpos[arm_qpos_[static_cast<std::size_t>(i)]];
    gt.qd_rad_s[i] = d_->qvel[arm_dof_[static_cast<std::size_t>(i)]];
  }
  const Pose T_b_ee = site_pose_b(d_, palm_site_);
  const Pose T_b_s = site_pose_b(d_, ft_site_);
  Vector3 force_b = Vector3::Zero();
  Vector3 torque_at_ee_b = Vector3::Zero();
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const int body1 = m_->geom_bodyid[con.geom1];
    const int body2 = m_->geom_bodyid[con.geom2];
    const bool hand1 = body_is_hand_[static_cast<std::size_t>(body1)] != 0;
    const bool hand2 = body_is_hand_[static_cast<std::size_t>(body2)] != 0;
    if (hand1 == hand2) continue;
    if (con.efc_address < 0) continue;  // detected within a link's sensing margin only: no force
    mjtNum local[6];
    mj_contactForce(m_, d_, c, local);
    // The contact frame's rows are its axes in world; the force acts on geom2 along +normal (geom1 -> geom2).
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(con.frame);
    Vector3 f_on_geom2 = frame.transpose() * Vector3(local[0], local[1], local[2]);
    Vector3 t_on_geom2 = frame.transpose() * Vector3(local[3], local[4], local[5]);
    if (hand1) {
      f_on_geom2 = -f_on_geom2;
      t_on_geom2 = -t_on_geom2;
    }
    const Vector3 p(con.pos[0], con.pos[1], con.pos[2]);
    force_b += f_on_geom2;
    torque_at_ee_b += t_on_geom2 + (p - T_b_ee.translation()).cross(f_on_geom2);
    ++gt.hand_contact_count;
  }
  Wrench at_ee_b;
  at_ee_b << force_b, torque_at_ee_b;
  gt.contact_wrench_ws_at_palm = table_.wrench_in_ws(at_ee_b);
  const Wrench at_s_b = model::shift_wrench(at_ee_b, T_b_s.translation() - T_b_ee.translation());
  const Matrix3 R_s_b = T_b_s.linear().transpose();
  gt.contact_wrench_s << R_s_b * at_s_b.head<3>(), R_s_b * at_s_b.tail<3>();
  gt.ft_true_s = true_ft_reading_s();
  if (object_body_ >= 0) gt.T_ws_object = table_.pose_in_ws(body_pose_b(d_, object_body_));
  if (button_qpos_ >= 0) gt.button_travel_m = -d_->qpos[button_qpos_];
  if (pad_qpos_ >= 0) gt.pad_compression_m = -d_->qpos[pad_qpos_];
  link_clearance(gt);
  return gt;
}

}  // namespace hfpc::sim
