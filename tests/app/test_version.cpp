// SPDX-License-Identifier: Apache-2.0
// The version of the build, end to end through the real binary: `hfpc --version` prints the CMake project version
// (HFPC_PROJECT_VERSION, passed to this test straight from PROJECT_VERSION) with the git description of the source
// tree, which this test reads from git itself; calibration.json and summary.json record the same two values.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "model/kinematics.hpp"
#include "sensing/calibration.hpp"
#include "sensing/payload.hpp"
#include "support/robot_files.hpp"

namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout
};

CommandResult run_command(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) result.output += buffer;
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CommandResult run_hfpc(const std::string& args) { return run_command(std::string(HFPC_BINARY) + " " + args); }

/// The first line of what `git -C HFPC_SOURCE_DIR ARGS` prints, or "" when git fails or is missing.
std::string git_in_source_tree(const std::string& args) {
  const CommandResult git =
      run_command("git --no-optional-locks -C \"" + std::string(HFPC_SOURCE_DIR) + "\" " + args + " 2>/dev/null");
  if (git.exit_code != 0) return "";
  return git.output.substr(0, git.output.find('\n'));
}

/// What git says of the source tree now; "unknown" where it says nothing (no git, or the source tree is not the
/// top of a checkout, e.g. a source archive).
std::string git_describe_of_source_tree() {
  const std::string toplevel = git_in_source_tree("rev-parse --show-toplevel");
  if (toplevel.empty() || fs::canonical(toplevel) != fs::canonical(HFPC_SOURCE_DIR)) return "unknown";
  const std::string describe = git_in_source_tree("describe --always --dirty --tags");
  return describe.empty() ? "unknown" : describe;
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hfpc_version_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void expect_build_recorded(const nlohmann::json& record, const std::string& file) {
  ASSERT_TRUE(record.is_object()) << file << " has no \"hfpc\" object";
  EXPECT_EQ(record["version"], HFPC_PROJECT_VERSION) << file;
  EXPECT_EQ(record["git_describe"], git_describe_of_source_tree()) << file;
}

TEST(Version, FlagPrintsTheCMakeProjectVersionAndTheGitDescription) {
  const CommandResult r = run_hfpc("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "hfpc " HFPC_PROJECT_VERSION " (git " + git_describe_of_source_tree() + ")\n");
}

TEST(Version, CalibrationJsonAndSummaryJsonRecordIt) {
  // An offline calibration from readings of a known payload (fast, no simulation), then a run with that file.
  const hfpc::model::RobotModel model = hfpc::model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  hfpc::model::RobotData data(model);
  const hfpc::sensing::PayloadParameters hand =
      hfpc::sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")));
  const fs::path dir = fresh("outputs");
  {
    std::ofstream csv(dir / "readings.csv");
    csv.precision(17);
    csv << "q1,q2,q3,q4,q5,q6,q7,fx,fy,fz,tx,ty,tz\n";
    for (const hfpc::JointVector& q : hfpc::sensing::default_calibration_poses()) {
      const hfpc::Vector3 g_s = hfpc::sensing::gravity_in_frame(model, data, model.frame_id("ft_sensor"), q);
      const hfpc::Wrench w = hfpc::sensing::predict_static_reading(hand, g_s);
      for (int k = 0; k < 7; ++k) csv << q[k] << ",";
      for (int k = 0; k < 6; ++k) csv << w[k] << (k < 5 ? "," : "\n");
    }
  }
  const fs::path calibration = dir / "calibration";
  const std::string calibrate =
      "calibrate --quiet --from-csv " + (dir / "readings.csv").string() + " --out " + calibration.string();
  ASSERT_EQ(run_hfpc(calibrate).exit_code, 0);
  expect_build_recorded(nlohmann::json::parse(std::ifstream(calibration / "calibration.json"))["hfpc"],
                        "calibration.json");

  const fs::path run = dir / "run";
  const std::string run_press_button = "run " + std::string(HFPC_SOURCE_DIR) +
                                       "/scenarios/press_button.yaml --quiet --no-figures --calibration " +
                                       (calibration / "calibration.yaml").string() + " --out " + run.string();
  ASSERT_EQ(run_hfpc(run_press_button).exit_code, 0);
  expect_build_recorded(nlohmann::json::parse(std::ifstream(run / "summary.json"))["hfpc"], "summary.json");
  fs::remove_all(dir);
}

}  // namespace
