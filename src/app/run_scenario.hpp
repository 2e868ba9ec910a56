// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc run`: one scenario in the simulator, from F/T calibration to retreat, with log.csv, summary.json and
// figures written atomically into the output directory.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/run_log.hpp"
#include "task/contact_task.hpp"

namespace hfpc::app {

struct RunOptions {
  std::filesystem::path scenario_file;
  std::optional<std::filesystem::path> out_dir;  ///< default runs/<scenario name>
  std::vector<std::string> overrides;            ///< --set KEY=VALUE
  std::optional<std::uint64_t> seed;
  task::ControlMode controller = task::ControlMode::hybrid;
  std::optional<std::filesystem::path> calibration_file;  ///< skips the calibration run
  bool render = false;
  bool quiet = false;
  bool figures = true;
  RunLogMode log;  ///< --log: full (default), decimate:N or none
};

/// The files `hfpc run` writes into its output directory; cleared from it before a run (run.log is the sweep's:
/// known, not cleared).
const std::vector<std::string>& run_output_names();

/// Exit codes (exit_codes.hpp): 0 the task succeeded (summary.json "success"), 1 it ran and failed its criteria or
/// stopped safely, 130 interrupted (SIGINT) after the safe stop with every output written; bad input throws
/// io::ConfigError before anything is written (exit 2).
int run_scenario(const RunOptions& options);

}  // namespace hfpc::app
