// SPDX-License-Identifier: Apache-2.0
#pragma once
// Closed-loop rig of the control layer in the MuJoCo world (issue 4, "Tests, closed loop in the simulator"):
// sim::SimulatedRobot behind its FRI-like interface, the F/T reading compensated by sensing::WrenchCompensator
// with the URDF payload, the controllers fed q only (they estimate their own joint rates). The rigs run their
// cycles through app::run_control_loop, the loop that run, tare and calibration use.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/LU>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "app/arm_file.hpp"
#include "app/control_loop.hpp"
#include "control/approach_controller.hpp"
#include "control/filters.hpp"
#include "control/hybrid_controller.hpp"
#include "model/kinematics.hpp"
#include "model/zyz.hpp"
#include "sensing/compensation.hpp"
#include "sim/palm_down_ik.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "support/sim_loop.hpp"

namespace hfpc::control_sim {

inline constexpr double kDeg = std::numbers::pi / 180.0;
/// Runs robot under app::run_control_loop until its clock reaches t_end_s (or a test assertion has failed):
/// every cycle command_for(measurement) gives the command, then after(measurement) sees the cycle once the
/// command is sent, before the robot steps (a push applied there acts on this cycle's physics).
template <class CommandFor, class After>
app::LoopResult run_until(sim::SimulatedRobot& robot, double t_end_s, CommandFor& command_for, After& after) {
  auto reached_end = [&] { return robot.measure().time_s >= t_end_s; };
  auto command = [&](const app::CycleContext& cycle) -> std::optional<RobotCommand> {
    return command_for(cycle.measurement);
  };
  auto record = [&](const app::CycleContext& cycle, const RobotCommand&) { after(cycle.measurement); };
  return test::run_sim_loop(robot, reached_end, command, record);
}

/// Palm-down yaw of the working pose in sim::palm_down_rotation_ws (z_ee = -(cos yaw, sin yaw, 0), so ZYZ
/// psi = yaw + pi = 2.1416, the scenarios' heading): the orientation of every arm's working pose.
inline constexpr double kWorkingYaw_rad = -1.0;

/// Where a push on the elbow link (the arm file's frames.elbow_height) acts.
enum class ElbowPushPoint {
  com,           ///< the link's centre of mass
  frame_origin,  ///< the elbow frame's origin, the point whose height the null-space task holds
};

/// An arm the rigs run on: its arm file arms/<name>.yaml, the IK seed of its palm-down working poses and where the
/// elbow push acts.
struct ArmCase {
  std::string name;
  /// The seed of palm_down_q(); empty: the arm file's ik_seed_q_rad.
  std::optional<JointVector> working_seed_q_rad;
  ElbowPushPoint elbow_push_point = ElbowPushPoint::frame_origin;
};

/// The LWR4+ with the rigs' own seed, >= 0.66 rad from every joint limit, that converges to palm-down poses near
/// {ws} with kWorkingYaw_rad; its elbow pushed at link 4's CoM (0.09 m from the frame's origin), where the figures
/// of docs/control.md were measured.
inline ArmCase lwr_case() {
  return {"lwr4plus", (JointVector() << 0.53, 1.13, -0.25, -1.41, -1.57, 1.30, -0.60).finished(), ElbowPushPoint::com};
}
/// The Panda at 1 ms, seeded from its arm file. Its elbow is pushed at panda_link4's origin: the link's CoM lies
/// 0.12 m off it, and 20 N there along the CoM's self-motion accelerates the hand by |J_E B^-1 J_com' f| =
/// 1.2 m/s^2 (the LWR's: 0.19 m/s^2), 2.7 mm at the position stiffness; at the origin 0.07 m/s^2.
inline ArmCase panda_case() { return {"panda", std::nullopt, ElbowPushPoint::frame_origin}; }
/// GoogleTest's name of a case: the arm's.
inline std::string arm_case_name(const ::testing::TestParamInfo<ArmCase>& info) { return info.param.name; }
inline void PrintTo(const ArmCase& arm_case, std::ostream* os) { *os << arm_case.name; }

/// An arm file read by app::load_arm_file, once per process and arm, with the seed of its working poses.
struct TestArm {
  app::LoadedArm loaded;
  JointVector working_seed_q_rad;
  ElbowPushPoint elbow_push_point;
  const model::ArmDescription& arm() const { return loaded.arm; }
};
inline const TestArm& test_arm(const ArmCase& arm_case) {
  static std::map<std::string, TestArm> arms;
  auto it = arms.find(arm_case.name);
  if (it == arms.end()) {
    app::LoadedArm loaded = app::load_arm_file(std::string(HFPC_SOURCE_DIR) + "/arms/" + arm_case.name + ".yaml");
    const JointVector seed = arm_case.working_seed_q_rad.value_or(loaded.arm.ik_seed_q_rad);
    it = arms.emplace(arm_case.name, TestArm{std::move(loaded), seed, arm_case.elbow_push_point}).first;
  }
  return it->second;
}

/// The world of the arm file (app::apply_arm: URDF, plant inertials, frames, home pose, period, table, capsules);
/// sensor noise off unless asked for. The control-law tests press with the palm flat (the report's pose, ZYZ
/// theta = pi/2), where the LWR's link 5 reaches into the table: they run without the arm's collision capsules
/// (link_geometry false); the link-clearance tests turn them on (issue 17, docs/safety.md).
inline sim::WorldConfig world_config(const TestArm& arm, bool sensor_noise, bool link_geometry = false) {
  sim::WorldConfig config;
  app::apply_arm(arm.arm(), config);
  config.link_geometry = link_geometry;
  // The controllers' own closed-loop properties, on the perfect twin; scenario tests run them on the realistic
  // plant.
  config.plant.profile = sim::PlantProfile::ideal;
  if (!sensor_noise) {
    config.ft.force_noise_sigma_N.setZero();
    config.ft.torque_noise_sigma_Nm.setZero();
  }
  return config;
}

/// The hybrid controller's defaults with the arm file's frames, table and torque-rate limit (as a scenario's).
inline control::HybridControllerConfig hybrid_config(const TestArm& arm) {
  control::HybridControllerConfig config;
  config.sensor_frame = arm.arm().frames.sensor;
  config.palm_frame = arm.arm().frames.contact;
  config.link4_frame = arm.arm().frames.elbow_height;
  config.link5_frame = arm.arm().frames.elbow_attitude;
  config.p_ws_b_m = arm.arm().table_p_ws_b_m;
  config.max_torque_rate_Nm_per_s = arm.arm().torque_rate_limit_Nm_per_s;
  return config;
}
/// The approach controller's defaults with the arm file's palm, table and torque-rate limit.
inline control::ApproachControllerConfig approach_config(const TestArm& arm) {
  control::ApproachControllerConfig config;
  config.palm_frame = arm.arm().frames.contact;
  config.p_ws_b_m = arm.arm().table_p_ws_b_m;
  config.max_torque_rate_Nm_per_s = arm.arm().torque_rate_limit_Nm_per_s;
  return config;
}

/// The payload past S as the URDF describes it. No offset: after reset() the simulated sensor has none.
inline sensing::PayloadParameters urdf_payload(const model::RobotModel& model, const std::string& sensor_frame) {
  return sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id(sensor_frame)));
}

/// Palm-down q with E at p_ee_ws, kWorkingYaw_rad, from the arm's working seed; throws if the IK does not converge.
inline JointVector palm_down_q(const TestArm& arm, const sim::SimulatedRobot& robot, const Vector3& p_ee_ws) {
  const auto q = sim::palm_down_configuration(robot.believed_model(), robot.table_frame(), p_ee_ws, kWorkingYaw_rad,
                                              arm.working_seed_q_rad, arm.arm().frames.contact);
  if (!q) throw std::runtime_error("palm_down_q: no palm-down configuration at the requested point");
  return *q;
}

/// True pose of frame `name` in {ws} at the true joint angles (evaluation only).
inline Pose true_pose_ws(const sim::SimulatedRobot& robot, model::RobotData& data, const std::string& name) {
  const model::RobotModel& model = robot.believed_model();
  model::forward_kinematics(model, data, robot.ground_truth().q_rad);
  return robot.table_frame().pose_in_ws(model::frame_pose(model, data, model.frame_id(name)));
}

/// Rotation angle between two orientations.
inline double rotation_angle_rad(const Matrix3& R_a, const Matrix3& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

/// The sensing chain of one cycle: joint rates from q by the report's smoothing (6.1.2), then eqs. 20-24.
class SensingChain {
 public:
  SensingChain(const model::RobotModel& model, const model::ArmFrames& frames, double smoothing_time_constant_s)
      : compensator_(model, urdf_payload(model, frames.sensor),
                     {.sensor_frame = frames.sensor, .contact_frame = frames.contact}),
        rates_(smoothing_time_constant_s) {}
  void reset(const JointVector& q) { rates_.reset(q); }
  /// Contact wrench (environment on hand) at S in {s}.
  const Wrench& update(const RobotMeasurement& measurement, double dt_s) {
    rates_.update(measurement.q_msr_rad, dt_s);
    return compensator_.compensate(measurement.q_msr_rad, rates_.velocity(), rates_.acceleration(),
                                   measurement.ft_raw_s);
  }
  const sensing::WrenchCompensator& compensator() const { return compensator_; }

 private:
  sensing::WrenchCompensator compensator_;
  control::ExponentialRateEstimator<kNumJoints> rates_;
};

/// From the elbow link's CoM to the arm's push point, in {b} (MuJoCo's world axes are the base axes).
inline Vector3 com_to_push_point_b(const TestArm& arm, const sim::SimulatedRobot& robot, int link4_body) {
  if (arm.elbow_push_point == ElbowPushPoint::com) return Vector3::Zero();
  const mjData* d = robot.mj_data();
  Vector3 p_com_to_origin_b;
  for (int i = 0; i < 3; ++i) p_com_to_origin_b[i] = d->xpos[3 * link4_body + i] - d->xipos[3 * link4_body + i];
  return p_com_to_origin_b;
}

/// Push direction at the arm's push point of the elbow link (the arm file's frames.elbow_height, the LWR's link 4)
/// along the elbow's self-motion: the velocity of that point when the joints move along the kernel of the hand
/// Jacobian J_E (the motion that leaves the hand still). This push mostly drives the internal motion, but not only:
/// J_E B^-1 J_l4' f is not zero, so the hand has to be held by the controller.
inline Vector3 self_motion_push_direction_b(const TestArm& arm, const sim::SimulatedRobot& robot,
                                            model::RobotData& data, int link4_body) {
  const model::RobotModel& model = robot.believed_model();
  model::forward_kinematics(model, data, robot.ground_truth().q_rad);
  Jacobian J_ee, J_l4;
  model::frame_jacobian(model, data, model.frame_id(arm.arm().frames.contact), J_ee);
  model::frame_jacobian(model, data, model.frame_id(arm.arm().frames.elbow_height), J_l4);
  const mjData* d = robot.mj_data();
  Vector3 p_origin_to_com_b;  // MuJoCo's world axes are the base axes
  for (int i = 0; i < 3; ++i) p_origin_to_com_b[i] = d->xipos[3 * link4_body + i] - d->xpos[3 * link4_body + i];
  const Vector3 p_origin_to_point_b = p_origin_to_com_b + com_to_push_point_b(arm, robot, link4_body);
  const JointVector self_motion = Eigen::FullPivLU<Jacobian>(J_ee).kernel().col(0);
  const Vector3 v_origin = J_l4.topRows<3>() * self_motion;
  const Vector3 w = J_l4.bottomRows<3>() * self_motion;
  return (v_origin + w.cross(p_origin_to_point_b)).normalized();
}

/// force_N on the elbow link at the arm's push point along its self-motion, as MuJoCo's xfrc_applied takes it:
/// the force at the CoM and its moment about the CoM.
struct ElbowPush {
  ElbowPush(const TestArm& arm, const sim::SimulatedRobot& robot, model::RobotData& data, int link4_body,
            double force_N)
      : body(link4_body), force_b(force_N * self_motion_push_direction_b(arm, robot, data, link4_body)) {
    torque_b = com_to_push_point_b(arm, robot, link4_body).cross(force_b);
  }
  /// Pushes (on) or releases the link in d.
  void apply(mjData* d, bool on) const {
    for (int i = 0; i < 3; ++i) {
      d->xfrc_applied[6 * body + i] = on ? force_b[i] : 0.0;
      d->xfrc_applied[6 * body + 3 + i] = on ? torque_b[i] : 0.0;
    }
  }
  int body;
  Vector3 force_b;
  Vector3 torque_b;
};

}  // namespace hfpc::control_sim
