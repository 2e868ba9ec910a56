// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc run`: one scenario, from F/T calibration to retreat, with log.csv, summary.json and figures written
// atomically into the output directory; in the simulator, or on a robot behind FRI 1.0 and a Net F/T box
// (--robot fri://..., --ft netft://..., docs/fri.md).
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "app/run_log.hpp"
#include "task/contact_task.hpp"

namespace hfpc::sim {
class SimulatedRobot;
}

namespace hfpc::app {

class ScenarioCycle;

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
  /// --video FILE.mp4: 30 frames per simulated second, 1280x720 (app/run_video.hpp); needs ffmpeg and the
  /// simulator.
  std::optional<std::filesystem::path> video;
  /// Called once before the loop with its cycle and the simulated world (`hfpc view` attaches its window here).
  std::function<void(ScenarioCycle&, const sim::SimulatedRobot&)> watch;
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
