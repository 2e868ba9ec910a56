// SPDX-License-Identifier: Apache-2.0
// Link clearance (issue 17): the capsule-box distance against dense sampling, MuJoCo's ground truth against the
// model's capsules (two independent routes: MuJoCo's narrow phase with a margin, the supervisor's golden-section
// search), link contacts seen, the supervisor's check allocation-free, and link 4 driven towards the table (the
// internal-motion gains off, an elbow push) with the supervisor tripping before it touches.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "control/approach_controller.hpp"
#include "control/hybrid_controller.hpp"
#include "control_sim_rig.hpp"
#include "model/collision_geometry.hpp"
#include "model/zyz.hpp"
#include "sim/mjcf_builder.hpp"
#include "support/alloc_counter.hpp"
#include "task/contact_task.hpp"
#include "task/supervisor.hpp"

namespace hfpc::control_sim {
namespace {

const model::AlignedBox kTable_b{Vector3(-0.95, -0.6, 0.035), Vector3(-0.2, 0.6, 0.075)};  // the default world

/// These tests check the LWR4+'s capsules (tests/support/robot_files.hpp) and its wedge palm's closed form.
const TestArm& lwr() { return test_arm(lwr_case()); }

TEST(LinkClearance, SegmentBoxDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  const model::AlignedBox box{Vector3(-0.2, -0.1, -0.05), Vector3(0.1, 0.3, 0.0)};
  double worst_m = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    double sampled_m = 1e9;
    constexpr int kSamples = 20000;
    for (int i = 0; i <= kSamples; ++i) {
      const Vector3 p = a + (static_cast<double>(i) / kSamples) * (b - a);
      const Vector3 outside = (box.min_m - p).cwiseMax(p - box.max_m).cwiseMax(0.0);
      sampled_m = std::min(sampled_m, outside.norm());
    }
    const double searched_m = model::segment_box_distance_m(a, b, box);
    EXPECT_LE(searched_m, sampled_m + 1e-9);  // never above any sampled point
    worst_m = std::max(worst_m, sampled_m - searched_m);
  }
  EXPECT_LT(worst_m, 1e-4);  // sampling step <= 1.04 m / 20000
  // By hand: a horizontal segment 0.1 m over the top, and one beside the box.
  EXPECT_NEAR(model::segment_box_distance_m(Vector3(-0.5, 0.0, 0.1), Vector3(0.5, 0.0, 0.1), box), 0.1, 1e-9);
  EXPECT_NEAR(model::segment_box_distance_m(Vector3(0.4, 0.0, -0.02), Vector3(0.4, 0.2, -0.02), box), 0.3, 1e-9);
  EXPECT_NEAR(model::capsule_box_clearance_m(Vector3(0.0, 0.0, 0.1), Vector3(0.0, 0.0, 0.3), 0.07, box), 0.03, 1e-9);
}

/// Model clearance of capsule k to `box` at q (the supervisor's route).
double model_clearance_m(const model::RobotModel& model, model::RobotData& data, const JointVector& q, int k,
                         const model::AlignedBox& box) {
  const model::LinkCapsule& c = hfpc::test::lwr_link_capsules()[static_cast<std::size_t>(k)];
  model::forward_kinematics(model, data, q);
  const Pose T_b_link = model::frame_pose(model, data, model.frame_id(c.link));
  return model::capsule_box_clearance_m(T_b_link * c.a_link_m, T_b_link * c.b_link_m, c.radius_m, box);
}

TEST(LinkClearance, MujocoGroundTruthMatchesTheModelCapsules) {
  sim::SimulatedRobot robot(world_config(lwr(), false, true));
  const model::RobotModel& model = robot.believed_model();
  model::RobotData data(model);
  int compared = 0;
  // Palm heights at and below the table's top (distances only: nothing is stepped), so that the wrist side comes
  // within MuJoCo's 4 cm range and, at the lowest, into the table.
  for (const double height_m : {-0.045, -0.025, 0.0}) {
    for (const double x_m : {-0.15, 0.0, 0.15}) {
      const JointVector q = palm_down_q(lwr(), robot, Vector3(x_m, 0.0, height_m));
      robot.reset(q);
      const sim::GroundTruth truth = robot.ground_truth();
      for (int k = 0; k < model::kNumLinkCapsules; ++k) {
        if (!hfpc::test::lwr_link_capsules()[static_cast<std::size_t>(k)].measured()) continue;
        const double expected_m = model_clearance_m(model, data, q, k, kTable_b);
        const double truth_m = truth.link_clearance_m[static_cast<std::size_t>(k)];
        if (expected_m < sim::kLinkClearanceRange_m - 1e-3) {
          EXPECT_NEAR(truth_m, expected_m, 1e-5) << "capsule " << k << " at palm height " << height_m;
          ++compared;
        } else {
          EXPECT_GE(truth_m, sim::kLinkClearanceRange_m - 1e-3) << "capsule " << k;
        }
      }
      // A contact exactly where a measured link is in the table.
      EXPECT_EQ(truth.link_contact_count > 0, truth.min_link_clearance_m < 0.0) << "palm height " << height_m;
    }
  }
  EXPECT_GE(compared, 9);  // the wrist side is within range at every palm height
}

TEST(LinkClearance, ALinkInTheTableIsAContact) {
  sim::SimulatedRobot robot(world_config(lwr(), false, true));
  JointVector q = JointVector::Zero();
  q[1] = 2.0;  // the upright arm tipped over the table: link 4 ends 1.4 cm under the top
  robot.reset(q);
  const sim::GroundTruth truth = robot.ground_truth();
  model::RobotData data(robot.believed_model());
  EXPECT_GT(truth.link_contact_count, 0);
  EXPECT_LT(truth.min_link_clearance_m, 0.0);
  ASSERT_GE(truth.closest_link, 0);
  const double link4_m = model_clearance_m(robot.believed_model(), data, q, 3, kTable_b);
  EXPECT_LT(link4_m, 0.0);
  EXPECT_NEAR(truth.link_clearance_m[3], link4_m, 1e-4);
  // The contact pushes: the link is in the solver, not only detected.
  mj_step(robot.mj_model(), robot.mj_data());
  EXPECT_GT(robot.mj_data()->nefc, 0);
}

TEST(LinkClearance, WedgePalmLiftsTheWristSideAsTheClosedFormSays) {
  // The palm's frame E is S's turned by -0.25 rad about y_s (models/lwr4plus.urdf), so with the palm flat on a
  // surface the hand's axis at distance d behind E's foot (flange d = 0.17 m, a5 d = 0.248 m) is
  // 0.0475 cos(p) + d sin(p) above it: the closed form against the model's kinematics, and with the palm on the
  // believed table every checked part >= 3.3 cm clear (MuJoCo's distances agree).
  constexpr double kWedge_rad = 0.25;
  sim::SimulatedRobot robot(world_config(lwr(), false, true));
  const model::RobotModel& model = robot.believed_model();
  model::RobotData data(model);
  const auto q = sim::palm_down_configuration(model, robot.table_frame(), Vector3::Zero(), kWorkingYaw_rad,
                                              lwr().working_seed_q_rad);
  ASSERT_TRUE(q.has_value());
  model::forward_kinematics(model, data, *q);
  const Pose T_b_s = model::frame_pose(model, data, model.frame_id("ft_sensor"));
  const Pose T_b_ee = model::frame_pose(model, data, model.frame_id("palm"));
  const Matrix3 R_s_ee = T_b_s.linear().transpose() * T_b_ee.linear();
  EXPECT_LT((R_s_ee - Eigen::AngleAxisd(-kWedge_rad, Vector3::UnitY()).toRotationMatrix()).norm(), 1e-9);
  // The hand's tip points down: z_s has a -sin(p) vertical component while the palm normal x_ee points down.
  EXPECT_NEAR(T_b_ee.linear()(2, 0), -1.0, 1e-6);
  EXPECT_NEAR(T_b_s.linear()(2, 2), -std::sin(kWedge_rad), 1e-6);
  const double top_b = robot.table_frame().point_in_b(Vector3::Zero()).z();
  const double flange_z = model::frame_pose(model, data, model.frame_id("link_7")).translation().z() - top_b;
  const double a5_z = model::frame_pose(model, data, model.frame_id("link_6")).translation().z() - top_b;
  EXPECT_NEAR(flange_z, 0.0475 * std::cos(kWedge_rad) + 0.17 * std::sin(kWedge_rad), 1e-6);
  EXPECT_NEAR(a5_z, 0.0475 * std::cos(kWedge_rad) + 0.248 * std::sin(kWedge_rad), 1e-6);
  // The closed form with 2 mm of pad compression (3 N at 1500 N/m): link 5's a5 sphere (r 0.07) >= 3 cm above
  // the pressed surface.
  EXPECT_GE(-0.002 + 0.0475 * std::cos(kWedge_rad) + 0.248 * std::sin(kWedge_rad) - 0.07, 0.03);
  robot.reset(*q);
  const sim::GroundTruth truth = robot.ground_truth();
  for (int k = 0; k < model::kNumLinkCapsules; ++k) {
    if (!hfpc::test::lwr_link_capsules()[static_cast<std::size_t>(k)].measured()) continue;
    const double m = model_clearance_m(model, data, *q, k, kTable_b);
    EXPECT_GE(m, 0.033) << hfpc::test::lwr_link_capsules()[static_cast<std::size_t>(k)].name;
    EXPECT_NEAR(truth.link_clearance_m[static_cast<std::size_t>(k)], std::min(m, sim::kLinkClearanceRange_m), 1e-5);
  }
  EXPECT_EQ(truth.link_contact_count, 0);
}

struct ElbowPushRun {
  double start_clearance_m = 0.0;
  task::SupervisorVerdict fault;
  double t_fault = -1.0, t_contact = -1.0;
  double true_clearance_at_fault_m = 1.0;
  double min_true_clearance_m = 1.0;  ///< links 1-4, over the run
  int contacts_before_fault = 0;
  std::size_t check_allocations = 0;
};

/// The palm held by the hybrid controller, the internal-motion law off, link 4 pushed down along the self-motion.
/// react: on the supervisor's first fault stop pushing and hold the measured q (what a safe stop does first);
/// otherwise the push goes on.
ElbowPushRun push_elbow_down(bool react) {
  sim::SimulatedRobot robot(world_config(lwr(), false, true));
  const model::RobotModel& model = robot.believed_model();
  model::RobotData data(model);
  const JointVector q0 = palm_down_q(lwr(), robot, Vector3(0.0, 0.0, 0.05));
  robot.reset(q0);
  control::HybridControllerConfig config = hybrid_config(lwr());
  config.force_controlled = {false, false, false, false, false, false};
  config.gains.internal_motion.k_p_z = 0.0;    // the internal-motion stiffnesses off; its damping (the
  config.gains.internal_motion.k_p_att = 0.0;  // scenarios' k_d = 10) stays, so the elbow drifts, not falls
  config.gains.internal_motion.k_d = 10.0;
  control::HybridController controller;
  controller.configure(model, config);
  control::ApproachController hold;
  hold.configure(model, approach_config(lwr()));
  SensingChain sensing(model, lwr().arm().frames, config.velocity_smoothing_time_constant_s);
  sensing.reset(q0);
  const double dt = robot.config().control_period_s;
  const RobotMeasurement m0 = robot.measure();
  EXPECT_TRUE(controller.activate(m0, sensing.update(m0, dt)).ok);
  task::SupervisorConfig sup_config;
  sup_config.ft_stale_s = 0.0;  // noise-free sensor
  sup_config.link_capsules = hfpc::test::lwr_link_capsules();
  task::Supervisor supervisor;
  supervisor.configure(model, sup_config);
  task::TaskStatus status;
  status.pressing_force_ref_N = std::numeric_limits<double>::quiet_NaN();

  const int link4_body = mj_name2id(robot.mj_model(), mjOBJ_BODY, "link_4");
  mjData* d = robot.mj_data();
  ElbowPushRun r;
  r.start_clearance_m = robot.ground_truth().link_clearance_m[3];
  bool holding = false;
  // Each cycle through app::run_control_loop (ends at 6 s, or on the first link contact: no command then).
  auto cycle = [&](const RobotMeasurement& m) -> std::optional<RobotCommand> {
    if (r.t_contact >= 0.0) return std::nullopt;
    Vector3 push_b = self_motion_push_direction_b(lwr(), robot, data, link4_body);
    if (push_b.z() > 0.0) push_b = -push_b;  // down
    for (int i = 0; i < 3; ++i) d->xfrc_applied[6 * link4_body + i] = holding ? 0.0 : 20.0 * push_b[i];
    const Wrench& w_s = sensing.update(m, dt);
    const RobotCommand& command = holding ? hold.update(m.time_s, dt, m) : controller.update(m.time_s, dt, m, w_s);
    const test::AllocationScope allocations;
    const task::SupervisorVerdict verdict = supervisor.check(m.time_s, dt, m, status, command);
    r.check_allocations += allocations.count();
    const sim::GroundTruth truth = robot.ground_truth();
    for (int k = 0; k < 4; ++k) r.min_true_clearance_m = std::min(r.min_true_clearance_m, truth.link_clearance_m[k]);
    if (r.t_fault < 0.0) {
      r.contacts_before_fault += truth.link_contact_count;
      if (!verdict.ok()) {
        r.fault = verdict;
        r.t_fault = m.time_s;
        r.true_clearance_at_fault_m = truth.min_link_clearance_m;
        if (react) {
          holding = true;
          EXPECT_TRUE(hold.activate(m, command.tau_add_Nm).ok);
        }
      }
    }
    if (truth.link_contact_count > 0 && r.t_contact < 0.0) r.t_contact = m.time_s;
    return holding ? hold.update(m.time_s, dt, m) : command;
  };
  auto no_record = [](const RobotMeasurement&) {};
  run_until(robot, 6.0, cycle, no_record);
  std::printf(
      "elbow push, %s: link 4 %.1f mm clear at the start; supervisor '%s' at t = %.3f s (its %.1f mm, "
      "true %.1f mm); links 1-4 min %.1f mm; link contact at t = %.3f s\n",
      react ? "stop on the fault" : "no reaction", 1e3 * r.start_clearance_m, r.fault.reason, r.t_fault,
      1e3 * r.fault.value, 1e3 * r.true_clearance_at_fault_m, 1e3 * r.min_true_clearance_m, r.t_contact);
  return r;
}

TEST(LinkClearance, SupervisorStopsLinkFourBeforeItTouchesTheTable) {
  const ElbowPushRun pushed = push_elbow_down(false);
  // Without a reaction the push reaches the table: the test can see a contact.
  ASSERT_GT(pushed.t_contact, 0.0) << "the push never reached the table: the test shows nothing";
  ASSERT_GT(pushed.t_fault, 0.0) << "the supervisor never tripped";
  EXPECT_GT(pushed.t_contact, pushed.t_fault + 0.05);

  const ElbowPushRun stopped = push_elbow_down(true);
  EXPECT_GE(stopped.start_clearance_m, sim::kLinkClearanceRange_m);  // link 4 beyond the 4 cm range at the start
  ASSERT_GT(stopped.t_fault, 0.0);
  EXPECT_EQ(stopped.fault.code, task::FaultCode::link_clearance);
  EXPECT_NE(std::string(stopped.fault.reason).find("link_"), std::string::npos) << stopped.fault.reason;
  EXPECT_LT(stopped.fault.value, task::SupervisorConfig{}.link_clearance_min_m);
  EXPECT_EQ(stopped.contacts_before_fault, 0);
  EXPECT_LT(stopped.t_contact, 0.0) << "a link touched the table after the stop";
  EXPECT_GT(stopped.min_true_clearance_m, 0.005);
  EXPECT_EQ(stopped.check_allocations, 0u);
}

}  // namespace
}  // namespace hfpc::control_sim
