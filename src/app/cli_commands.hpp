// SPDX-License-Identifier: Apache-2.0
#pragma once
// The options of `hfpc run` and `hfpc calibrate` (the other commands declare theirs beside their code: sweep,
// krc-sim, config).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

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
  std::string out_dir, calibration_file, robot_url, ft_url, video_file;
  std::string log_mode = "full";
};

CLI::App* add_run_command(CLI::App& app, RunCommandLine& command_line);

/// The checked RunOptions (bad input: io::ConfigError, std::invalid_argument).
RunOptions run_options(const RunCommandLine& command_line);

CLI::App* add_calibrate_command(CLI::App& app, CalibrateOptions& options);

}  // namespace hfpc::app
