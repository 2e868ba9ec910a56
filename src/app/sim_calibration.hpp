#pragma once
// Runs the F/T calibration (report section 4.3) on the simulated robot: the calibration task's poses under the
// joint-space approach controller, then a move back to where it started.
#include "sensing/identification.hpp"
#include "sim/simulated_robot.hpp"
#include "task/calibration_task.hpp"

namespace hfpc::app {

struct SimCalibrationResult {
  sensing::IdentificationResult identification;
  double sim_time_s = 0.0;
};

/// A still configuration with the hand hanging free well above the table, next to the calibration poses.
JointVector calibration_home_configuration();

/// Throws sensing::IdentificationError when the poses cannot identify the payload, std::runtime_error when the
/// robot cannot follow the poses.
SimCalibrationResult calibrate_in_simulation(sim::SimulatedRobot& robot, const model::RobotModel& model,
                                             const task::CalibrationTaskConfig& config, bool quiet);

}  // namespace hfpc::app
