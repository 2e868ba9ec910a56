// SPDX-License-Identifier: Apache-2.0
// The supervisor on the simulated robot's injected faults: spikes rejected without a reaction, a stale or NaN
// F/T dropout and time stamp jitter detected. The robot rests at q = 0 (arm upright) under the KRC's gravity
// compensation; the task status is a benign one (no contact, force not controlled). Each cycle runs through
// app::run_control_loop, the loop `hfpc run` drives: measure, filter and check, command, step.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "support/sim_loop.hpp"
#include "task/supervisor.hpp"

namespace hfpc::task {
namespace {

sim::WorldConfig world() {
  sim::WorldConfig config;
  config.urdf_path = hfpc::test::lwr_urdf_path();
  config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  return config;
}

/// Cycle k's supervisor verdict and filtered F/T reading; false ends the run after this cycle.
using OnCycle = std::function<bool(int k, const SupervisorVerdict& verdict, const Wrench& filtered)>;

/// The robot at rest with the supervisor judging every measurement; the command stays the zero one.
struct Loop {
  explicit Loop(const sim::WorldConfig& config, const SupervisorConfig& supervisor_config = {}) : robot(config) {
    supervisor.configure(robot.believed_model(), supervisor_config);
    status.phase = Phase::approach;
    status.pressing_force_ref_N = std::numeric_limits<double>::quiet_NaN();
  }
  /// At most `cycles` cycles under app::run_control_loop, each seen by on_cycle.
  void run(int cycles, const OnCycle& on_cycle) {
    int done = 0;
    bool keep_going = true;
    auto finished = [&] { return !keep_going || done >= cycles; };
    auto judge = [&](const app::CycleContext& cycle) -> std::optional<RobotCommand> {
      const RobotMeasurement& raw = cycle.measurement;
      const Wrench filtered = supervisor.filter_ft(raw.ft_raw_s);
      const SupervisorVerdict verdict =
          supervisor.check(static_cast<double>(raw.cycle) * cycle.dt_s, cycle.dt_s, raw, status, command);
      keep_going = on_cycle(done++, verdict, filtered);
      return command;
    };
    auto no_record = [](const app::CycleContext&, const RobotCommand&) {};
    test::run_sim_loop(robot, finished, judge, no_record);
  }

  sim::SimulatedRobot robot;
  Supervisor supervisor;
  TaskStatus status;
  RobotCommand command;
};

TEST(SupervisorOnSim, InjectedSpikesAreRejectedWithoutAFault) {
  constexpr int kCycles = 500;
  Loop clean(world());
  std::vector<Wrench> clean_raw;
  clean_raw.reserve(kCycles);
  clean.run(kCycles, [&](int, const SupervisorVerdict&, const Wrench&) {
    clean_raw.push_back(clean.robot.measure().ft_raw_s);  // this cycle's reading: the robot steps after it
    return true;
  });
  ASSERT_EQ(clean_raw.size(), static_cast<std::size_t>(kCycles));
  sim::WorldConfig config = world();
  config.faults.ft_spike_rate_Hz = 20.0;
  Loop faulty(config);
  int worst_cycle = -1;
  double worst_N = 0.0;
  faulty.run(kCycles, [&](int k, const SupervisorVerdict& v, const Wrench& filtered) {
    EXPECT_TRUE(v.ok()) << "cycle " << k << ": " << faulty.supervisor.first_fault().reason;
    const double error_N = (filtered - clean_raw[static_cast<std::size_t>(k)]).head<3>().norm();
    if (error_N > worst_N) {
      worst_N = error_N;
      worst_cycle = k;
    }
    return true;
  });
  const std::uint64_t spikes = faulty.robot.fault_events().spike_count;
  EXPECT_GT(spikes, 10u);
  EXPECT_EQ(faulty.supervisor.rejected_ft_samples(), spikes);
  // At rest the held previous sample differs from the clean one only by the filtered noise.
  EXPECT_LT(worst_N, 0.05) << "at cycle " << worst_cycle;
}

TEST(SupervisorOnSim, StaleDropoutIsDetectedWithinTheConfiguredCycles) {
  sim::WorldConfig config = world();
  config.faults.ft_dropout_start_s = 0.3;
  config.faults.ft_dropout_duration_s = 0.05;
  Loop loop(config);
  int first_dropout_cycle = -1, fault_cycle = -1;
  loop.run(200, [&](int k, const SupervisorVerdict& v, const Wrench&) {
    if (loop.robot.fault_events().ft_dropout && first_dropout_cycle < 0) first_dropout_cycle = k;
    if (!v.ok()) {
      EXPECT_EQ(v.code, FaultCode::stale_ft) << v.reason;
      fault_cycle = k;
    }
    return fault_cycle < 0;
  });
  ASSERT_GE(first_dropout_cycle, 0);
  // The dropout repeats the last reading: 5 identical readings are the last good one plus 4 stale ones.
  EXPECT_EQ(fault_cycle,
            first_dropout_cycle +
                stale_ft_readings(loop.supervisor.config().ft_stale_s, loop.robot.config().control_period_s) - 2);
}

TEST(SupervisorOnSim, NanDropoutIsDetectedAtOnceAndNeverReachesTheTask) {
  sim::WorldConfig config = world();
  config.faults.ft_dropout_start_s = 0.3;
  config.faults.ft_dropout_mode = sim::FtDropoutMode::nan;
  Loop loop(config);
  int dropout_cycles = 0;
  loop.run(200, [&](int k, const SupervisorVerdict& v, const Wrench& filtered) {
    EXPECT_TRUE(filtered.array().isFinite().all());
    if (loop.robot.fault_events().ft_dropout) {
      EXPECT_EQ(v.code, FaultCode::non_finite_ft) << "cycle " << k;
      ++dropout_cycles;
    } else {
      EXPECT_TRUE(v.ok()) << "cycle " << k << ": " << v.reason;
    }
    return true;
  });
  EXPECT_GT(dropout_cycles, 0);
}

TEST(SupervisorOnSim, WatchdogTripsOnLargeTimeStampJitterOnly) {
  sim::WorldConfig config = world();
  config.faults.timestamp_jitter_s = 0.1 * config.control_period_s;  // gaps within 0.8 .. 1.2 dt
  Loop small(config);
  config.faults.timestamp_jitter_s = 0.4 * config.control_period_s;  // gaps up to 1.8 dt
  Loop large(config);
  int small_faults = 0, large_faults = 0;
  small.run(300, [&](int, const SupervisorVerdict& v, const Wrench&) {
    small_faults += v.ok() ? 0 : 1;
    return true;
  });
  large.run(300, [&](int, const SupervisorVerdict& v, const Wrench&) {
    if (!v.ok()) {
      EXPECT_EQ(v.code, FaultCode::watchdog) << v.reason;
      ++large_faults;
    }
    return true;
  });
  EXPECT_EQ(small_faults, 0);
  // Gap = dt + j (u1 - u0) with u uniform in [-1, 1]: above 1.5 dt with probability (0.8 - 0.5)^2 / 2 / 0.64.
  EXPECT_GT(large_faults, 0);
}

}  // namespace
}  // namespace hfpc::task
