// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared set-up of the sim tests: the world built from the repo's URDF and a palm-down pose over the table.
#include <gtest/gtest.h>

#include "model/kinematics.hpp"
#include "sim/palm_down_ik.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"

namespace hfpc::sim::test {

inline WorldConfig test_config() {
  WorldConfig config;
  config.urdf_path = hfpc::test::lwr_urdf_path();
  config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  // These tests check the world against the model library: the perfect twin. The realistic plant's effects
  // have their own tests (test_plant.cpp).
  config.plant.profile = PlantProfile::ideal;
  // They press with the palm flat (ZYZ theta = pi/2), where link 5 reaches into the table: without the arm's
  // collision capsules, which tests/control_sim/test_link_clearance_sim.cpp covers (issue 17).
  config.link_geometry = false;
  config.link_capsules = hfpc::test::lwr_link_capsules();
  config.self_collision_exclude = hfpc::test::lwr_self_collision_exclude();
  return config;
}

/// q with the palm centre E at p_ee_ws, palm down.
inline JointVector palm_down_q(const SimulatedRobot& robot, const Vector3& p_ee_ws) {
  const auto q = palm_down_configuration(robot.believed_model(), robot.table_frame(), p_ee_ws, 0.0,
                                         hfpc::test::lwr_palm_down_seed());
  if (!q) throw std::runtime_error("palm_down_q: IK did not converge");
  return *q;
}

/// Joint torque that makes the hand push on the environment with the pure force f_push_b (base axes) at E:
/// tau = J_S' w_S with w_S = [f; (p_E - p_S) x f], the same wrench moved to S (report eq. 9).
inline JointVector pushing_torque(const model::RobotModel& model, model::RobotData& data, const JointVector& q,
                                  const Vector3& f_push_b) {
  model::forward_kinematics(model, data, q);
  const auto s = model.frame_id("ft_sensor");
  const auto e = model.frame_id("palm");
  Jacobian J_s;
  model::frame_jacobian(model, data, s, J_s);
  const Vector3 p_s = model::frame_pose(model, data, s).translation();
  const Vector3 p_e = model::frame_pose(model, data, e).translation();
  Wrench w_s;
  w_s << f_push_b, (p_e - p_s).cross(f_push_b);
  return J_s.transpose() * w_s;
}

/// Joint damping -B(q) qd / tau_s: every joint's velocity decays with the time constant tau_s (0.03 s is well
/// inside what the 3 ms cycle can hold). Vanishes at rest, so it does not change a static equilibrium.
inline JointVector damping_torque(const model::RobotModel& model, model::RobotData& data, const JointVector& q,
                                  const JointVector& qd, double time_constant_s = 0.03) {
  model::forward_kinematics(model, data, q);
  return -model::compute_mass_matrix(model, data) * qd / time_constant_s;
}

}  // namespace hfpc::sim::test
