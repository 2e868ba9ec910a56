// SPDX-License-Identifier: Apache-2.0
#include "app/sim_calibration.hpp"

#include "app/sim_robot_adapter.hpp"

namespace hfpc::app {

SimCalibrationResult calibrate_in_simulation(sim::SimulatedRobot& simulated, const model::RobotModel& model,
                                             const task::CalibrationTaskConfig& config, bool quiet) {
  SimRobotAdapter robot(simulated);
  const RobotCalibrationResult r = calibrate_on_robot(robot, model, config, {}, quiet);
  return {r.identification, r.robot_time_s, r.tour_time_s, r.late_poses};
}

}  // namespace hfpc::app
