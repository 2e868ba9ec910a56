// SPDX-License-Identifier: Apache-2.0
// The model on made-up 7-joint arms, as Pinocchio's sample models test theirs: random joint origins, axes and
// inertias, a fixed flange and tip past the last joint and a fixed bracket hanging off the path from link 3.
// Each arm's mass matrix, C(q, qd) qd, G(q), tip pose and tip Jacobian against KDL's solvers on the same URDF read
// apart (support/kdl_chain.hpp), and its kinetic energy against the sum over the bodies of 1/2 m v_c^2 +
// 1/2 w' I w from the frames' own twists.
#include <gtest/gtest.h>

#include <array>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>
#include <sstream>
#include <string>

#include "model/kinematics.hpp"
#include "support/kdl_chain.hpp"

namespace hfpc::model {
namespace {

class RandomArm {
 public:
  explicit RandomArm(unsigned seed) : rng_(seed) {
    out_.precision(17);
    out_ << "<robot name=\"random_" << seed << "\">\n<link name=\"base_link\"/>\n";
    std::string parent = "base_link";
    for (int j = 1; j <= kNumJoints; ++j) {
      const std::string link = "link_" + std::to_string(j);
      link_with_inertia(link);
      out_ << "<joint name=\"joint_" << j << "\" type=\"" << (j == 4 ? "continuous" : "revolute") << "\">";
      origin(0.25);
      const Vector3 axis = Vector3(normal(), normal(), normal()).normalized();
      out_ << "<axis xyz=\"" << axis.x() << ' ' << axis.y() << ' ' << axis.z() << "\"/><parent link=\"" << parent
           << "\"/><child link=\"" << link << "\"/><limit lower=\"-2.9\" upper=\"2.9\" velocity=\"2\" effort=\"100\"/>"
           << "</joint>\n";
      parent = link;
    }
    fixed("link_7", "flange", true);
    fixed("flange", "tip", true);
    fixed("link_3", "bracket", true);
    out_ << "</robot>\n";
  }
  std::string urdf() const { return out_.str(); }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }
  void origin(double reach_m) {
    out_ << "<origin xyz=\"" << uniform(-reach_m, reach_m) << ' ' << uniform(-reach_m, reach_m) << ' '
         << uniform(0.0, reach_m) << "\" rpy=\"" << uniform(-3.0, 3.0) << ' ' << uniform(-1.5, 1.5) << ' '
         << uniform(-3.0, 3.0) << "\"/>";
  }
  void link_with_inertia(const std::string& name) {
    // A positive definite inertia from three principal moments that keep the triangle inequality, rotated.
    const double a = uniform(0.01, 0.05), b = uniform(0.01, 0.05), c = uniform(0.01, 0.05);
    const Matrix3 R = Eigen::Quaterniond(normal(), normal(), normal(), normal()).normalized().toRotationMatrix();
    const Matrix3 I = R * Vector3(b + c, a + c, a + b).asDiagonal() * R.transpose();
    out_ << "<link name=\"" << name << "\"><inertial>";
    origin(0.08);
    out_ << "<mass value=\"" << uniform(0.3, 3.0) << "\"/><inertia ixx=\"" << I(0, 0) << "\" ixy=\"" << I(0, 1)
         << "\" ixz=\"" << I(0, 2) << "\" iyy=\"" << I(1, 1) << "\" iyz=\"" << I(1, 2) << "\" izz=\"" << I(2, 2)
         << "\"/></inertial></link>\n";
  }
  void fixed(const std::string& parent, const std::string& child, bool with_mass) {
    if (with_mass) link_with_inertia(child);
    out_ << "<joint name=\"" << parent << "_to_" << child << "\" type=\"fixed\">";
    origin(0.1);
    out_ << "<parent link=\"" << parent << "\"/><child link=\"" << child << "\"/></joint>\n";
  }

  std::mt19937 rng_;
  std::ostringstream out_;
};

KDL::JntArray to_kdl(const JointVector& v) {
  KDL::JntArray out(kNumJoints);
  out.data = v;
  return out;
}

constexpr unsigned kArms = 6;

TEST(RandomChains, DynamicsKinematicsAndEnergyAgreeWithKdlAndWithTheBodies) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.8, 2.8);
  std::normal_distribution<double> rate(0.0, 1.0);
  for (unsigned arm = 0; arm < kArms; ++arm) {
    const std::string urdf = RandomArm(100 + arm).urdf();
    ModelOptions options;
    options.tip_link = "tip";
    const RobotModel model = RobotModel::from_urdf_string(urdf, "random arm " + std::to_string(arm), options);
    const KDL::Chain chain = test::kdl_chain_from_urdf_string(urdf, "random arm", "base_link", "tip");
    KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
    KDL::ChainJntToJacSolver jac_solver(chain);
    KDL::ChainFkSolverPos_recursive fk(chain);
    RobotData data(model);
    const FrameId tip = model.frame_id("tip");
    for (int trial = 0; trial < 10; ++trial) {
      JointVector q, qd;
      for (int j = 0; j < kNumJoints; ++j) {
        q[j] = angle(rng);
        qd[j] = rate(rng);
      }
      SCOPED_TRACE("arm " + std::to_string(arm) + ", trial " + std::to_string(trial));
      forward_kinematics(model, data, q, qd);
      KDL::JntSpaceInertiaMatrix B_kdl(kNumJoints);
      KDL::JntArray c_kdl(kNumJoints), g_kdl(kNumJoints);
      ASSERT_GE(dyn.JntToMass(to_kdl(q), B_kdl), 0);
      ASSERT_GE(dyn.JntToCoriolis(to_kdl(q), to_kdl(qd), c_kdl), 0);
      ASSERT_GE(dyn.JntToGravity(to_kdl(q), g_kdl), 0);
      const JointMatrix& B = compute_mass_matrix(model, data);
      EXPECT_LT((B - B_kdl.data).norm(), 1e-10 * B_kdl.data.norm());
      EXPECT_LT((compute_coriolis(model, data) - c_kdl.data).norm(), 1e-9 * (1.0 + c_kdl.data.norm()));
      EXPECT_LT((compute_gravity(model, data) - g_kdl.data).norm(), 1e-10 * (1.0 + g_kdl.data.norm()));

      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(to_kdl(q), F), 0);
      const Pose T = frame_pose(model, data, tip);
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(T.translation()(r), F.p(r), 1e-12);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(T.linear()(r, c), F.M(r, c), 1e-12);
      }
      KDL::Jacobian J_kdl(kNumJoints);
      ASSERT_GE(jac_solver.JntToJac(to_kdl(q), J_kdl), 0);
      Jacobian J;
      frame_jacobian(model, data, tip, J);
      EXPECT_LT((J - J_kdl.data).norm(), 1e-12 * (1.0 + J_kdl.data.norm()));

      // Kinetic energy from each body's own twist: v at the centre of mass and w, with the body's inertia.
      double from_bodies_J = 0.0;
      for (int k = 0; k < kNumJoints; ++k) {
        const FrameId body_frame = model.frame_id(model.body_names()[static_cast<std::size_t>(k)]);
        const Pose T_b_body = frame_pose(model, data, body_frame);
        const Twist twist = frame_twist(model, data, body_frame);
        const BodyInertia& I = model.body_inertia(k);
        const Vector3 w = twist.tail<3>();
        const Vector3 v_com = twist.head<3>() + w.cross(T_b_body.linear() * I.com_m);
        const Matrix3 I_b = T_b_body.linear() * I.inertia_com_kgm2 * T_b_body.linear().transpose();
        from_bodies_J += 0.5 * I.mass_kg * v_com.squaredNorm() + 0.5 * w.dot(I_b * w);
      }
      EXPECT_NEAR(kinetic_energy(data), from_bodies_J, 1e-10 * (1.0 + from_bodies_J));
      EXPECT_NEAR(0.5 * qd.dot(B * qd), from_bodies_J, 1e-10 * (1.0 + from_bodies_J));
    }
  }
}

// The frames' own data (the simulator builds its bodies from it, sim/mjcf_builder.cpp): composing each frame's
// joint origin down from its parent gives its pose in its body, or the joint origin where a body starts, and the
// links' own inertials summed per body give the body's inertia.
TEST(RandomChains, FramesComposeToTheirBodiesAndInertias) {
  for (int arm = 0; arm < 4; ++arm) {
    ModelOptions options;
    options.tip_link = "tip";
    const RobotModel model = RobotModel::from_urdf_string(RandomArm(100 + arm).urdf(), "random arm", options);
    const std::vector<Frame>& frames = model.frames();
    std::array<BodyInertia, kNumJoints> summed{};
    for (const Frame& f : frames) {
      if (f.parent < 0) continue;
      const Frame& parent = frames[static_cast<std::size_t>(f.parent)];
      const Pose composed = parent.T_body_frame * f.T_parent_frame;
      const bool starts_body = f.body != parent.body;
      const Pose& expected = starts_body ? model.joint_origin(f.body) : f.T_body_frame;
      EXPECT_TRUE(composed.isApprox(expected, 1e-12)) << f.name;
      if (starts_body) {
        EXPECT_TRUE(f.T_body_frame.matrix() == Pose::Identity().matrix()) << f.name;
      }
      if (f.body >= 0) {
        const std::size_t k = static_cast<std::size_t>(f.body);
        summed[k] = combine(summed[k], transform(f.link_inertia, f.T_body_frame));
      }
    }
    for (int k = 0; k < kNumJoints; ++k) {
      const BodyInertia& body = model.body_inertia(k);
      EXPECT_NEAR(summed[static_cast<std::size_t>(k)].mass_kg, body.mass_kg, 1e-12);
      EXPECT_TRUE(summed[static_cast<std::size_t>(k)].inertia_com_kgm2.isApprox(body.inertia_com_kgm2, 1e-12));
      EXPECT_GT(body.mass_kg, 0.0);
    }
  }
}

}  // namespace
}  // namespace hfpc::model
