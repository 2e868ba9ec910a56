// SPDX-License-Identifier: Apache-2.0
// A run folder describes itself (issue 15, items 3 and 4), end to end through the binary on press_button:
// summary.json records the scenario path, every override, the seed, the calibration file, the build and the plant
// profile; scenario.resolved.yaml loads to the scenario the run ran; --out is cleared of hfpc's own earlier outputs
// while a foreign file is left alone with a warning; --log decimates or drops log.csv; off a terminal the progress
// prints one line per phase, totalled by the phase plan, and the phases last what the plan says.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/run_summary.hpp"
#include "app/scenario.hpp"
#include "model/robot_model.hpp"
#include "support/robot_files.hpp"
#include "support/text_file.hpp"
#include "task/phase_plan.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hfpc;

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

/// `hfpc ARGS` with stdout and stderr into a file (not a terminal); returns the exit code.
int run_hfpc(const std::string& args, const fs::path& output) {
  const std::string command = std::string("\"") + HFPC_BINARY + "\" " + args + " > \"" + output.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t count_lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return lines;
}

class RunFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test in its own process, side by side: one folder each.
    dir_ = fs::temp_directory_path() / ("hfpc_test_run_folder_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
    // An earlier run's outputs, a temporary file of a process that is gone, and a file that is not hfpc's.
    write_text(dir_ / "out" / "snapshot.png", "stale");
    write_text(dir_ / "out" / "tracking.png", "stale");
    write_text(dir_ / "out" / ".log.csv.tmp.2000000000.0", "stale");
    write_text(dir_ / "out" / "notes.txt", "mine");
    const std::string args = "run \"" + scenario_ + "\" --no-figures --seed 7 --log decimate:5 --out \"" +
                             (dir_ / "out").string() + "\" " + std::string(kSets);
    exit_code_ = run_hfpc(args, dir_ / "output.txt");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static constexpr const char* kSets = "--set calibration.poses=6 --set world.table.friction=0.45";
  static inline const std::string scenario_ = std::string(HFPC_SOURCE_DIR) + "/scenarios/press_button.yaml";
  static inline fs::path dir_;
  static inline int exit_code_ = -1;
};

TEST_F(RunFolder, SummaryRecordsWhatWasRun) {
  ASSERT_EQ(exit_code_, app::kExitSuccess) << hfpc::test::read_text_file(dir_ / "output.txt");
  const app::RunSummary s = app::read_run_summary(dir_ / "out" / "summary.json");
  EXPECT_TRUE(s.success);
  EXPECT_EQ(fs::path(s.scenario_file), fs::canonical(scenario_));
  EXPECT_EQ(s.overrides, (std::vector<std::string>{"calibration.poses=6", "world.table.friction=0.45"}));
  EXPECT_EQ(s.seed, 7u);
  EXPECT_FALSE(s.calibration_file.has_value());  // identified in this run: calibration.yaml beside it
  EXPECT_TRUE(fs::exists(dir_ / "out" / "calibration.yaml"));
  EXPECT_EQ(s.plant_profile, "realistic");
  EXPECT_EQ(s.plant.at("profile"), s.plant_profile);
  EXPECT_FALSE(s.hfpc.at("version").get<std::string>().empty());
  EXPECT_FALSE(s.hfpc.at("git_describe").get<std::string>().empty());
  EXPECT_EQ(s.controller, "hybrid");
  EXPECT_EQ(s.log, "decimate:5");
  for (const char* key :
       {"scenario_file", "overrides", "calibration_file", "plant_profile", "log", "seed", "success_criteria"})
    EXPECT_TRUE(s.has(key)) << key;
  // Every criterion met, each one's verdict its own comparison.
  ASSERT_FALSE(s.success_criteria.empty());
  for (const app::CriterionSummary& c : s.success_criteria) {
    EXPECT_TRUE(c.met) << c.name << " " << c.value << " " << c.relation << " " << c.limit;
    EXPECT_EQ(c.met, c.relation == "<=" ? c.value <= c.limit : c.value >= c.limit) << c.name;
  }
}

TEST_F(RunFolder, ResolvedScenarioLoadsToTheScenarioThatRan) {
  ASSERT_EQ(exit_code_, app::kExitSuccess);
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  const app::Scenario resolved = app::load_scenario(dir_ / "out" / "scenario.resolved.yaml", {}, model);
  const app::Scenario direct =
      app::load_scenario(scenario_, {"calibration.poses=6", "world.table.friction=0.45", "world.seed=7"}, model);
  EXPECT_EQ(resolved.world.seed, 7u);
  EXPECT_EQ(resolved.calibration_pose_count, 6);
  EXPECT_DOUBLE_EQ(resolved.world.table.friction, 0.45);
  EXPECT_EQ(resolved.world.seed, direct.world.seed);
  EXPECT_EQ(resolved.task.steps.size(), direct.task.steps.size());
  EXPECT_DOUBLE_EQ(resolved.success.force_error_max_N, direct.success.force_error_max_N);
}

TEST_F(RunFolder, EarlierOutputsAreClearedAndForeignFilesKeptWithAWarning) {
  ASSERT_EQ(exit_code_, app::kExitSuccess);
  const fs::path out = dir_ / "out";
  EXPECT_FALSE(fs::exists(out / "snapshot.png"));  // not rendered this time: the stale one is gone
  EXPECT_FALSE(fs::exists(out / "tracking.png"));
  EXPECT_FALSE(fs::exists(out / ".log.csv.tmp.2000000000.0"));
  EXPECT_EQ(hfpc::test::read_text_file(out / "notes.txt"), "mine");
  const std::string output = hfpc::test::read_text_file(dir_ / "output.txt");
  EXPECT_NE(output.find("hfpc: warning: " + (out / "notes.txt").string() + " is not an hfpc output; left alone"),
            std::string::npos)
      << output;
}

TEST_F(RunFolder, LogIsDecimated) {
  ASSERT_EQ(exit_code_, app::kExitSuccess);
  const app::RunSummary s = app::read_run_summary(dir_ / "out" / "summary.json");
  // One row every 5 cycles of the task, start to done (plus the header).
  ASSERT_FALSE(s.phases.empty());
  const double cycles = s.phases.back().t_s / 0.003;
  const double rows = static_cast<double>(count_lines(dir_ / "out" / "log.csv") - 1);
  EXPECT_NEAR(rows, cycles / 5.0, 0.02 * cycles / 5.0 + 2.0);
}

TEST_F(RunFolder, ProgressPrintsOneLinePerPhaseTotalledByThePlan) {
  ASSERT_EQ(exit_code_, app::kExitSuccess);
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  const app::Scenario scenario = app::load_scenario(scenario_, {}, model);
  // The plan summed by hand from the scenario's timings (docs/task.md's exit rules): the approach, the contact,
  // four presses, the release and the retreat.
  const std::vector<task::TaskStep>& st = scenario.task.steps;
  ASSERT_EQ(st.size(), 8u);
  double press_s = 0.0;
  for (std::size_t i = 2; i < 6; ++i) press_s += st[i].ramp_s + st[i].hold_s;
  const double release_s = st[6].ramp_s;
  const double retreat_s = st[7].duration_s;
  const double planned_s =
      st[0].duration_s + st[0].settle_s + st[1].ramp_s + st[1].settle_s + press_s + release_s + retreat_s;
  const task::PhasePlan plan = task::plan_phases(scenario.task);
  EXPECT_NEAR(plan.total_s(), planned_s, 1e-12);
  EXPECT_NEAR(plan.remaining_s(2, 1.0), press_s - 1.0 + release_s + retreat_s, 1e-12);
  EXPECT_DOUBLE_EQ(plan.remaining_s(st.size(), 0.0), 0.0);
  // A step past its plan adds nothing: the total is then the time so far plus the later steps.
  EXPECT_NEAR(plan.remaining_s(1, 100.0), press_s + release_s + retreat_s, 1e-12);
  EXPECT_NEAR(plan.remaining_in_safe_stop_s(task::Phase::safe_stop, 0.1), 0.3 - 0.1 + retreat_s, 1e-12);

  const std::string output = hfpc::test::read_text_file(dir_ / "output.txt");
  char first[96];
  std::snprintf(first, sizeof first, "hfpc: approach  t = 0.00 s of %.2f s planned\n", planned_s);
  EXPECT_NE(output.find(first), std::string::npos) << output;
  std::size_t at = 0;
  for (const char* phase : {"approach", "contact", "task", "release", "retreat", "done"}) {
    const std::size_t next = output.find(std::string("hfpc: ") + phase + "  t = ", at);
    EXPECT_NE(next, std::string::npos) << phase << "\n" << output;
    if (next != std::string::npos) at = next;
  }
  // The phases that run on timers last what the plan gives them (to a few 3 ms cycles).
  const app::RunSummary s = app::read_run_summary(dir_ / "out" / "summary.json");
  const auto entered = [&](const std::string& phase) {
    for (const app::PhaseEventSummary& e : s.phases)
      if (e.to == phase) return e.t_s;
    return -1.0;
  };
  EXPECT_NEAR(entered("contact") - 0.0, plan.of(task::Phase::approach), 0.05);
  EXPECT_NEAR(entered("release") - entered("task"), plan.of(task::Phase::task), 0.05);
  EXPECT_NEAR(entered("retreat") - entered("release"), plan.of(task::Phase::release), 0.01);
  EXPECT_NEAR(entered("done") - entered("retreat"), plan.of(task::Phase::retreat), 0.01);
}

TEST_F(RunFolder, ARerunWithTheFoldersCalibrationKeepsItAndWritesNoLog) {
  ASSERT_EQ(exit_code_, app::kExitSuccess);
  const fs::path out = dir_ / "out";
  const std::string calibration = (out / "calibration.yaml").string();
  const int code = run_hfpc("run \"" + scenario_ + "\" --quiet --log none --calibration \"" + calibration +
                                "\" --out \"" + out.string() + "\"",
                            dir_ / "rerun.txt");
  ASSERT_EQ(code, app::kExitSuccess) << hfpc::test::read_text_file(dir_ / "rerun.txt");
  EXPECT_TRUE(fs::exists(calibration));       // an input, though under an output's name
  EXPECT_FALSE(fs::exists(out / "log.csv"));  // --log none: the earlier log is cleared, none written
  EXPECT_FALSE(fs::exists(out / "force.png"));
  EXPECT_EQ(hfpc::test::read_text_file(out / "notes.txt"), "mine");
  const app::RunSummary s = app::read_run_summary(out / "summary.json");
  EXPECT_EQ(fs::path(s.calibration_file.value_or("")), fs::canonical(calibration));
  EXPECT_EQ(s.log, "none");
  EXPECT_TRUE(s.overrides.empty());
}

}  // namespace
