// SPDX-License-Identifier: Apache-2.0
// Cross-check of the sensing layer against the MuJoCo world (an independent physics route): the simulated
// sensor's noise-free reading obeys the payload model, the calibration procedure recovers the hand from the
// simulated robot, and compensation of a moving hand's true reading leaves almost nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "sensing/calibration.hpp"
#include "sensing/compensation.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "synthetic.hpp"

namespace hfpc::sensing {
namespace {

sim::WorldConfig free_space_world() {
  sim::WorldConfig config;
  config.urdf_path = hfpc::test::lwr_urdf_path();
  config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  config.pad.compliant = false;                     // hand + pad one rigid payload, as the URDF hand
  config.plant.profile = sim::PlantProfile::ideal;  // the sensing formulas against MuJoCo's exact hand
  config.control_period_s = config.physics_timestep_s;
  return config;
}

PayloadParameters urdf_hand(const model::RobotModel& model) {
  return PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")));
}

TEST(SensingVsSimulator, CalibrationOnTheSimulatedRobotRecoversTheHand) {
  sim::SimulatedRobot robot(free_space_world());
  const model::RobotModel& model = robot.believed_model();
  const PayloadParameters truth = urdf_hand(model);
  CalibrationAccumulator accumulator(model);
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id("ft_sensor");
  double worst_static_model_error_N = 0.0;
  for (const JointVector& q : default_calibration_poses()) {
    robot.reset(q);
    for (int i = 0; i < 300; ++i) robot.step_cycle();  // let the 8 Hz filter settle
    const Vector3 g_s = gravity_in_frame(model, data, sensor, robot.measure().q_msr_rad);
    const Wrench predicted = predict_static_reading(truth, g_s);
    worst_static_model_error_N =
        std::max(worst_static_model_error_N, (robot.ground_truth().ft_true_s - predicted).head<3>().norm());
    accumulator.begin_pose(robot.measure().q_msr_rad);
    for (int i = 0; i < 100; ++i) {
      robot.step_cycle();
      accumulator.add_sample(robot.measure().ft_raw_s);
    }
    accumulator.end_pose();
  }
  EXPECT_LT(worst_static_model_error_N, 0.02);
  const IdentificationResult result = accumulator.identify();
  EXPECT_NEAR(result.params.mass_kg, truth.mass_kg, 0.01 * truth.mass_kg);
  EXPECT_LT((result.params.com_m - truth.com_m).cwiseAbs().maxCoeff(), 0.002);
  EXPECT_LT(result.params.force_offset_N.norm(), 0.05);  // the simulated sensor was never biased
}

TEST(SensingVsSimulator, MovingHandCompensatesToNearZero) {
  sim::SimulatedRobot robot(free_space_world());
  const model::RobotModel& model = robot.believed_model();
  CompensationOptions options;
  options.rotational_terms = true;
  WrenchCompensator compensator(model, urdf_hand(model), options);
  const double dt = robot.config().physics_timestep_s;
  model::RobotData data(model);
  robot.reset(default_calibration_poses()[3]);
  double worst_N = 0.0, worst_Nm = 0.0, worst_uncompensated_N = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    // Computed torque for joint accelerations of 2 rad/s^2 amplitude (speeds up to ~0.7 rad/s); the robot
    // compensates gravity itself.
    const sim::GroundTruth before = robot.ground_truth();
    JointVector qdd_desired;
    for (int j = 0; j < kNumJoints; ++j) qdd_desired(j) = 2.0 * std::sin(3.0 * t + j);
    model::forward_kinematics(model, data, before.q_rad, before.qd_rad_s);
    RobotCommand command;
    command.tau_add_Nm = model::compute_mass_matrix(model, data) * qdd_desired + model::compute_coriolis(model, data);
    robot.command(command);
    robot.step_cycle();
    const sim::GroundTruth after = robot.ground_truth();
    // Semi-implicit Euler: the step's sensor values belong to the state before it, qdd = (qd' - qd) / dt.
    const JointVector qdd = (after.qd_rad_s - before.qd_rad_s) / dt;
    const Wrench contact = compensator.compensate(before.q_rad, before.qd_rad_s, qdd, after.ft_true_s);
    if (k < 10) continue;
    worst_N = std::max(worst_N, contact.head<3>().norm());
    worst_Nm = std::max(worst_Nm, contact.tail<3>().norm());
    worst_uncompensated_N =
        std::max(worst_uncompensated_N, compensator.compensate_static(before.q_rad, after.ft_true_s).head<3>().norm());
  }
  EXPECT_LT(worst_N, 0.3);
  EXPECT_LT(worst_Nm, 0.03);
  EXPECT_GT(worst_uncompensated_N, 3.0 * worst_N);
}

}  // namespace
}  // namespace hfpc::sensing
