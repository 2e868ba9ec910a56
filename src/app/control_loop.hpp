// SPDX-License-Identifier: Apache-2.0
#pragma once
// One control loop for every job that drives a robot cycle by cycle (run, tare, calibration, tests, a transport
// to a real KRC), in the way libfranka's Robot::control(callback) owns its loop. Each cycle:
//
//   measure -> CycleHandler::update (filter, task, supervisor; timed) -> command -> CycleHandler::record -> step
//
// The loop counts time from its start, raises the interrupt and time-limit requests for the handler to act on
// (a task stops safely rather than being cut off), and ends when the handler is finished, when update() returns
// no command, or when the time limit plus its grace has passed. It allocates nothing per cycle.
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>

#include "model/robot_interface.hpp"

namespace hfpc::app {

/// What the loop hands the handler every cycle.
struct CycleContext {
  const RobotMeasurement& measurement;  ///< as the robot sent it, unfiltered
  std::uint64_t index = 0;              ///< 0 on the loop's first cycle
  double t_s = 0.0;                     ///< measurement time since the loop started
  double dt_s = 0.0;                    ///< the robot's nominal control period
  bool interrupt_requested = false;     ///< the interrupt flag is set (every cycle while it is)
  bool time_limit_reached = false;      ///< true on the first cycle past LoopLimits::max_duration_s only
};

class CycleHandler {
 public:
  virtual ~CycleHandler() = default;
  /// Asked before every cycle's measurement: true ends the loop.
  virtual bool finished() const { return false; }
  /// The command for this cycle, or std::nullopt to end the loop without sending one. Must not allocate.
  virtual std::optional<RobotCommand> update(const CycleContext& cycle) = 0;
  /// After the command is sent, before the robot steps: the per-cycle recording hook. step_us is the wall-clock
  /// time update() took. Must not allocate.
  virtual void record(const CycleContext& cycle, const RobotCommand& sent, double step_us) {
    (void)cycle;
    (void)sent;
    (void)step_us;
  }
};

struct LoopLimits {
  /// From the first cycle past it, CycleContext::time_limit_reached is raised once.
  double max_duration_s = std::numeric_limits<double>::infinity();
  /// The loop ends (LoopEnd::time_out) on the first cycle past max_duration_s + grace_s.
  double grace_s = 0.0;
  /// Polled every cycle (e.g. set by a SIGINT handler); nullptr: none.
  const std::atomic<bool>* interrupt = nullptr;
};

enum class LoopEnd {
  finished,    ///< CycleHandler::finished()
  stopped,     ///< update() returned no command
  time_out,    ///< past max_duration_s + grace_s
  robot_lost,  ///< RobotInterface::connected() turned false
};

struct LoopResult {
  LoopEnd end = LoopEnd::finished;
  std::uint64_t cycles = 0;  ///< commands sent and stepped
  double t_start_s = 0.0;    ///< robot time of the loop's start (the measurement before its first cycle)
  bool interrupted = false;  ///< the interrupt flag was seen
};

/// Runs handler on robot until it ends (see above).
LoopResult run_control_loop(RobotInterface& robot, CycleHandler& handler, const LoopLimits& limits = {});

}  // namespace hfpc::app
