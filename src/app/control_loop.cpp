// SPDX-License-Identifier: Apache-2.0
#include "app/control_loop.hpp"

#include <chrono>

namespace hfpc::app {

LoopResult run_control_loop(RobotInterface& robot, CycleHandler& handler, const LoopLimits& limits) {
  using Clock = std::chrono::steady_clock;
  LoopResult result;
  result.t_start_s = robot.measure().time_s;
  const double dt = robot.control_period_s();
  bool time_limit_hit = false;
  while (true) {
    if (handler.finished()) {
      result.end = LoopEnd::finished;
      break;
    }
    if (!robot.connected()) {
      result.end = LoopEnd::robot_lost;
      break;
    }
    const RobotMeasurement measurement = robot.measure();
    CycleContext cycle{measurement, result.cycles, measurement.time_s - result.t_start_s, dt};
    cycle.interrupt_requested = limits.interrupt != nullptr && limits.interrupt->load();
    result.interrupted = result.interrupted || cycle.interrupt_requested;
    if (cycle.t_s > limits.max_duration_s && !time_limit_hit) {
      time_limit_hit = true;
      cycle.time_limit_reached = true;
    }
    if (cycle.t_s > limits.max_duration_s + limits.grace_s) {
      result.end = LoopEnd::time_out;
      break;
    }
    const auto update_start = Clock::now();
    const std::optional<RobotCommand> command = handler.update(cycle);
    const double step_us = std::chrono::duration<double, std::micro>(Clock::now() - update_start).count();
    if (!command) {
      result.end = LoopEnd::stopped;
      break;
    }
    robot.command(*command);
    handler.record(cycle, *command, step_us);
    robot.step_cycle();
    ++result.cycles;
  }
  return result;
}

}  // namespace hfpc::app
