// SPDX-License-Identifier: Apache-2.0
// The SoftHand's fingers (models/softhand.xml, sim/softhand.hpp, sim/mjcf_builder.cpp): the adaptive synergy
// tau_q = R' tau_syn - E q checked on MuJoCo's own state (joint angles, tendon and actuator force) against the
// closed forms of the description, and the open hand's mass properties against the URDF's payload.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <mujoco/mujoco.h>

#include "sim/mjcf_builder.hpp"
#include "sim/softhand.hpp"
#include "sim_test_support.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_files.hpp"

namespace hfpc::sim::test {
namespace {

WorldConfig hand_config() {
  WorldConfig c = test_config();
  c.softhand_path = hfpc::test::softhand_path();
  return c;
}

/// The world of hand_config() without gravity: the arm stays where it is put and the fingers feel only the
/// tendon, their springs and their limits.
struct Weightless {
  SoftHandModel hand = SoftHandModel::from_file(hfpc::test::softhand_path());
  mjModel* m = load_mjcf_string(build_world_mjcf(hand_config()));
  mjData* d = nullptr;
  int motor = mj_name2id(m, mjOBJ_ACTUATOR, mjcf_names::hand_motor);
  int tendon = mj_name2id(m, mjOBJ_TENDON, mjcf_names::hand_tendon);
  std::vector<int> qpos;  ///< of the finger joints, tendon order

  Weightless() {
    m->opt.gravity[2] = 0.0;
    d = mj_makeData(m);
    for (int i = 0; i < hand.num_joints(); ++i) {
      const int j = mj_name2id(m, mjOBJ_JOINT, (std::string(mjcf_names::finger_prefix) + hand.joint(i).name).c_str());
      EXPECT_GE(j, 0) << hand.joint(i).name;
      qpos.push_back(m->jnt_qposadr[j]);
    }
  }
  ~Weightless() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  void close_to(double closure, double seconds) {
    d->ctrl[motor] = closure * hand.closed_tendon_length_rad();
    const int steps = static_cast<int>(seconds / m->opt.timestep);
    for (int k = 0; k < steps; ++k) mj_step(m, d);
  }
  std::vector<double> q() const {
    std::vector<double> out;
    for (const int a : qpos) out.push_back(d->qpos[a]);
    return out;
  }
  int joint_id(const std::string& name) const {
    return mj_name2id(m, mjOBJ_JOINT, (std::string(mjcf_names::finger_prefix) + name).c_str());
  }
};

TEST(SoftHand, DescriptionHasFiveFingersNineteenJointsAndTheUpstreamSynergy) {
  const SoftHandModel hand = SoftHandModel::from_file(hfpc::test::softhand_path());
  ASSERT_EQ(hand.fingers.size(), 5u);
  ASSERT_EQ(hand.num_joints(), 19);
  EXPECT_EQ(hand.fingers[0].joints.size(), 3u);  // the thumb
  for (std::size_t f = 1; f < 5; ++f) EXPECT_EQ(hand.fingers[f].joints.size(), 4u);
  // soft_hand.transmission.xacro: the thumb's abduction 1.3, the index's -0.2, every flexion 1, E = 1.
  EXPECT_DOUBLE_EQ(hand.joint(0).reduction, 1.3);
  EXPECT_DOUBLE_EQ(hand.joint(3).reduction, -0.2);
  double mass_kg = 0.0;
  for (int i = 0; i < hand.num_joints(); ++i) {
    mass_kg += hand.joint(i).mass_kg;
    EXPECT_DOUBLE_EQ(hand.joint(i).stiffness_Nm_per_rad, 1.0);
  }
  // soft_hand.inertia.xacro: 4 x (9 + 5 + 5 + 10) g + (9 + 5 + 10) g.
  EXPECT_NEAR(mass_kg, 0.140, 1e-12);
}

TEST(SoftHand, BadDescriptionIsRefusedNamingTheFile) {
  EXPECT_THROW(SoftHandModel::from_file("/nonexistent/softhand.xml"), std::runtime_error);
  const std::string bad = ::testing::TempDir() + "bad_softhand.xml";
  {
    std::ofstream out(bad);
    out << "<softhand><motor actuator_reduction=\"4.5\"/></softhand>\n";
  }
  try {
    SoftHandModel::from_file(bad);
    FAIL() << "accepted a motor without its limits";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tendon_torque_limit_Nm"), std::string::npos) << e.what();
  }
}

TEST(SoftHand, OpenHandKeepsThePayloadMassAndCentreOfMass) {
  // MuJoCo's own mass properties of everything past the sensor, with the fingers open, against the URDF hand
  // (report 4.3.1: 0.6848 kg, CoM (0.32, 0.28, 11.20) cm in {s}).
  SimulatedRobot robot(hand_config());
  robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, 0.05)));
  const mjModel* m = robot.mj_model();
  mjData* d = robot.mj_data();
  const int hand = mj_name2id(m, mjOBJ_BODY, mjcf_names::hand_body);
  const int site = mj_name2id(m, mjOBJ_SITE, mjcf_names::ft_site);
  EXPECT_NEAR(m->body_subtreemass[hand], 0.6848, 1e-9);
  const Vector3 com_b(d->subtree_com[3 * hand], d->subtree_com[3 * hand + 1], d->subtree_com[3 * hand + 2]);
  const Vector3 p_s(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_b_s(d->site_xmat + 9 * site);
  const Vector3 com_s = R_b_s.transpose() * (com_b - p_s);
  EXPECT_NEAR(com_s.x(), 0.0032, 1e-9);
  EXPECT_NEAR(com_s.y(), 0.0028, 1e-9);
  EXPECT_NEAR(com_s.z(), 0.112, 1e-9);
}

TEST(SoftHand, FreeClosureFollowsTheSynergyEInverseR) {
  Weightless w;
  w.close_to(0.5, 3.0);
  const double tau_syn_Nm = w.d->actuator_force[w.motor];
  const std::vector<double> q = w.q();
  // No contact, at rest: E q = R tau_syn joint by joint (none of them on a limit at half closure).
  for (int i = 0; i < w.hand.num_joints(); ++i) {
    const SoftHandJoint& j = w.hand.joint(i);
    EXPECT_NEAR(q[static_cast<std::size_t>(i)], j.reduction * tau_syn_Nm / j.stiffness_Nm_per_rad, 2e-3) << j.name;
  }
  // The servo holds the tendon at its reference, and the description's own solution agrees on the torque.
  EXPECT_NEAR(w.d->ten_length[w.tendon] / w.hand.closed_tendon_length_rad(), 0.5, 0.01);
  EXPECT_NEAR(tau_syn_Nm, w.hand.free_tendon_torque_Nm(0.5), 0.02 * tau_syn_Nm);
}

TEST(SoftHand, MotorTorqueAtRestIsRTransposeEqOverRTransposeR) {
  // tau_q = R tau_syn - E q = 0 at rest without contact: premultiplied by R', tau_syn = R'Eq / R'R, from MuJoCo's
  // joint angles alone, against MuJoCo's actuator force.
  Weightless w;
  w.close_to(0.35, 3.0);
  const std::vector<double> q = w.q();
  double RtEq = 0.0, RtR = 0.0;
  for (int i = 0; i < w.hand.num_joints(); ++i) {
    const SoftHandJoint& j = w.hand.joint(i);
    RtEq += j.reduction * j.stiffness_Nm_per_rad * q[static_cast<std::size_t>(i)];
    RtR += j.reduction * j.reduction;
  }
  EXPECT_NEAR(w.d->actuator_force[w.motor], RtEq / RtR, 0.005 * RtEq / RtR);
}

TEST(SoftHand, BlockingOneFingerLetsTheOthersCloseFurther) {
  // Adaptivity: the index stopped at 0.2 rad per joint (as by an object); at the same motor position the other
  // fingers take up the tendon it leaves and close beyond their free angles.
  Weightless free_hand;
  free_hand.close_to(0.5, 3.0);
  const std::vector<double> q_free = free_hand.q();

  Weightless blocked;
  for (const char* name : {"index_inner", "index_middle", "index_outer"})
    blocked.m->jnt_range[2 * blocked.joint_id(name) + 1] = 0.2;
  blocked.close_to(0.5, 3.0);
  const std::vector<double> q = blocked.q();
  for (int i = 0; i < blocked.hand.num_joints(); ++i) {
    const SoftHandJoint& j = blocked.hand.joint(i);
    const std::size_t k = static_cast<std::size_t>(i);
    if (j.kind != FingerJointKind::flexion) continue;
    if (j.name.rfind("index_", 0) == 0)
      EXPECT_NEAR(q[k], 0.2, 5e-3) << j.name;
    else
      EXPECT_GT(q[k], q_free[k] + 0.05) << j.name;
  }
  EXPECT_NEAR(blocked.d->ten_length[blocked.tendon] / blocked.hand.closed_tendon_length_rad(), 0.5, 0.01);
}

TEST(SoftHand, BlockedHandStallsAtTheCurrentLimit) {
  Weightless w;
  for (int i = 0; i < w.hand.num_joints(); ++i)
    if (w.hand.joint(i).kind == FingerJointKind::flexion)
      w.m->jnt_range[2 * w.joint_id(w.hand.joint(i).name) + 1] = 0.3;
  w.close_to(1.0, 2.0);
  EXPECT_NEAR(w.d->actuator_force[w.motor], w.hand.motor.tendon_torque_limit_Nm, 1e-9);
  EXPECT_LT(w.d->ten_length[w.tendon] / w.hand.closed_tendon_length_rad(), 0.5);
}

TEST(SoftHand, RobotInterfaceRateLimitsTheClosureAndReportsTheMotor) {
  SimulatedRobot robot(hand_config());
  ASSERT_TRUE(robot.has_softhand());
  robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, 0.25)));
  EXPECT_EQ(robot.measure().hand_closure, 0.0);
  RobotCommand cmd;
  cmd.hand_closure = 1.0;
  robot.command(cmd);
  const SoftHandModel hand = SoftHandModel::from_file(hfpc::test::softhand_path());
  const double period_s = robot.config().control_period_s;
  const int cycles = static_cast<int>(std::lround(0.3 / period_s));
  for (int k = 0; k < cycles; ++k) robot.step_cycle();
  // The command acts from the next cycle the robot runs: `cycles` cycles of ramp at 1 / closing time.
  EXPECT_NEAR(robot.hand_closure_reference(), cycles * period_s / hand.motor.closing_time_s, 1e-9);
  const RobotMeasurement msr = robot.measure();
  EXPECT_GT(msr.hand_closure, 0.1);
  EXPECT_LT(msr.hand_closure, robot.hand_closure_reference() + 0.02);
  EXPECT_GT(msr.hand_motor_torque_Nm, 0.0);
  const std::size_t before = hfpc::test::heap_allocation_count();
  for (int k = 0; k < 10; ++k) {
    robot.command(cmd);
    robot.step_cycle();
    (void)robot.measure();
  }
  EXPECT_EQ(hfpc::test::heap_allocation_count(), before);
}

}  // namespace
}  // namespace hfpc::sim::test
