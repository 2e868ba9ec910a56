// SPDX-License-Identifier: Apache-2.0
// TableFrame and shift_wrench by closed forms, and the mounted sensor and hand against the URDF's own numbers.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>

#include "model/table_frame.hpp"
#include "model_test_support.hpp"
#include "support/kdl_chain.hpp"
#include "support/robot_files.hpp"

namespace hfpc::model {
namespace {

using test::lwr;

Pose random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  T.translation() = Vector3(n(rng), n(rng), n(rng));
  return T;
}

Vector3 random_vector(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(rng), n(rng), n(rng)};
}

TEST(TableFrame, PoseAndPointTransformsAreTheInverseOfTbws) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    const TableFrame table(random_pose(rng));
    const Pose T_b_x = random_pose(rng);
    const Pose expected = table.T_b_ws().inverse() * T_b_x;
    EXPECT_LT((table.pose_in_ws(T_b_x).matrix() - expected.matrix()).norm(), 1e-12);
    const Vector3 p_b = random_vector(rng);
    EXPECT_LT((table.point_in_b(table.point_in_ws(p_b)) - p_b).norm(), 1e-12);
    EXPECT_LT((table.R_ws_b() * table.T_b_ws().linear() - Matrix3::Identity()).norm(), 1e-12);
  }
  const TableFrame offset = TableFrame::from_offset(Vector3(-0.7, 0.0, 0.075));
  EXPECT_LT((offset.point_in_ws(Vector3(-0.7, 0.1, 0.075)) - Vector3(0.0, 0.1, 0.0)).norm(), 1e-15);
}

// Power f.v + tau.omega of a wrench on a moving body is the same in every frame and about every reference point,
// when twist and wrench are moved consistently (v_q = v_p + omega x (q - p), tau_q = tau_p + (p - q) x f).
TEST(TableFrame, PowerIsInvariantUnderAxesAndReferencePointChanges) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const TableFrame table(random_pose(rng));
    Twist twist_p_b;
    twist_p_b << random_vector(rng), random_vector(rng);
    Wrench wrench_p_b;
    wrench_p_b << random_vector(rng), random_vector(rng);
    const double power = wrench_p_b.dot(twist_p_b);
    EXPECT_NEAR(table.wrench_in_ws(wrench_p_b).dot(table.twist_in_ws(twist_p_b)), power, 1e-12);
    EXPECT_LT((table.wrench_in_b(table.wrench_in_ws(wrench_p_b)) - wrench_p_b).norm(), 1e-12);

    const Vector3 p_to_q = random_vector(rng);
    Twist twist_q_b = twist_p_b;
    twist_q_b.head<3>() += twist_p_b.tail<3>().cross(p_to_q);
    const Wrench wrench_q_b = shift_wrench(wrench_p_b, p_to_q);
    EXPECT_NEAR(wrench_q_b.dot(twist_q_b), power, 1e-12);
    EXPECT_LT((wrench_q_b.head<3>() - wrench_p_b.head<3>()).norm(), 1e-15);
    EXPECT_LT((shift_wrench(wrench_q_b, -p_to_q) - wrench_p_b).norm(), 1e-12);
  }
  // a pure force f at point p has the moment p x f about the origin
  const Vector3 p(0.1, -0.2, 0.3), f(1.0, 2.0, -3.0);
  Wrench at_p;
  at_p << f, Vector3::Zero();
  EXPECT_LT((shift_wrench(at_p, -p).tail<3>() - p.cross(f)).norm(), 1e-15);
}

TEST(TableFrame, JacobianInWsMapsJointRatesToTheTwistInWs) {
  RobotData data(lwr());
  const FrameId palm = lwr().frame_id("palm");
  std::mt19937 rng(43);
  for (int trial = 0; trial < 50; ++trial) {
    const TableFrame table(random_pose(rng));
    const JointVector q = test::random_q(rng), qd = test::random_qd(rng);
    forward_kinematics(lwr(), data, q, qd);
    Jacobian J_b;
    frame_jacobian(lwr(), data, palm, J_b);
    EXPECT_LT((table.jacobian_in_ws(J_b) * qd - table.twist_in_ws(frame_twist(lwr(), data, palm))).norm(), 1e-12);
  }
}

struct UrdfLinkInertial {
  double mass_kg;
  Vector3 com_in_link_m;
};

/// Read straight from the URDF with urdfdom (not through RobotModel): a link's mass and CoM in its own frame,
/// and the offset of each fixed joint.
class UrdfNumbers {
 public:
  UrdfNumbers() {
    std::ifstream in(hfpc::test::lwr_urdf_path());
    std::stringstream text;
    text << in.rdbuf();
    urdf_ = urdf::parseURDF(text.str());
  }
  UrdfLinkInertial inertial(const std::string& link) const {
    const auto& in = urdf_->getLink(link)->inertial;
    return {in->mass, Vector3(in->origin.position.x, in->origin.position.y, in->origin.position.z)};
  }
  /// Offset of `link` in its parent's frame (the fixed joints here have no rotation; checked).
  Vector3 offset_in_parent(const std::string& link) const {
    const urdf::Pose& p = urdf_->getLink(link)->parent_joint->parent_to_joint_origin_transform;
    EXPECT_NEAR(std::abs(p.rotation.w), 1.0, 1e-12) << link;
    return {p.position.x, p.position.y, p.position.z};
  }

 private:
  urdf::ModelInterfaceSharedPtr urdf_;
};

TEST(MountedSensorAndHand, MassAndComPastTheFlangeMatchTheUrdf) {
  const UrdfNumbers urdf;
  const UrdfLinkInertial mount = urdf.inertial("ft_mount");
  const UrdfLinkInertial hand = urdf.inertial("hand");
  const Vector3 mount_com_flange = urdf.offset_in_parent("ft_mount") + mount.com_in_link_m;
  const Vector3 hand_com_flange = urdf.offset_in_parent("ft_mount") + urdf.offset_in_parent("ft_sensor") +
                                  urdf.offset_in_parent("hand") + hand.com_in_link_m;
  const double mass_kg = mount.mass_kg + hand.mass_kg;
  const Vector3 com_flange_m = (mount.mass_kg * mount_com_flange + hand.mass_kg * hand_com_flange) / mass_kg;

  const BodyInertia past_flange = lwr().inertia_past_frame(lwr().frame_id("flange"));
  const BodyInertia link7 = [&] {
    const UrdfLinkInertial l7 = urdf.inertial("link_7");
    BodyInertia out;
    out.mass_kg = l7.mass_kg;
    out.com_m = l7.com_in_link_m;
    return out;
  }();
  EXPECT_NEAR(past_flange.mass_kg, mass_kg, 1e-12);
  EXPECT_LT((past_flange.com_m - com_flange_m).norm(), 1e-12);
  // the sensor and hand are merged into body 7 (the flange is link_7's own frame)
  EXPECT_NEAR(lwr().body_inertia(kNumJoints - 1).mass_kg, link7.mass_kg + mass_kg, 1e-12);
  EXPECT_LT((lwr().body_inertia(kNumJoints - 1).com_m -
             (link7.mass_kg * link7.com_m + mass_kg * com_flange_m) / (link7.mass_kg + mass_kg))
                .norm(),
            1e-12);
}

TEST(MountedSensorAndHand, HandPastTheSensorIsTheReportEstimate) {
  // report section 4.3.1: 0.6848 kg, CoM (0.32, 0.28, 11.20) cm from S
  const BodyInertia hand = lwr().inertia_past_frame(lwr().frame_id("ft_sensor"));
  EXPECT_NEAR(hand.mass_kg, 0.6848, 1e-12);
  EXPECT_LT((hand.com_m - Vector3(0.0032, 0.0028, 0.112)).norm(), 1e-12);
  // the palm E carries nothing past itself
  EXPECT_EQ(lwr().inertia_past_frame(lwr().frame_id("palm")).mass_kg, 0.0);
}

TEST(MountedSensorAndHand, TotalMassSeenByKdlIncludesSensorAndHand) {
  double urdf_mass_kg = 0.0;
  const UrdfNumbers urdf;
  for (const char* link : {"link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "link_7", "ft_mount", "hand"})
    urdf_mass_kg += urdf.inertial(link).mass_kg;
  double kdl_mass_kg = 0.0;
  for (const KDL::Segment& segment : hfpc::test::lwr_kdl_chain().segments)
    kdl_mass_kg += segment.getInertia().getMass();
  double model_mass_kg = 0.0;
  for (int k = 0; k < kNumJoints; ++k) model_mass_kg += lwr().body_inertia(k).mass_kg;
  EXPECT_NEAR(kdl_mass_kg, urdf_mass_kg, 1e-12);
  EXPECT_NEAR(model_mass_kg, urdf_mass_kg, 1e-12);
}

}  // namespace
}  // namespace hfpc::model
