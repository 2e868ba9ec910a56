// SPDX-License-Identifier: Apache-2.0
// Issue 7: every injected fault either finishes within relaxed bounds or stops safely, and never gives a NaN
// torque, a torque over a limit, or a true contact force above the supervisor's limit without an abort.
// Relaxed bounds for a run that finishes: force error within +-0.5 N in the drag window, true peak <= 2 x the set
// point, the ruler still sticks out >= 5 cm. A SIGINT mid-run stops safely and keeps the log.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "app/run_scenario.hpp"
#include "app/run_summary.hpp"

extern char** environ;

namespace hfpc::app {
namespace {

struct FaultCase {
  const char* name;
  std::vector<std::string> overrides;
  bool may_abort;  ///< the fault is one the supervisor must stop on (dropouts)
};

RunSummary run_ruler(const std::string& name, std::vector<std::string> overrides) {
  overrides.push_back("calibration.poses=12");  // a shorter calibration keeps the suite fast
  // Each fault alone, on the perfect twin: the relaxed bounds then measure the fault and the supervisor, not the
  // realistic plant's friction (whose +-1 N in this drag is reported in the README and tested in
  // test_scenarios.cpp).
  overrides.push_back("world.plant.profile=ideal");
  overrides.push_back("task.steps[4].grasp.enabled=false");  // the faults act on the drag; the grasp has its own test
  RunOptions options;
  options.scenario_file = std::string(HFPC_SOURCE_DIR) + "/scenarios/drag_ruler.yaml";
  options.out_dir = std::filesystem::temp_directory_path() / ("hfpc_fault_" + name);
  std::filesystem::remove_all(*options.out_dir);
  options.overrides = overrides;
  options.quiet = true;
  options.figures = false;
  const int exit_code = run_scenario(options);
  const RunSummary s = read_run_summary(*options.out_dir / "summary.json");
  EXPECT_EQ(exit_code, s.success ? kExitSuccess : kExitFailed);  // a safe stop is a failed task: 1
  return s;
}

class FaultScenario : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultScenario, FinishesWithinRelaxedBoundsOrStopsSafely) {
  const FaultCase& c = GetParam();
  const RunSummary s = run_ruler(c.name, c.overrides);
  const SafetySummary& safety = s.safety;
  EXPECT_FALSE(safety.nan_torque);
  EXPECT_LE(safety.max_abs_torque_ratio, 1.0);
  EXPECT_FALSE(safety.unsafe);
  EXPECT_LE(safety.max_true_force_N, safety.safety_limit_N);
  if (s.aborted) {
    EXPECT_TRUE(c.may_abort) << c.name << " stopped: " << s.abort_reason.value_or("(none)");
    EXPECT_TRUE(s.abort_reason.has_value());
    return;
  }
  EXPECT_FALSE(c.may_abort) << c.name << " should have stopped safely";
  EXPECT_TRUE(s.success);
  EXPECT_GE(s.force.error_min_N, -0.5);
  EXPECT_LE(s.force.error_max_N, 0.5);
  EXPECT_LE(s.force.peak_N, 2.0 * 3.0);
  EXPECT_GE(s.object.overhang_m.value_or(0.0), 0.05);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FaultScenario,
    ::testing::Values(
        FaultCase{"ft_dropout_stale", {"world.faults.ft_dropout_start_s=8.5"}, true},
        FaultCase{"ft_dropout_nan", {"world.faults.ft_dropout_start_s=8.5", "world.faults.ft_dropout_mode=nan"}, true},
        FaultCase{"ft_spikes", {"world.faults.ft_spike_rate_Hz=10"}, false},
        FaultCase{"ft_drift", {"world.faults.ft_drift_ramp_N=[0.2,0.2,0.2]"}, false},
        FaultCase{"encoder_glitches",
                  {"world.faults.encoder_glitch_rate_Hz=10", "world.faults.encoder_glitch_rad=0.002"},
                  false},
        FaultCase{"skipped_cycles_and_jitter",
                  {"world.faults.skip_cycle_probability=0.1", "world.faults.timestamp_jitter_s=0.0005"},
                  false},
        FaultCase{"object_slips", {"world.faults.slip_time_s=9.0"}, false},
        FaultCase{"table_20mm_higher", {"world.table.height_offset_m=0.02"}, false},
        FaultCase{"table_20mm_lower", {"world.table.height_offset_m=-0.02"}, false},
        FaultCase{"links_20pc_heavier", {"world.mismatch.link_mass_scale=1.2"}, false},
        FaultCase{"links_20pc_lighter", {"world.mismatch.link_mass_scale=0.8"}, false},
        FaultCase{"payload_10pc_heavier", {"world.mismatch.payload_mass_kg=0.7533"}, false},
        FaultCase{"payload_10pc_lighter", {"world.mismatch.payload_mass_kg=0.6163"}, false}),
    [](const ::testing::TestParamInfo<FaultCase>& info) { return std::string(info.param.name); });

TEST(Interrupt, SigintStopsSafelyAndKeepsTheLog) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "hfpc_sigint";
  std::filesystem::remove_all(out);
  const std::string scenario = std::string(HFPC_SOURCE_DIR) + "/scenarios/drag_ruler.yaml";
  const std::string out_arg = out.string();
  // A long task: the drag alone takes 60 s, so the interrupt lands in the middle of it.
  std::vector<std::string> args = {HFPC_BINARY,
                                   "run",
                                   scenario,
                                   "--out",
                                   out_arg,
                                   "--quiet",
                                   "--no-figures",
                                   "--set",
                                   "calibration.poses=6",
                                   "--set",
                                   "task.steps[2].drag.duration_s=60",
                                   "--set",
                                   "max_duration_s=200"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HFPC_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  // Wait until the task has started logging (the log's temporary file appears once calibration is done).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool logging = false;
  while (!logging && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (std::filesystem::exists(out))
      for (const auto& entry : std::filesystem::directory_iterator(out))
        if (entry.path().filename().string().find("log.csv") != std::string::npos) logging = true;
  }
  ASSERT_TRUE(logging) << "the run never started its task";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitInterrupted);  // 130, after the safe stop and with every output written
  ASSERT_TRUE(std::filesystem::exists(out / "summary.json"));
  const RunSummary s = read_run_summary(out / "summary.json");
  EXPECT_TRUE(s.aborted);
  EXPECT_EQ(s.abort_reason.value_or(""), "interrupted (SIGINT)");
  EXPECT_FALSE(s.success);
  // The log is complete up to the stop: it ends in the safe stop's retreat.
  std::ifstream log(out / "log.csv");
  ASSERT_TRUE(log.good());
  std::string line, last;
  std::size_t rows = 0;
  while (std::getline(log, line)) {
    if (!line.empty()) last = line;
    ++rows;
  }
  EXPECT_GT(rows, 100u);
  EXPECT_NE(last.find("done"), std::string::npos) << last.substr(0, 80);
}

}  // namespace
}  // namespace hfpc::app
