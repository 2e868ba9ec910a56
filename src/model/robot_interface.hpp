// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot as the control loop sees it, one FRI-like cycle at a time (model/robot_io.hpp): the simulator
// (app::SimRobotAdapter over sim::SimulatedRobot) and a real or emulated KRC behind a UDP transport alike.
// Declared in the model layer so that io (transports), task and app can all use it without depending on sim.
#include "model/robot_io.hpp"

namespace hfpc {

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// The measurement of the present cycle; calling it again before step_cycle() returns the same one.
  virtual RobotMeasurement measure() const = 0;
  /// The command for the present cycle (the last one sent before step_cycle() counts).
  virtual void command(const RobotCommand& command) = 0;
  /// Ends the present cycle: the simulator advances one control period, a transport waits for the next datagram.
  virtual void step_cycle() = 0;
  /// The additional torque the robot applies now (the last command it took), for a bumpless controller start.
  virtual const JointVector& applied_command_Nm() const = 0;
  /// The nominal control period.
  virtual double control_period_s() const = 0;
  /// False when the robot is gone (a transport had no measurement for its link timeout): the loop ends.
  virtual bool connected() const { return true; }
};

}  // namespace hfpc
