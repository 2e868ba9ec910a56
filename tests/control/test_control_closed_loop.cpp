// SPDX-License-Identifier: Apache-2.0
// Closed-loop tests on the test-side rigid-body plant (tests/control/plant.hpp): controller at 3 ms with a
// zero-order hold, plant at 1 kHz. Deterministic (fixed noise seed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "control/approach_controller.hpp"
#include "control/filters.hpp"
#include "control/hybrid_controller.hpp"
#include "model/zyz.hpp"
#include "plant.hpp"

namespace hfpc::control {
namespace {

using test::lwr_model;
constexpr double kDeg = std::numbers::pi / 180.0;

/// Optional CSV traces for the figures of docs/control.md: set HFPC_CONTROL_TRACE_DIR to a directory.
std::ofstream open_trace(const std::string& name) {
  const char* dir = std::getenv("HFPC_CONTROL_TRACE_DIR");
  return dir ? std::ofstream(std::string(dir) + "/" + name) : std::ofstream();
}

double angle_error_rad(const Vector6& a, const Vector6& b) {
  // Rotation angle between the two ZYZ attitudes.
  const Matrix3 R = model::zyz_to_rotation(a.tail<3>()).transpose() * model::zyz_to_rotation(b.tail<3>());
  return Eigen::AngleAxisd(R).angle();
}

HybridControllerConfig position_only_config() {
  HybridControllerConfig config;
  config.force_controlled = {false, false, false, false, false, false};
  return config;
}

TEST(HybridClosedLoop, FreeSpaceRegulationFiveCentimetresTenDegrees) {
  test::Plant plant(lwr_model(), test::nominal_q());
  HybridController controller;
  controller.configure(lwr_model(), position_only_config());
  ASSERT_TRUE(controller.activate(plant.measurement()).ok);
  const Vector6 x0 = controller.status().x_ws.isZero() ? Vector6::Zero() : controller.status().x_ws;
  controller.update(0.0, 0.003, plant.measurement(), Wrench::Zero());
  const Vector6 x_start = controller.status().x_ws;
  (void)x0;
  Vector6 goal = x_start;
  goal.head<3>() += Vector3(0.03, -0.03, 0.02 * std::sqrt(2.0) + 0.0);  // 5 cm
  goal(3) += 10.0 * kDeg;
  ASSERT_NEAR((goal - x_start).head<3>().norm(), 0.05, 1e-3);
  controller.set_pose_target(0.0, goal, 2.0);
  double max_tracking_m = 0.0;
  std::ofstream trace = open_trace("free_space.csv");
  test::run_closed_loop(
      plant, 3.5,
      [&](double t, double dt) { return controller.update(t, dt, plant.measurement(), Wrench::Zero()).tau_add_Nm; },
      [&](int) {
        const HybridStatus& s = controller.status();
        max_tracking_m = std::max(max_tracking_m, (s.x_ref_ws - s.x_ws).head<3>().norm());
        if (trace.is_open()) {
          trace << plant.time_s() << ' ' << 1e3 * (s.x_ref_ws - s.x_ws).head<3>().norm() << ' '
                << 1e3 * (s.x_ref_ws - x_start).head<3>().norm() << ' ' << (s.x_ws(3) - x_start(3)) / kDeg << '\n';
        }
      });
  controller.update(plant.time_s(), 0.003, plant.measurement(), Wrench::Zero());
  const HybridStatus& s = controller.status();
  EXPECT_EQ(s.reason, ControlReason::ok);
  const Vector3 r_final = plant.table().point_in_ws(plant.T_b_ee().translation());
  EXPECT_LT((r_final - goal.head<3>()).norm(), 0.5e-3);
  EXPECT_LT(angle_error_rad(s.x_ws, goal), 0.2 * kDeg);
  EXPECT_LT(max_tracking_m, 2e-3);
  std::printf("free space: final %.4f mm, %.4f deg, max tracking %.3f mm\n", 1e3 * (r_final - goal.head<3>()).norm(),
              angle_error_rad(s.x_ws, goal) / kDeg, 1e3 * max_tracking_m);
}

TEST(HybridClosedLoop, ElbowDisturbanceStaysInTheNullSpace) {
  test::Plant plant(lwr_model(), test::nominal_q());
  HybridController controller;
  HybridControllerConfig config = position_only_config();
  controller.configure(lwr_model(), config);
  ASSERT_TRUE(controller.activate(plant.measurement()).ok);
  const Vector3 p_ee0 = plant.T_b_ee().translation();
  model::RobotData data(lwr_model());
  const model::FrameId link4 = lwr_model().frame_id("link_4");
  auto controller_step = [&](double t, double dt) {
    return controller.update(t, dt, plant.measurement(), Wrench::Zero()).tau_add_Nm;
  };
  // Push the elbow sideways with 15 N for 0.5 s (joint torque J_l4' f), then release.
  model::forward_kinematics(lwr_model(), data, plant.q());
  Jacobian J_l4;
  model::frame_jacobian(lwr_model(), data, link4, J_l4);
  const JointVector push = J_l4.topRows<3>().transpose() * Vector3(0.0, 15.0, 0.0);
  double max_hand_m = 0.0, max_l4_dz = 0.0;
  controller.update(0.0, 0.003, plant.measurement(), Wrench::Zero());
  const double phi_l5_0 = controller.status().x_im(5);
  test::run_closed_loop(
      plant, 0.5, controller_step,
      [&](int) { max_hand_m = std::max(max_hand_m, (plant.T_b_ee().translation() - p_ee0).norm()); }, push);
  const Vector6 x_im_pushed = controller.status().x_im;
  test::run_closed_loop(plant, 4.0, controller_step,
                        [&](int) { max_hand_m = std::max(max_hand_m, (plant.T_b_ee().translation() - p_ee0).norm()); });
  const HybridStatus& s = controller.status();
  max_l4_dz = std::abs(s.x_im(2) - s.z_l4_des_m);
  const double phi_pushed = model::wrap_angle(x_im_pushed(5) - phi_l5_0);
  const double phi_final = model::wrap_angle(s.x_im(5) - phi_l5_0);
  std::printf("null space: max hand %.3f mm, l4 dz pushed %.2f final %.3f mm, l5 dphi pushed %.3f final %.4f deg\n",
              1e3 * max_hand_m, 1e3 * (x_im_pushed(2) - s.z_l4_des_m), 1e3 * max_l4_dz, phi_pushed / kDeg,
              phi_final / kDeg);
  EXPECT_LT(max_hand_m, 1e-3);
  // Link 4 and link 5 were moved, then came back.
  EXPECT_GT(std::abs(x_im_pushed(2) - s.z_l4_des_m), 3.0 * max_l4_dz);
  EXPECT_LT(max_l4_dz, 0.5e-3);
  EXPECT_GT(std::abs(phi_pushed), 3.0 * std::abs(phi_final));
  EXPECT_LT(std::abs(phi_final), 0.1 * kDeg);
}

/// 15 N sideways on link 4 for 0.5 s, then 4 s free, position-only, with each null-space task.
struct ElbowPush {
  double max_hand_m = 0.0;         ///< the palm's largest distance from its start
  double max_elbow_m = 0.0;        ///< link 4's largest distance from its start
  double final_elbow_m = 0.0;      ///< ... at the end
  double final_posture_rad = 0.0;  ///< max |q - q at activation| at the end
};

ElbowPush push_the_elbow(NullSpaceTask kind) {
  test::Plant plant(lwr_model(), test::nominal_q());
  HybridController controller;
  HybridControllerConfig config = position_only_config();
  config.null_space = kind;
  controller.configure(lwr_model(), config);
  EXPECT_TRUE(controller.activate(plant.measurement()).ok);
  const JointVector q_ref = plant.q();
  model::RobotData data(lwr_model());
  const model::FrameId link4 = lwr_model().frame_id("link_4");
  model::forward_kinematics(lwr_model(), data, plant.q());
  const Vector3 p_ee0 = plant.T_b_ee().translation(), p_l40 = model::frame_pose(lwr_model(), data, link4).translation();
  Jacobian J_l4;
  model::frame_jacobian(lwr_model(), data, link4, J_l4);
  const JointVector push = J_l4.topRows<3>().transpose() * Vector3(0.0, 15.0, 0.0);
  ElbowPush r;
  auto controller_step = [&](double t, double dt) {
    return controller.update(t, dt, plant.measurement(), Wrench::Zero()).tau_add_Nm;
  };
  auto watch = [&](int) {
    r.max_hand_m = std::max(r.max_hand_m, (plant.T_b_ee().translation() - p_ee0).norm());
    model::forward_kinematics(lwr_model(), data, plant.q());
    r.final_elbow_m = (model::frame_pose(lwr_model(), data, link4).translation() - p_l40).norm();
    r.max_elbow_m = std::max(r.max_elbow_m, r.final_elbow_m);
  };
  test::run_closed_loop(plant, 0.5, controller_step, watch, push);
  test::run_closed_loop(plant, 4.0, controller_step, watch);
  r.final_posture_rad = (plant.q() - q_ref).cwiseAbs().maxCoeff();
  std::printf("elbow push, %s: max hand %.3f mm, elbow max %.2f mm, final %.4f mm, posture error %.2e rad\n",
              to_string(kind), 1e3 * r.max_hand_m, 1e3 * r.max_elbow_m, 1e3 * r.final_elbow_m, r.final_posture_rad);
  return r;
}

TEST(HybridClosedLoop, ElbowPushLeavesTheHandWithEitherNullSpaceTask) {
  for (const NullSpaceTask kind : {NullSpaceTask::elbow_height_roll, NullSpaceTask::joint_posture}) {
    const ElbowPush r = push_the_elbow(kind);
    EXPECT_LT(r.max_hand_m, 1e-3) << to_string(kind);
    EXPECT_GT(r.max_elbow_m, 3.0 * r.max_hand_m) << to_string(kind);  // the elbow did move
    EXPECT_LT(r.final_elbow_m, 0.1 * r.max_elbow_m) << to_string(kind);
  }
}

TEST(HybridClosedLoop, JointPostureReturnsToThePostureAtActivation) {
  const ElbowPush r = push_the_elbow(NullSpaceTask::joint_posture);
  EXPECT_LT(r.final_posture_rad, 1e-3);
}

struct ForceRun {
  double steady_error_max_N = 0.0;
  double steady_error_rms_N = 0.0;
  bool contact_lost = false;
  Vector6 start_x_ws = Vector6::Zero();
  Vector6 final_x_ws = Vector6::Zero();
};

ForceRun press_table(double noise_sigma_N, const HybridGains& gains,
                     const DofMask& selection = {false, false, true, false, false, false},
                     const JointVector& tau_disturbance = JointVector::Zero(), bool integral = false) {
  test::Plant plant(lwr_model(), test::nominal_q());
  const double z_ee0_ws = plant.table().point_in_ws(plant.T_b_ee().translation()).z();
  plant.pad.enabled = true;
  plant.pad.surface_z_ws_m = z_ee0_ws - 0.01;
  plant.pad.stiffness_N_per_m = 1500.0;
  plant.pad.damping_Ns_per_m = 2.0 * 0.3 * std::sqrt(1500.0 * 0.2);
  HybridControllerConfig config;
  config.gains = gains;
  config.force_controlled = selection;
  HybridController controller;
  controller.configure(lwr_model(), config);
  EXPECT_TRUE(controller.activate(plant.measurement()).ok);
  // The report's sequence: ~1 N until contact, then the set point.
  controller.set_pressing_force(0.0, 1.0, 0.5);
  controller.update(0.0, 0.003, plant.measurement(), Wrench::Zero());
  const Vector6 start_x_ws = controller.status().x_ws;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, noise_sigma_N);
  ButterworthLowPass2<6> sensor(8.0, 1000.0);
  sensor.reset(Wrench::Zero());
  bool in_contact = false, set_point_sent = false;
  ForceRun run;
  std::ofstream trace = open_trace(selection[0]          ? "force_press_xyz.csv"
                                   : noise_sigma_N > 0.0 ? "force_press_noise.csv"
                                                         : "force_press.csv");
  double sum_sq = 0.0;
  int samples = 0;
  test::run_closed_loop(
      plant, 7.0,
      [&](double t, double dt) {
        if (in_contact && !set_point_sent) {
          controller.set_pressing_force(t, 3.0, 1.0);
          controller.set_force_integral(integral);
          set_point_sent = true;
        }
        return controller.update(t, dt, plant.measurement(), sensor.output()).tau_add_Nm;
      },
      [&](int k) {
        Wrench raw = plant.contact_wrench_s();
        if (noise_sigma_N > 0.0) {
          // Noise on the controlled force (vertical, F_z of {ws}), mapped into {s}.
          raw.head<3>() += noise(rng) * (plant.T_b_s().linear().transpose() * Vector3::UnitZ());
        }
        sensor.update(raw);
        if (plant.contact_force_z_N() > 0.0) in_contact = true;
        const double t = (k + 1) * 1e-3;
        if (trace.is_open()) {
          const HybridStatus& st = controller.status();
          trace << t << ' ' << plant.contact_force_z_N() << ' ' << -st.force_ws(2) << ' ' << -st.force_ref_ws(2) << ' '
                << st.x_ws(2) << '\n';
        }
        if (in_contact && plant.contact_force_z_N() <= 0.0) run.contact_lost = true;
        if (t > 5.0) {
          const double error = 3.0 - plant.contact_force_z_N();
          run.steady_error_max_N = std::max(run.steady_error_max_N, std::abs(error));
          sum_sq += error * error;
          ++samples;
        }
      },
      tau_disturbance);
  run.steady_error_rms_N = std::sqrt(sum_sq / std::max(samples, 1));
  run.final_x_ws = controller.status().x_ws;
  run.start_x_ws = start_x_ws;
  EXPECT_TRUE(in_contact);
  return run;
}

TEST(HybridClosedLoop, PressesAtThreeNewtonWithoutNoise) {
  const ForceRun run = press_table(0.0, HybridGains{});
  std::printf("force, no noise: max |error| %.4f N after 5 s, contact lost %d\n", run.steady_error_max_N,
              run.contact_lost);
  EXPECT_LT(run.steady_error_max_N, 0.05);
  EXPECT_FALSE(run.contact_lost);
}

TEST(HybridClosedLoop, IntegralActionRemovesTheBiasOfAnUnmodelledJointTorque) {
  // A 0.5 N vertical force at the palm the controller does not know of (load-data error, residual friction), as
  // joint torques J_E,lin' f: without the integral it leaves a steady bias f / (Lambda_z K_f), halved by doubling
  // K_f; with it, none.
  model::RobotData data(lwr_model());
  model::forward_kinematics(lwr_model(), data, test::nominal_q());
  Jacobian J_ee;
  model::frame_jacobian(lwr_model(), data, lwr_model().frame_id("palm"), J_ee);
  const JointVector tau_d = J_ee.topRows<3>().transpose() * Vector3(0.0, 0.0, -0.5);
  HybridGains eq8 = HybridGains{};
  eq8.force_integral_gain.setZero();
  HybridGains eq8_stiff = eq8;
  eq8_stiff.force_gain *= 2.0;
  const ForceRun without = press_table(0.0, eq8, {false, false, true, false, false, false}, tau_d, false);
  const ForceRun without_stiff = press_table(0.0, eq8_stiff, {false, false, true, false, false, false}, tau_d, false);
  const ForceRun with = press_table(0.0, HybridGains{}, {false, false, true, false, false, false}, tau_d, true);
  std::printf("0.5 N at the palm: bias %.4f N (K_f 1), %.4f N (K_f 2), %.4f N with K_i 3\n", without.steady_error_max_N,
              without_stiff.steady_error_max_N, with.steady_error_max_N);
  EXPECT_GT(without.steady_error_max_N, 0.1);
  EXPECT_NEAR(without_stiff.steady_error_max_N / without.steady_error_max_N, 0.5, 0.05);
  EXPECT_LT(with.steady_error_max_N, 0.01);
  EXPECT_FALSE(with.contact_lost);
}

TEST(HybridClosedLoop, AnyForceSelectionWorks) {
  // x, y and z force-controlled (zero lateral force set point): z presses at 3 N, x and y only damped.
  const ForceRun run = press_table(0.0, HybridGains{}, {true, true, true, false, false, false});
  const double lateral_drift_m = (run.final_x_ws - run.start_x_ws).head<2>().norm();
  std::printf("force on x, y, z: max |error z| %.4f N, lateral drift %.4f mm\n", run.steady_error_max_N,
              1e3 * lateral_drift_m);
  EXPECT_LT(run.steady_error_max_N, 0.05);
  EXPECT_FALSE(run.contact_lost);
  EXPECT_LT(lateral_drift_m, 1e-3);
}

TEST(HybridClosedLoop, PressesAtThreeNewtonWithSensorNoise) {
  const ForceRun run = press_table(0.05, HybridGains{});
  std::printf("force, noise 0.05 N + 8 Hz: rms error %.4f N, max error %.4f N, contact lost %d\n",
              run.steady_error_rms_N, run.steady_error_max_N, run.contact_lost);
  EXPECT_LT(run.steady_error_rms_N, 0.15);
  EXPECT_FALSE(run.contact_lost);
}

double max_torque_step_after_stiffness_change(double gain_time_constant_s) {
  test::Plant plant(lwr_model(), test::nominal_q());
  HybridControllerConfig config = position_only_config();
  config.gain_time_constant_s = gain_time_constant_s;
  config.max_torque_rate_Nm_per_s = 1e6;  // let the torque jump show
  HybridController controller;
  controller.configure(lwr_model(), config);
  EXPECT_TRUE(controller.activate(plant.measurement()).ok);
  JointVector disturbance = JointVector::Zero();
  disturbance(0) = 2.0;
  JointVector tau_prev = JointVector::Zero();
  double max_step_Nm = 0.0;
  bool measuring = false;
  auto step = [&](double t, double dt) {
    const JointVector tau = controller.update(t, dt, plant.measurement(), Wrench::Zero()).tau_add_Nm;
    if (measuring) max_step_Nm = std::max(max_step_Nm, (tau - tau_prev).cwiseAbs().maxCoeff());
    tau_prev = tau;
    return tau;
  };
  test::run_closed_loop(
      plant, 2.0, step, [](int) {}, disturbance);
  HybridGains stiffer;
  stiffer.stiffness *= 3.0;
  controller.set_gains(stiffer);
  measuring = true;
  test::run_closed_loop(
      plant, 0.5, step, [](int) {}, disturbance);
  return max_step_Nm;
}

TEST(HybridClosedLoop, GainFilterRemovesTheTorqueJump) {
  const double unfiltered = max_torque_step_after_stiffness_change(0.0);
  const double filtered = max_torque_step_after_stiffness_change(0.05);
  std::printf("stiffness x3: max torque step %.4f Nm unfiltered, %.4f Nm filtered\n", unfiltered, filtered);
  EXPECT_GT(unfiltered, 3.0 * filtered);
}

TEST(HybridClosedLoop, GainAndSelectionChangesAreBumpless) {
  test::Plant plant(lwr_model(), test::nominal_q());
  const double z_ee0_ws = plant.table().point_in_ws(plant.T_b_ee().translation()).z();
  plant.pad.enabled = true;
  plant.pad.surface_z_ws_m = z_ee0_ws - 0.005;
  HybridController controller;
  controller.configure(lwr_model(), HybridControllerConfig{});
  ASSERT_TRUE(controller.activate(plant.measurement()).ok);
  controller.set_pressing_force(0.0, 3.0, 1.0);
  // A constant joint disturbance keeps a position error alive so that a stiffness change matters.
  JointVector disturbance = JointVector::Zero();
  disturbance(0) = 2.0;
  JointVector tau_prev = JointVector::Zero();
  double max_step_Nm = 0.0;
  bool measuring = false;
  auto step = [&](double t, double dt) {
    const JointVector tau = controller.update(t, dt, plant.measurement(), plant.contact_wrench_s()).tau_add_Nm;
    if (measuring) max_step_Nm = std::max(max_step_Nm, (tau - tau_prev).cwiseAbs().maxCoeff());
    tau_prev = tau;
    return tau;
  };
  test::run_closed_loop(
      plant, 3.0, step, [](int) {}, disturbance);
  double before_step_Nm = 0.0;
  measuring = true;
  test::run_closed_loop(
      plant, 0.3, step, [](int) {}, disturbance);
  before_step_Nm = max_step_Nm;
  max_step_Nm = 0.0;
  HybridGains stiffer;
  stiffer.stiffness *= 3.0;
  stiffer.damping *= 1.7;
  controller.set_gains(stiffer);
  test::run_closed_loop(
      plant, 1.0, step, [](int) {}, disturbance);
  const double gain_step_Nm = max_step_Nm;
  max_step_Nm = 0.0;
  // z from force to position control while pressing, then back.
  controller.set_force_selection({false, false, false, false, false, false});
  test::run_closed_loop(
      plant, 1.0, step, [](int) {}, disturbance);
  const double to_position_step_Nm = max_step_Nm;
  const double force_after_switch_N = plant.contact_force_z_N();
  max_step_Nm = 0.0;
  controller.set_force_selection({false, false, true, false, false, false});
  test::run_closed_loop(
      plant, 1.0, step, [](int) {}, disturbance);
  const double to_force_step_Nm = max_step_Nm;
  std::printf("bumpless: steady %.4f, gain change %.4f, z to position %.4f, z to force %.4f Nm/cycle; F %.3f N\n",
              before_step_Nm, gain_step_Nm, to_position_step_Nm, to_force_step_Nm, force_after_switch_N);
  EXPECT_LT(gain_step_Nm, 0.3);
  EXPECT_LT(to_position_step_Nm, 0.3);
  EXPECT_LT(to_force_step_Nm, 0.3);
  EXPECT_GT(force_after_switch_N, 1.0);  // still in contact after the switch
  EXPECT_EQ(controller.status().reason, ControlReason::ok);
}

// The -F term of eq. 8 in the position laws: with the contact wrench already cancelled by the inner loop (w_S in
// eq. 18), the term only turns a lateral contact force into a position error F/K. Measured here, it decides the
// default (off, as in the authors' final code).
double lateral_displacement_m(bool force_feedback_on) {
  test::Plant plant(lwr_model(), test::nominal_q());
  HybridControllerConfig config = position_only_config();
  config.position_force_feedback = {force_feedback_on, force_feedback_on, false, false, false, false};
  HybridController controller;
  controller.configure(lwr_model(), config);
  EXPECT_TRUE(controller.activate(plant.measurement()).ok);
  const Vector3 p0 = plant.T_b_ee().translation();
  plant.external_force_b = Vector3(3.0, 0.0, 0.0);  // the environment pushes the hand along +x (ws = b axes)
  plant.refresh_contact();
  test::run_closed_loop(
      plant, 2.0,
      [&](double t, double dt) {
        return controller.update(t, dt, plant.measurement(), plant.contact_wrench_s()).tau_add_Nm;
      },
      [](int) {});
  return plant.T_b_ee().translation().x() - p0.x();
}

TEST(HybridClosedLoop, PositionForceFeedbackTurnsContactForceIntoPositionError) {
  const double off_m = lateral_displacement_m(false);
  const double on_m = lateral_displacement_m(true);
  const double K = HybridGains{}.stiffness(0);
  std::printf("-F feedback: lateral 3 N gives %.4f mm (off), %.4f mm (on; F/K = %.4f mm)\n", 1e3 * off_m, 1e3 * on_m,
              1e3 * 3.0 / K);
  EXPECT_LT(std::abs(off_m), 0.05e-3);
  EXPECT_NEAR(on_m, 3.0 / K, 0.05 * 3.0 / K);
}

TEST(ApproachClosedLoop, ReachesAGoalFortyCentimetresAwayInThreeSeconds) {
  test::Plant plant(lwr_model(), test::nominal_q());
  ApproachController controller;
  controller.configure(lwr_model(), ApproachControllerConfig{});
  ASSERT_TRUE(controller.activate(plant.measurement()).ok);
  const Vector3 p_goal = test::nominal_palm_b() + Vector3(0.2, 0.3, 0.18);
  ASSERT_NEAR((p_goal - test::nominal_palm_b()).norm(), 0.4, 0.01);
  const Pose goal = test::palm_down_pose_b(p_goal, test::kNominalFlangeHeadingRad + 0.3);
  const Outcome planned = controller.plan_to(0.0, goal, 2.5);
  ASSERT_TRUE(planned.ok) << planned.message;
  const model::JointLimits& limits = lwr_model().limits();
  double min_margin_rad = 10.0;
  test::run_closed_loop(
      plant, 3.0, [&](double t, double dt) { return controller.update(t, dt, plant.measurement()).tau_add_Nm; },
      [&](int) {
        min_margin_rad = std::min(min_margin_rad, (limits.position_max_rad - plant.q()).minCoeff());
        min_margin_rad = std::min(min_margin_rad, (plant.q() - limits.position_min_rad).minCoeff());
      });
  const Pose T = plant.T_b_ee();
  const double position_error = (T.translation() - p_goal).norm();
  const double angle_error = Eigen::AngleAxisd(T.linear().transpose() * goal.linear()).angle();
  std::printf("approach: %.4f mm, %.4f deg, min joint-limit margin %.3f rad\n", 1e3 * position_error,
              angle_error / kDeg, min_margin_rad);
  EXPECT_LT(position_error, 1e-3);
  EXPECT_LT(angle_error, 0.5 * kDeg);
  EXPECT_GT(min_margin_rad, 0.0);
}

TEST(ApproachClosedLoop, UnreachableGoalIsRefusedBeforeMoving) {
  test::Plant plant(lwr_model(), test::nominal_q());
  ApproachController controller;
  controller.configure(lwr_model(), ApproachControllerConfig{});
  ASSERT_TRUE(controller.activate(plant.measurement()).ok);
  const Outcome planned =
      controller.plan_to(0.0, test::palm_down_pose_b(Vector3(-1.6, 0.0, 0.2), std::numbers::pi), 3.0);
  EXPECT_FALSE(planned.ok);
  EXPECT_EQ(planned.reason, ControlReason::ik_failed);
  EXPECT_FALSE(planned.message.empty());
  EXPECT_LT((controller.goal_rad() - test::nominal_q()).norm(), 1e-12);
  const Vector3 p0 = plant.T_b_ee().translation();
  test::run_closed_loop(
      plant, 0.5, [&](double t, double dt) { return controller.update(t, dt, plant.measurement()).tau_add_Nm; },
      [](int) {});
  EXPECT_LT((plant.T_b_ee().translation() - p0).norm(), 1e-4);
}

}  // namespace
}  // namespace hfpc::control
