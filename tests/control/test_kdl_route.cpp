// SPDX-License-Identifier: Apache-2.0
// The whole control cycle by a second route: the hybrid controller fed with KDL's cycle terms
// (tests/support/kdl_cycle_terms.hpp) against the same controller fed with this library's recursions, cycle by cycle,
// with motion, contact, the force law's integral and the observer all active.
#include <gtest/gtest.h>

#include <cmath>

#include "control/hybrid_controller.hpp"
#include "plant.hpp"
#include "support/kdl_chain.hpp"
#include "support/kdl_cycle_terms.hpp"

namespace hfpc::control {
namespace {

using test::lwr_model;

model::CycleFrames cycle_frames(const model::RobotModel& model) {
  return {model.frame_id("ft_sensor"), model.frame_id("palm"), model.frame_id("link_4"), model.frame_id("link_5")};
}

TEST(KdlRoute, CycleTermsAgreeWithThisLibrarysOnEveryTerm) {
  const model::RobotModel& model = lwr_model();
  model::RobotData data(model);
  test::KdlCycleTerms kdl(model, test::lwr_kdl_chain(), cycle_frames(model));
  model::CycleTerms ours, theirs;
  for (int k = 0; k < 20; ++k) {
    JointVector q = test::nominal_q(), qd;
    for (int i = 0; i < kNumJoints; ++i) {
      q(i) += 0.3 * std::sin(1.7 * (i + 1) + 0.9 * k);
      qd(i) = 0.8 * std::cos(0.6 * (i + 1) + 1.3 * k);
    }
    model::compute_cycle_terms(model, data, cycle_frames(model), q, qd, ours);
    kdl.compute(q, qd, theirs);
    const Pose* pose_ours[4] = {&ours.T_b_s, &ours.T_b_ee, &ours.T_b_l4, &ours.T_b_l5};
    const Pose* pose_theirs[4] = {&theirs.T_b_s, &theirs.T_b_ee, &theirs.T_b_l4, &theirs.T_b_l5};
    const Jacobian* J_ours[4] = {&ours.J_s, &ours.J_ee, &ours.J_l4, &ours.J_l5};
    const Jacobian* J_theirs[4] = {&theirs.J_s, &theirs.J_ee, &theirs.J_l4, &theirs.J_l5};
    for (int f = 0; f < 4; ++f) {
      EXPECT_LT((pose_ours[f]->matrix() - pose_theirs[f]->matrix()).norm(), 1e-12) << "frame " << f;
      EXPECT_LT((*J_ours[f] - *J_theirs[f]).norm(), 1e-12) << "frame " << f;
    }
    EXPECT_LT((ours.jdot_qd_ee - theirs.jdot_qd_ee).norm(), 1e-10 * (1.0 + theirs.jdot_qd_ee.norm()));
    EXPECT_LT((ours.jdot_qd_s - theirs.jdot_qd_s).norm(), 1e-10 * (1.0 + theirs.jdot_qd_s.norm()));
    EXPECT_LT((ours.mass_matrix - theirs.mass_matrix).norm(), 1e-10 * theirs.mass_matrix.norm());
    EXPECT_LT((ours.coriolis - theirs.coriolis).norm(), 1e-9 * (1.0 + theirs.coriolis.norm()));
  }
}

TEST(KdlRoute, HybridCycleGivesTheSameTorqueThroughKdl) {
  const model::RobotModel& model = lwr_model();
  HybridControllerConfig config;
  config.observer_gain_per_s = 100.0;
  config.stiffness_scheduling = true;
  HybridController ours, through_kdl;
  ours.configure(model, config);
  through_kdl.configure(model, config);
  test::KdlCycleTerms kdl(model, test::lwr_kdl_chain(), cycle_frames(model));
  through_kdl.set_cycle_terms_source(kdl.source());

  RobotMeasurement m;
  m.q_msr_rad = test::nominal_q();
  ASSERT_TRUE(ours.activate(m).ok);
  ASSERT_TRUE(through_kdl.activate(m).ok);
  for (HybridController* c : {&ours, &through_kdl}) {
    c->set_pressing_force(0.0, 3.0, 0.3);
    c->set_force_integral(true);
    Vector6 goal = c->status().x_ref_ws;
    goal(0) += 0.02;
    c->set_pose_target(0.0, goal, 0.5);
  }
  const double dt_s = 0.003;
  double largest_torque_Nm = 0.0;
  for (int k = 1; k <= 200; ++k) {
    const double t_s = dt_s * k;
    for (int i = 0; i < kNumJoints; ++i) m.q_msr_rad(i) = test::nominal_q()(i) + 0.01 * std::sin(0.05 * k + i);
    Wrench contact_s = Wrench::Zero();
    contact_s(2) = 2.5 + 0.5 * std::sin(0.1 * k);
    contact_s(3) = 0.05 * std::cos(0.07 * k);
    const JointVector tau_ours = ours.update(t_s, dt_s, m, contact_s, &contact_s).tau_add_Nm;
    const JointVector tau_kdl = through_kdl.update(t_s, dt_s, m, contact_s, &contact_s).tau_add_Nm;
    ASSERT_TRUE(ours.status().reason == through_kdl.status().reason) << "cycle " << k;
    ASSERT_LT((tau_ours - tau_kdl).norm(), 1e-8 * (1.0 + tau_ours.norm())) << "cycle " << k;
    largest_torque_Nm = std::max(largest_torque_Nm, tau_ours.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_torque_Nm, 0.1);  // the comparison is of a cycle that does something
}

}  // namespace
}  // namespace hfpc::control
