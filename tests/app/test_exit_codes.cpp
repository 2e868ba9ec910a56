// SPDX-License-Identifier: Apache-2.0
// The exit-code contract of every command (README "Exit codes", app/exit_codes.hpp) through the real binary, case
// by case: 0 success (help and --version included), 2 bad input of any kind with an "hfpc:" message (CLI11's own
// parse errors, an unknown command, a seed out of world.seed's bounds, a bad --log), 1 a task that ran and failed
// its criteria (the position baseline on press_button: it misses its force targets), 130 for a SIGINT in a
// calibration tour (nothing written). SIGINT -> 130 after a task's safe stop with the log kept:
// tests/scenarios/test_fault_scenarios.cpp (Interrupt.*).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/run_summary.hpp"

extern "C" char** environ;

namespace {

namespace fs = std::filesystem;
using hfpc::app::kExitBadInput;
using hfpc::app::kExitFailed;
using hfpc::app::kExitSuccess;

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

CommandResult run_hfpc(const std::string& args) {
  CommandResult result;
  const std::string command = std::string("\"") + HFPC_BINARY + "\" " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.output += buffer;
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

const std::string kScenario = std::string(HFPC_SOURCE_DIR) + "/scenarios/press_button.yaml";

/// Exit 2, an "hfpc:" message naming `expected`, and nothing written.
void expect_bad_input(const std::string& args, const std::string& expected) {
  const fs::path out = fs::temp_directory_path() / "hfpc_exit_codes_bad_input";
  fs::remove_all(out);
  const CommandResult r = run_hfpc(args);
  EXPECT_EQ(r.exit_code, kExitBadInput) << args << "\n" << r.output;
  EXPECT_EQ(r.output.rfind("hfpc: ", 0), 0u) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out)) << args;
}

TEST(ExitCodes, HelpAndVersionExitZero) {
  EXPECT_EQ(run_hfpc("--help").exit_code, kExitSuccess);
  EXPECT_EQ(run_hfpc("run --help").exit_code, kExitSuccess);
  const CommandResult version = run_hfpc("--version");
  EXPECT_EQ(version.exit_code, kExitSuccess);
  EXPECT_EQ(version.output.rfind("hfpc ", 0), 0u) << version.output;
}

TEST(ExitCodes, CommandLineErrorsExitTwoWithAnHfpcMessage) {
  const std::string out = " --out " + (fs::temp_directory_path() / "hfpc_exit_codes_bad_input").string();
  expect_bad_input("", "a command is required");
  expect_bad_input("bogus", "unknown command 'bogus'");
  expect_bad_input("--bogus", "--bogus");
  expect_bad_input("run", "scenario");  // the required positional
  expect_bad_input("run " + kScenario + " --controller pos" + out, "--controller");
  expect_bad_input("run " + kScenario + " --bogus" + out, "--bogus");
  expect_bad_input("run " + kScenario + " --seed -1" + out, "--seed");
  expect_bad_input("run " + kScenario + " --seed 2147483648" + out, "--seed");
  expect_bad_input("run " + kScenario + " --log decimate:0" + out, "--log");
  expect_bad_input("run " + kScenario + " --log some" + out, "--log");
  expect_bad_input("calibrate --seed -1" + out, "--seed");
  expect_bad_input("sweep " + kScenario + " --n 2 --seed -1" + out, "--seed");
  expect_bad_input("sweep " + kScenario + " --n 2 --log every" + out, "--log");
  expect_bad_input("sweep " + kScenario + " --n 3 --seed 2147483646" + out, "world.seed");
  expect_bad_input("run /nonexistent.yaml" + out, "nonexistent.yaml");
}

TEST(ExitCodes, PositionBaselineFailsPressButtonOnItsForceTargets) {
  // Issue 15: it used to report success on the button's travel alone while missing its set points.
  const fs::path out = fs::temp_directory_path() / "hfpc_exit_codes_position";
  fs::remove_all(out);
  const CommandResult r = run_hfpc("run " + kScenario + " --controller position --quiet --no-figures --log none" +
                                   " --set calibration.poses=6 --out " + out.string());
  EXPECT_EQ(r.exit_code, kExitFailed) << r.output;
  const hfpc::app::RunSummary s = hfpc::app::read_run_summary(out / "summary.json");
  EXPECT_FALSE(s.success);
  EXPECT_FALSE(s.aborted);  // it ran to the end: the failure is the force, not a stop
  ASSERT_EQ(s.force.segments.size(), 4u);
  int force_criteria = 0, force_failed = 0;
  bool travel_met = false;
  for (const hfpc::app::CriterionSummary& c : s.success_criteria) {
    if (c.name.find("force segment") != std::string::npos) {
      ++force_criteria;
      force_failed += c.met ? 0 : 1;
      EXPECT_EQ(c.met, c.relation == "<=" ? c.value <= c.limit : c.value >= c.limit) << c.name;
    }
    if (c.name == "button travel [m]") travel_met = c.met;
    if (c.name == "task completed without a safe stop") {
      EXPECT_TRUE(c.met);
    }
  }
  EXPECT_EQ(force_criteria, 8);  // max |error| and RMS of each of the 4 set points
  EXPECT_GT(force_failed, 0);
  EXPECT_TRUE(travel_met);  // what alone used to make it a success
  // The worst segment's error, recomputed from the segment's own statistics.
  double worst_N = 0.0;
  for (const hfpc::app::SegmentSummary& seg : s.force.segments)
    worst_N = std::max({worst_N, std::abs(seg.error_min_N), std::abs(seg.error_max_N)});
  EXPECT_GT(worst_N, 0.5);
  fs::remove_all(out);
}

TEST(ExitCodes, SigintInACalibrationTourExits130AndWritesNoCalibration) {
  const fs::path out = fs::temp_directory_path() / "hfpc_exit_codes_sigint_calibration";
  fs::remove_all(out);
  // The report's 60 poses with 5000 samples each: a tour of many minutes of simulated time however fast the
  // machine, so the interrupt lands in it (or before it, which the tour's first cycle sees just the same).
  std::vector<std::string> args = {HFPC_BINARY, "calibrate", "--quiet", "--pose-set", "report60",  "--pose-count",
                                   "60",        "--samples", "5000",    "--out",      out.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, HFPC_BINARY, nullptr, nullptr, argv.data(), environ), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), hfpc::app::kExitInterrupted);
  EXPECT_FALSE(fs::exists(out / "calibration.yaml"));
  fs::remove_all(out);
}

}  // namespace
