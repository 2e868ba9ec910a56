// SPDX-License-Identifier: Apache-2.0
#pragma once
// The options of `hfpc run`, `hfpc calibrate` and `hfpc fri-check`'s link (the other commands declare theirs beside
// their code: sweep, krc-sim, config).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/calibrate.hpp"
#include "app/run_scenario.hpp"

namespace hfpc::app {

/// `hfpc run`'s command line before it is checked: the options CLI11 fills, turned into RunOptions by
/// run_options().
struct RunCommandLine {
  RunOptions run;
  std::string controller = "hybrid";
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;
  std::string out_dir, calibration_file, robot_url, video_file;
  RemoteLinkOptions link;  ///< --ft and the Net F/T scales (--robot is robot_url)
  std::string log_mode = "full";
};

CLI::App* add_run_command(CLI::App& app, RunCommandLine& command_line);

/// The checked RunOptions (bad input: io::ConfigError, std::invalid_argument).
RunOptions run_options(const RunCommandLine& command_line);

/// `hfpc calibrate`'s command line, turned into CalibrateOptions by calibrate_options().
struct CalibrateCommandLine {
  CalibrateOptions calibrate;
  std::string scenario, robot_url;
  RemoteLinkOptions link;
  CLI::Option* seed_option = nullptr;
  std::vector<CLI::Option*> pose_options;  ///< --pose-set, --pose-count, --samples
};

CLI::App* add_calibrate_command(CLI::App& app, CalibrateCommandLine& command_line);

/// The checked CalibrateOptions (bad input: io::ConfigError).
CalibrateOptions calibrate_options(const CalibrateCommandLine& command_line);

/// --robot (documented by robot_doc), --ft, --ft-counts-per-N, --ft-counts-per-Nm: the robot behind FRI 1.0 and
/// its Net F/T box, for every command that drives one.
void add_link_options(CLI::App* cmd, std::string& robot_url, RemoteLinkOptions& link, const std::string& robot_doc);

/// The link of the command line: none without --robot (--ft alone: io::ConfigError).
std::optional<RemoteLinkOptions> link_options(const std::string& robot_url, const RemoteLinkOptions& link);

}  // namespace hfpc::app
