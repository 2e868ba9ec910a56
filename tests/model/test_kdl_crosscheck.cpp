// SPDX-License-Identifier: Apache-2.0
// The model library's own recursive algorithms against KDL's solvers on the same chain (a second library).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "model/kinematics.hpp"
#include "support/kdl_chain.hpp"
#include "support/robot_files.hpp"
#include "support/text_file.hpp"

namespace hfpc::model {
namespace {

JointVector random_q(std::mt19937& rng, const RobotModel& model) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    std::uniform_real_distribution<double> u(0.95 * model.limits().position_min_rad[j],
                                             0.95 * model.limits().position_max_rad[j]);
    q[j] = u(rng);
  }
  return q;
}

KDL::JntArray to_kdl(const JointVector& v) {
  KDL::JntArray out(kNumJoints);
  out.data = v;
  return out;
}

/// B, C qd, G, the palm's Jacobian and pose of the model against KDL's solvers on the same URDF's chain.
void expect_model_equals_kdl(const RobotModel& model, const KDL::Chain& chain) {
  RobotData data(model);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  const FrameId palm = model.frame_id("palm");
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_q(rng, model);
    JointVector qd;
    for (int j = 0; j < kNumJoints; ++j) qd[j] = n(rng);
    forward_kinematics(model, data, q, qd);
    KDL::JntSpaceInertiaMatrix B_kdl(kNumJoints);
    KDL::JntArray c_kdl(kNumJoints), g_kdl(kNumJoints);
    ASSERT_GE(dyn.JntToMass(to_kdl(q), B_kdl), 0);
    ASSERT_GE(dyn.JntToCoriolis(to_kdl(q), to_kdl(qd), c_kdl), 0);
    ASSERT_GE(dyn.JntToGravity(to_kdl(q), g_kdl), 0);
    EXPECT_LT((compute_mass_matrix(model, data) - B_kdl.data).norm(), 1e-10 * B_kdl.data.norm());
    EXPECT_LT((compute_coriolis(model, data) - c_kdl.data).norm(), 1e-9 * (1.0 + c_kdl.data.norm()));
    EXPECT_LT((compute_gravity(model, data) - g_kdl.data).norm(), 1e-10 * g_kdl.data.norm());
    KDL::Jacobian J_kdl(kNumJoints);
    ASSERT_GE(jac_solver.JntToJac(to_kdl(q), J_kdl), 0);
    Jacobian J;
    frame_jacobian(model, data, palm, J);
    EXPECT_LT((J - J_kdl.data).norm(), 1e-12);
    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(to_kdl(q), F), 0);
    const Pose T = frame_pose(model, data, palm);
    EXPECT_LT((T.translation() - Vector3(F.p.x(), F.p.y(), F.p.z())).norm(), 1e-12);
  }
}

TEST(KdlCrossCheck, MassMatrixCoriolisGravityAndPalmJacobianAgree) {
  expect_model_equals_kdl(hfpc::test::lwr_model(), hfpc::test::lwr_kdl_chain());
}

// The Panda (models/panda.urdf, arms/panda.yaml): its rotated base, its alternating +-pi/2 joint frames and the
// identified full inertia tensors.
TEST(KdlCrossCheck, ThePandaAgreesToo) {
  const std::string urdf = hfpc::test::read_text_file(hfpc::test::panda_urdf_path());
  const RobotModel model = RobotModel::from_urdf_string(urdf, "panda.urdf");
  expect_model_equals_kdl(model, hfpc::test::kdl_chain_from_urdf_string(urdf, "panda.urdf", "base_link", "palm"));
}

}  // namespace
}  // namespace hfpc::model
