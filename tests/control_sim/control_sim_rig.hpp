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
#include <numbers>
#include <stdexcept>
#include <string>

#include "app/control_loop.hpp"
#include "app/sim_robot_adapter.hpp"
#include "control/filters.hpp"
#include "model/kinematics.hpp"
#include "model/zyz.hpp"
#include "sensing/compensation.hpp"
#include "sim/palm_down_ik.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"

namespace hfpc::control_sim {

inline constexpr double kDeg = std::numbers::pi / 180.0;
/// Runs robot under app::run_control_loop until its clock reaches t_end_s (or a test assertion has failed):
/// every cycle command_for(measurement) gives the command, then after(measurement) sees the cycle once the
/// command is sent, before the robot steps (a push applied there acts on this cycle's physics).
template <class CommandFor, class After>
app::LoopResult run_until(sim::SimulatedRobot& robot, double t_end_s, CommandFor& command_for, After& after) {
  class Handler final : public app::CycleHandler {
   public:
    Handler(const sim::SimulatedRobot& robot, double t_end_s, CommandFor& command_for, After& after)
        : robot_(robot), t_end_s_(t_end_s), command_for_(command_for), after_(after) {}
    bool finished() const override { return robot_.measure().time_s >= t_end_s_ || ::testing::Test::HasFatalFailure(); }
    std::optional<RobotCommand> update(const app::CycleContext& cycle) override {
      return command_for_(cycle.measurement);
    }
    void record(const app::CycleContext& cycle, const RobotCommand&, double) override { after_(cycle.measurement); }

   private:
    const sim::SimulatedRobot& robot_;
    double t_end_s_;
    CommandFor& command_for_;
    After& after_;
  };
  app::SimRobotAdapter adapter(robot);
  Handler handler(robot, t_end_s, command_for, after);
  return app::run_control_loop(adapter, handler);
}

/// Palm-down yaw of the working pose in sim::palm_down_rotation_ws (z_ee = -(cos yaw, sin yaw, 0), so ZYZ
/// psi = yaw + pi = 2.1416): the orientation of the working seed below.
inline constexpr double kWorkingYaw_rad = -1.0;

/// A seed >= 0.66 rad from every joint limit that converges to palm-down poses near {ws} with kWorkingYaw_rad.
inline JointVector working_seed() {
  JointVector q;
  q << 0.53, 1.13, -0.25, -1.41, -1.57, 1.30, -0.60;
  return q;
}

/// The default world; sensor noise off unless asked for. The control-law tests press with the palm flat (the
/// report's pose, ZYZ theta = pi/2), where link 5 reaches into the table: they run without the arm's collision
/// capsules (link_geometry false); the link-clearance tests turn them on (issue 17, docs/safety.md).
inline sim::WorldConfig world_config(bool sensor_noise, bool link_geometry = false) {
  sim::WorldConfig config;
  config.urdf_path = hfpc::test::lwr_urdf_path();
  config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  config.link_geometry = link_geometry;
  config.link_capsules = hfpc::test::lwr_link_capsules();
  config.self_collision_exclude = hfpc::test::lwr_self_collision_exclude();
  // The controllers' own closed-loop properties, on the perfect twin; scenario tests run them on the realistic
  // plant.
  config.plant.profile = sim::PlantProfile::ideal;
  if (!sensor_noise) {
    config.ft.force_noise_sigma_N.setZero();
    config.ft.torque_noise_sigma_Nm.setZero();
  }
  return config;
}

/// The payload past S as the URDF describes it. No offset: after reset() the simulated sensor has none.
inline sensing::PayloadParameters urdf_payload(const model::RobotModel& model) {
  return sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")));
}

/// Palm-down q with E at p_ee_ws, kWorkingYaw_rad, from the working seed; throws if the IK does not converge.
inline JointVector palm_down_q(const sim::SimulatedRobot& robot, const Vector3& p_ee_ws) {
  const auto q = sim::palm_down_configuration(robot.believed_model(), robot.table_frame(), p_ee_ws, kWorkingYaw_rad,
                                              working_seed());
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
  SensingChain(const model::RobotModel& model, double smoothing_time_constant_s)
      : compensator_(model, urdf_payload(model)), rates_(smoothing_time_constant_s) {}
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

/// Push direction at link 4's CoM along the elbow's self-motion: the velocity of that point when the joints move
/// along the kernel of the hand Jacobian J_E (the motion that leaves the hand still). This push mostly drives the
/// internal motion, but not only: J_E B^-1 J_l4' f is not zero, so the hand has to be held by the controller.
inline Vector3 self_motion_push_direction_b(const sim::SimulatedRobot& robot, model::RobotData& data, int link4_body) {
  const model::RobotModel& model = robot.believed_model();
  model::forward_kinematics(model, data, robot.ground_truth().q_rad);
  Jacobian J_ee, J_l4;
  model::frame_jacobian(model, data, model.frame_id("palm"), J_ee);
  model::frame_jacobian(model, data, model.frame_id("link_4"), J_l4);
  const mjData* d = robot.mj_data();
  Vector3 p_origin_to_com_b;  // MuJoCo's world axes are the base axes
  for (int i = 0; i < 3; ++i) p_origin_to_com_b[i] = d->xipos[3 * link4_body + i] - d->xpos[3 * link4_body + i];
  const JointVector self_motion = Eigen::FullPivLU<Jacobian>(J_ee).kernel().col(0);
  const Vector3 v_origin = J_l4.topRows<3>() * self_motion;
  const Vector3 w = J_l4.bottomRows<3>() * self_motion;
  return (v_origin + w.cross(p_origin_to_com_b)).normalized();
}

}  // namespace hfpc::control_sim
