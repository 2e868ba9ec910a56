#include "app/sim_calibration.hpp"

#include <cmath>
#include <stdexcept>

#include "io/console.hpp"

namespace hfpc::app {

namespace {

/// Joint-space quintic from the present configuration to q_goal under the approach controller, then 0.5 s still.
void move_to_joints(sim::SimulatedRobot& robot, const model::RobotModel& model,
                    const task::CalibrationTaskConfig& config, const JointVector& q_goal) {
  control::ApproachController mover;
  mover.configure(model, config.approach);
  RobotMeasurement measurement = robot.measure();
  mover.activate(measurement, robot.applied_command_Nm());
  const double duration = task::joint_move_duration(model, config, measurement.q_msr_rad, q_goal);
  const control::Outcome planned = mover.plan_to_joints(measurement.time_s, q_goal, duration);
  if (!planned.ok) throw std::runtime_error("calibration: joint move refused: " + planned.message);
  const double dt = robot.config().control_period_s;
  const double t_end = measurement.time_s + duration + 0.5;
  while (measurement.time_s < t_end) {
    robot.command(mover.update(measurement.time_s, dt, measurement));
    robot.step_cycle();
    measurement = robot.measure();
  }
}

}  // namespace

JointVector calibration_home_configuration() {
  // Upper arm vertical, elbow and wrist bent: the hand hangs free well above the table, next to the poses.
  JointVector q;
  q << 0.0, 0.0, 0.0, 0.9, 0.0, -0.9, 0.0;
  return q;
}

SimCalibrationResult calibrate_in_simulation(sim::SimulatedRobot& robot, const model::RobotModel& model,
                                             const task::CalibrationTaskConfig& config, bool quiet) {
  const double t0 = robot.measure().time_s;
  const JointVector q_start = robot.measure().q_msr_rad;
  // Up and away from the table first; the tour of poses starts and ends at the home configuration.
  move_to_joints(robot, model, config, calibration_home_configuration());
  task::CalibrationTask calibration;
  calibration.configure(model, config);
  RobotMeasurement measurement = robot.measure();
  const control::Outcome started = calibration.start(measurement.time_s, measurement, robot.applied_command_Nm());
  if (!started.ok) throw std::runtime_error("calibration: " + started.message);
  const double dt = robot.config().control_period_s;
  const double t_tour = measurement.time_s;
  io::ProgressBar progress(calibration.planned_duration_s(), quiet ? nullptr : stderr);
  while (!calibration.finished()) {
    measurement = robot.measure();
    robot.command(calibration.update(measurement.time_s, dt, measurement));
    robot.step_cycle();
    progress.update(measurement.time_s - t_tour);
    if (measurement.time_s - t_tour > 3.0 * calibration.planned_duration_s() + 10.0)
      throw std::runtime_error("calibration: the robot did not complete the pose set in time");
  }
  progress.finish();
  move_to_joints(robot, model, config, calibration_home_configuration());
  move_to_joints(robot, model, config, q_start);
  return {calibration.identify(), robot.measure().time_s - t0};
}

}  // namespace hfpc::app
