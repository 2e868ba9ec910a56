// SPDX-License-Identifier: Apache-2.0
// Jacobians, twists and Jdot qd of every frame control uses, against central finite differences of forward
// kinematics and against KDL's ChainJntToJacDotSolver.
#include <gtest/gtest.h>

#include <kdl/chainjnttojacdotsolver.hpp>
#include <string>
#include <vector>

#include "model_test_support.hpp"
#include "support/kdl_chain.hpp"

namespace hfpc::model {
namespace {

using test::lwr;

const std::vector<std::string>& control_frames() {
  static const std::vector<std::string> names = {"ft_sensor", "palm", "link_4", "link_5", "link_7"};
  return names;
}

Pose pose_at(RobotData& data, FrameId frame, const JointVector& q) {
  forward_kinematics(lwr(), data, q);
  return frame_pose(lwr(), data, frame);
}

Jacobian jacobian_at(RobotData& data, FrameId frame, const JointVector& q) {
  forward_kinematics(lwr(), data, q);
  Jacobian J;
  frame_jacobian(lwr(), data, frame, J);
  return J;
}

TEST(Kinematics, JacobianOfEveryControlFrameMatchesFiniteDifferencesOfFk) {
  RobotData data(lwr());
  std::mt19937 rng(11);
  constexpr double h = 1e-6;
  for (const std::string& name : control_frames()) {
    const FrameId frame = lwr().frame_id(name);
    for (int trial = 0; trial < test::kNumRandomStates; ++trial) {
      const JointVector q = test::random_q(rng);
      const Jacobian J = jacobian_at(data, frame, q);
      Jacobian J_fd;
      for (int j = 0; j < kNumJoints; ++j) {
        JointVector dq = JointVector::Zero();
        dq[j] = h;
        const Pose T_plus = pose_at(data, frame, q + dq);
        const Pose T_minus = pose_at(data, frame, q - dq);
        J_fd.col(j).head<3>() = (T_plus.translation() - T_minus.translation()) / (2.0 * h);
        J_fd.col(j).tail<3>() = test::rotation_log(T_plus.linear() * T_minus.linear().transpose()) / (2.0 * h);
      }
      ASSERT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-7) << name << " at q = " << q.transpose();
    }
  }
}

TEST(Kinematics, FrameTwistEqualsJacobianTimesJointRates) {
  RobotData data(lwr());
  std::mt19937 rng(12);
  for (const std::string& name : control_frames()) {
    const FrameId frame = lwr().frame_id(name);
    for (int trial = 0; trial < test::kNumRandomStates; ++trial) {
      const JointVector q = test::random_q(rng);
      const JointVector qd = test::random_qd(rng);
      forward_kinematics(lwr(), data, q, qd);
      Jacobian J;
      frame_jacobian(lwr(), data, frame, J);
      const Twist expected = J * qd;
      ASSERT_LT((frame_twist(lwr(), data, frame) - expected).norm(), 1e-12 * (1.0 + expected.norm())) << name;
    }
  }
}

TEST(Kinematics, JdotQdMatchesFiniteDifferenceOfJacobianAlongQd) {
  RobotData data(lwr());
  std::mt19937 rng(13);
  constexpr double h = 1e-6;
  for (const std::string& name : control_frames()) {
    const FrameId frame = lwr().frame_id(name);
    for (int trial = 0; trial < test::kNumRandomStates; ++trial) {
      const JointVector q = test::random_q(rng);
      const JointVector qd = test::random_qd(rng);
      const Vector6 expected =
          (jacobian_at(data, frame, q + h * qd) - jacobian_at(data, frame, q - h * qd)) * qd / (2.0 * h);
      forward_kinematics(lwr(), data, q, qd);
      const Vector6 jdot_qd = frame_jdot_qd(lwr(), data, frame);
      ASSERT_LT((jdot_qd - expected).norm(), 1e-6 * (1.0 + expected.norm())) << name;
    }
  }
}

TEST(Kinematics, JdotQdMatchesKdlHybridJacDot) {
  const KDL::Chain& chain = hfpc::test::lwr_kdl_chain();
  KDL::ChainJntToJacDotSolver jacdot(chain);
  jacdot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);
  RobotData data(lwr());
  std::mt19937 rng(14);
  for (const std::string& name : control_frames()) {
    int segments_to_frame = -1;
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
      if (chain.getSegment(s).getName() == name) segments_to_frame = static_cast<int>(s) + 1;
    ASSERT_GT(segments_to_frame, 0) << name << " is not a segment of the KDL chain";
    const FrameId frame = lwr().frame_id(name);
    for (int trial = 0; trial < test::kNumRandomStates; ++trial) {
      const JointVector q = test::random_q(rng);
      const JointVector qd = test::random_qd(rng);
      KDL::JntArrayVel q_kdl(kNumJoints);
      q_kdl.q.data = q;
      q_kdl.qdot.data = qd;
      KDL::Twist jdot_qd_kdl;
      ASSERT_GE(jacdot.JntToJacDot(q_kdl, jdot_qd_kdl, segments_to_frame), 0);
      Vector6 expected;
      for (int r = 0; r < 6; ++r) expected[r] = jdot_qd_kdl[r];
      forward_kinematics(lwr(), data, q, qd);
      ASSERT_LT((frame_jdot_qd(lwr(), data, frame) - expected).norm(), 1e-10 * (1.0 + expected.norm())) << name;
    }
  }
}

TEST(Kinematics, CycleTermsEqualTheSingleCalls) {
  const CycleFrames frames{lwr().frame_id("ft_sensor"), lwr().frame_id("palm"), lwr().frame_id("link_4"),
                           lwr().frame_id("link_5")};
  RobotData data(lwr());
  RobotData reference(lwr());
  CycleTerms terms;
  std::mt19937 rng(15);
  for (int trial = 0; trial < test::kNumRandomStates; ++trial) {
    const JointVector q = test::random_q(rng);
    const JointVector qd = test::random_qd(rng);
    compute_cycle_terms(lwr(), data, frames, q, qd, terms);
    forward_kinematics(lwr(), reference, q, qd);
    Jacobian J;
    const std::pair<FrameId, const Jacobian*> jacobians[] = {{frames.sensor, &terms.J_s},
                                                             {frames.palm, &terms.J_ee},
                                                             {frames.link4, &terms.J_l4},
                                                             {frames.link5, &terms.J_l5}};
    for (const auto& [frame, J_cycle] : jacobians) {
      frame_jacobian(lwr(), reference, frame, J);
      ASSERT_LT((*J_cycle - J).norm(), 1e-12);
    }
    EXPECT_LT((terms.T_b_s.matrix() - frame_pose(lwr(), reference, frames.sensor).matrix()).norm(), 1e-12);
    EXPECT_LT((terms.T_b_ee.matrix() - frame_pose(lwr(), reference, frames.palm).matrix()).norm(), 1e-12);
    EXPECT_LT((terms.T_b_l4.matrix() - frame_pose(lwr(), reference, frames.link4).matrix()).norm(), 1e-12);
    EXPECT_LT((terms.T_b_l5.matrix() - frame_pose(lwr(), reference, frames.link5).matrix()).norm(), 1e-12);
    EXPECT_LT((terms.jdot_qd_ee - frame_jdot_qd(lwr(), reference, frames.palm)).norm(), 1e-10);
    EXPECT_LT((terms.jdot_qd_s - frame_jdot_qd(lwr(), reference, frames.sensor)).norm(), 1e-10);
    EXPECT_LT((terms.mass_matrix - compute_mass_matrix(lwr(), reference)).norm(), 1e-12);
    EXPECT_LT((terms.coriolis - compute_coriolis(lwr(), reference)).norm(), 1e-10);
  }
}

}  // namespace
}  // namespace hfpc::model
