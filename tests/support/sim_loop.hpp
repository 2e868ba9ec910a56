// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulated robot driven through app::run_control_loop, the loop `hfpc run` owns, by three callables: the tests'
// one CycleHandler. It also ends the loop once a test assertion has failed fatally.
#include <gtest/gtest.h>

#include <optional>

#include "app/control_loop.hpp"
#include "app/sim_robot_adapter.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::test {

/// Runs robot until finished() is true: every cycle command_for(cycle) gives the command (std::nullopt ends the
/// loop), then after(cycle, sent) sees the cycle once the command is sent, before the robot steps.
template <class Finished, class CommandFor, class After>
app::LoopResult run_sim_loop(sim::SimulatedRobot& robot, Finished& finished, CommandFor& command_for, After& after,
                             const app::LoopLimits& limits = {}) {
  class Handler final : public app::CycleHandler {
   public:
    Handler(Finished& finished, CommandFor& command_for, After& after)
        : finished_(finished), command_for_(command_for), after_(after) {}
    bool finished() const override { return finished_() || ::testing::Test::HasFatalFailure(); }
    std::optional<RobotCommand> update(const app::CycleContext& cycle) override { return command_for_(cycle); }
    void record(const app::CycleContext& cycle, const RobotCommand& sent, double) override { after_(cycle, sent); }

   private:
    Finished& finished_;
    CommandFor& command_for_;
    After& after_;
  };
  app::SimRobotAdapter adapter(robot);
  Handler handler(finished, command_for, after);
  return app::run_control_loop(adapter, handler, limits);
}

}  // namespace hfpc::test
