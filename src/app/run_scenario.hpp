// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc run`: one scenario, from F/T calibration to retreat, with log.csv, summary.json and figures written
// atomically into the output directory; in the simulator, or on a robot behind FRI 1.0 and a Net F/T box
// (--robot fri://..., --ft netft://..., docs/fri.md).
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "task/contact_task.hpp"

namespace hfpc::app {

struct RunOptions {
  std::filesystem::path scenario_file;
  std::optional<std::filesystem::path> out_dir;  ///< default runs/<scenario name>
  std::vector<std::string> overrides;            ///< --set KEY=VALUE
  std::optional<std::uint64_t> seed;
  task::ControlMode controller = task::ControlMode::hybrid;
  std::optional<std::filesystem::path> calibration_file;  ///< skips the calibration run
  /// fri://HOST:PORT: drive the robot behind FRI (HOST:PORT where this PC receives the KRC's measurements);
  /// unset: the in-process simulator. Needs ft_url and a calibration file.
  std::optional<std::string> robot_url;
  std::optional<std::string> ft_url;     ///< netft://HOST[:PORT] of the Net F/T box (port 49152 by default)
  double ft_counts_per_N = 1'000'000.0;  ///< the box's calibration page
  double ft_counts_per_Nm = 1'000'000.0;
  bool render = false;
  bool quiet = false;
  bool figures = true;
};

/// Exit codes: 0 the run finished (see summary.json for success), 2 bad input (nothing written), 1 failure.
int run_scenario(const RunOptions& options);

/// Set by the SIGINT handler: the running scenario stops safely and writes its outputs.
extern std::atomic<bool> g_interrupt_requested;

}  // namespace hfpc::app
