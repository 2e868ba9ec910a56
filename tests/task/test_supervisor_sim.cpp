// SPDX-License-Identifier: Apache-2.0
// The supervisor on the simulated robot's injected faults: spikes rejected without a reaction, a stale or NaN
// F/T dropout and time stamp jitter detected. The robot rests at q = 0 (arm upright) under the KRC's gravity
// compensation; the task status is a benign one (no contact, force not controlled).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "task/supervisor.hpp"

namespace hfpc::task {
namespace {

sim::WorldConfig world() {
  sim::WorldConfig config;
  config.urdf_path = hfpc::test::lwr_urdf_path();
  config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  return config;
}

struct Loop {
  explicit Loop(const sim::WorldConfig& config, const SupervisorConfig& supervisor_config = {}) : robot(config) {
    supervisor.configure(robot.believed_model(), supervisor_config);
    status.phase = Phase::approach;
    status.pressing_force_ref_N = std::numeric_limits<double>::quiet_NaN();
  }
  /// One cycle; the supervisor's verdict of the measurement after it.
  SupervisorVerdict cycle() {
    robot.command(command);
    robot.step_cycle();
    raw = robot.measure();
    filtered = supervisor.filter_ft(raw.ft_raw_s);
    const double dt_s = robot.config().control_period_s;
    return supervisor.check(static_cast<double>(raw.cycle) * dt_s, dt_s, raw, status, command);
  }

  sim::SimulatedRobot robot;
  Supervisor supervisor;
  TaskStatus status;
  RobotCommand command;
  RobotMeasurement raw;
  Wrench filtered = Wrench::Zero();
};

TEST(SupervisorOnSim, InjectedSpikesAreRejectedWithoutAFault) {
  sim::WorldConfig config = world();
  config.faults.ft_spike_rate_Hz = 20.0;
  Loop faulty(config);
  Loop clean(world());
  int worst_cycle = -1;
  double worst_N = 0.0;
  for (int k = 0; k < 500; ++k) {
    EXPECT_TRUE(faulty.cycle().ok()) << "cycle " << k << ": " << faulty.supervisor.first_fault().reason;
    clean.cycle();
    const double error_N = (faulty.filtered - clean.raw.ft_raw_s).head<3>().norm();
    if (error_N > worst_N) {
      worst_N = error_N;
      worst_cycle = k;
    }
  }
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
  for (int k = 0; k < 200 && fault_cycle < 0; ++k) {
    const SupervisorVerdict v = loop.cycle();
    if (loop.robot.fault_events().ft_dropout && first_dropout_cycle < 0) first_dropout_cycle = k;
    if (!v.ok()) {
      EXPECT_EQ(v.code, FaultCode::stale_ft) << v.reason;
      fault_cycle = k;
    }
  }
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
  for (int k = 0; k < 200; ++k) {
    const SupervisorVerdict v = loop.cycle();
    EXPECT_TRUE(loop.filtered.array().isFinite().all());
    if (loop.robot.fault_events().ft_dropout) {
      EXPECT_EQ(v.code, FaultCode::non_finite_ft) << "cycle " << k;
    } else {
      EXPECT_TRUE(v.ok()) << "cycle " << k << ": " << v.reason;
    }
  }
}

TEST(SupervisorOnSim, WatchdogTripsOnLargeTimeStampJitterOnly) {
  sim::WorldConfig config = world();
  config.faults.timestamp_jitter_s = 0.1 * config.control_period_s;  // gaps within 0.8 .. 1.2 dt
  Loop small(config);
  config.faults.timestamp_jitter_s = 0.4 * config.control_period_s;  // gaps up to 1.8 dt
  Loop large(config);
  int small_faults = 0, large_faults = 0;
  for (int k = 0; k < 300; ++k) {
    small_faults += small.cycle().ok() ? 0 : 1;
    const SupervisorVerdict v = large.cycle();
    if (!v.ok()) {
      EXPECT_EQ(v.code, FaultCode::watchdog) << v.reason;
      ++large_faults;
    }
  }
  EXPECT_EQ(small_faults, 0);
  // Gap = dt + j (u1 - u0) with u uniform in [-1, 1]: above 1.5 dt with probability (0.8 - 0.5)^2 / 2 / 0.64.
  EXPECT_GT(large_faults, 0);
}

}  // namespace
}  // namespace hfpc::task
