// SPDX-License-Identifier: Apache-2.0
#pragma once
// The F/T calibration run (report section 4.3) on any RobotInterface, the simulator or a KRC behind FRI: a move to
// the calibration home, the calibration task's closed tour of still poses from there under the joint-space approach
// controller, then back through the home configuration to where it started; one least-squares identification of
// mass, centre of mass and offsets at the end.
//
// Guarded: with a supervisor, its verdict is taken every cycle (joint limits and speeds, torques and their rate,
// stale or non-finite data, the watchdog, the links' clearance to the believed table, the robot leaving command
// mode). A fault or SIGINT stops the run safely: the measured pose is held under the approach controller for
// stop_hold_s (the arm decelerates from its move), then the run ends; a robot that no longer takes the torque
// (robot_not_commanding) ends it at once.
#include "app/control_loop.hpp"
#include "sensing/identification.hpp"
#include "task/calibration_task.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

struct RobotCalibrationResult {
  sensing::IdentificationResult identification;
  double robot_time_s = 0.0;  ///< robot time of the whole run, start to start
  double tour_time_s = 0.0;   ///< of it, the tour of poses from the home configuration
  int late_poses = 0;         ///< poses sampled after settle_max_s without the joints at rest
};

struct CalibrationGuardConfig {
  task::Supervisor* supervisor = nullptr;  ///< nullptr: no verdict (the stop on SIGINT stays)
  double stop_hold_s = 0.5;                ///< how long the safe stop holds the measured pose
};

/// Throws sensing::IdentificationError when the poses cannot identify the payload, Interrupted after the safe stop
/// on SIGINT (app::g_interrupt_requested), std::runtime_error after a supervisor's safe stop or when the robot
/// cannot follow the poses. Nothing is identified after a stop.
RobotCalibrationResult calibrate_on_robot(RobotInterface& robot, const model::RobotModel& model,
                                          const task::CalibrationTaskConfig& config,
                                          const CalibrationGuardConfig& guard, bool quiet);

}  // namespace hfpc::app
