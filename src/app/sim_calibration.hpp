// SPDX-License-Identifier: Apache-2.0
#pragma once
// The F/T calibration (report section 4.3) on the simulated robot: app::calibrate_on_robot through the simulator's
// RobotInterface, without a supervisor (the stop on SIGINT stays).
#include "app/robot_calibration.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {

struct SimCalibrationResult {
  sensing::IdentificationResult identification;
  double sim_time_s = 0.0;   ///< robot time of the whole run, start to start
  double tour_time_s = 0.0;  ///< of it, the tour of poses from the home configuration
  int late_poses = 0;        ///< poses sampled after settle_max_s without the joints at rest
};

/// Throws sensing::IdentificationError when the poses cannot identify the payload, std::runtime_error when the
/// robot cannot follow the poses, Interrupted on SIGINT.
SimCalibrationResult calibrate_in_simulation(sim::SimulatedRobot& robot, const model::RobotModel& model,
                                             const task::CalibrationTaskConfig& config, bool quiet);

}  // namespace hfpc::app
