// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc calibrate`: F/T payload identification (report section 4.3) on the simulated robot, on a robot behind FRI
// 1.0 and a Net F/T box (--robot, docs/fri.md), or from a CSV of recorded readings.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/fri_link.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

struct CalibrateOptions {
  std::filesystem::path out_dir = "runs/calibration";
  /// A scenario: its calibration.* keys (with --set), its world (in simulation, from initial_q_rad) or, with
  /// --robot, its control period and supervisor.* limits. Unset: the simulator's default world from the
  /// calibration home, with pose_set, pose_count and samples_per_pose below.
  std::optional<std::filesystem::path> scenario_file;
  std::vector<std::string> overrides;     ///< --set KEY=VALUE, with a scenario only
  std::optional<RemoteLinkOptions> link;  ///< --robot fri://... --ft netft://...: calibrate the robot behind FRI
  std::string poses_file;                 ///< non-empty: the poses of this file instead of pose_set
  std::string pose_set = "optimal";       ///< "optimal" | "report60" (sensing::CalibrationPoseSet)
  int pose_count = sensing::kDefaultOptimalPoseCount;  ///< poses of pose_set (report60: its first pose_count)
  std::string csv_file;                                ///< non-empty: offline identification from recorded readings
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> scenario_seed;  ///< --seed given: world.seed of the scenario
  int samples_per_pose = 50;
  bool pose_options_given = false;  ///< --pose-set, --pose-count or --samples on the command line
  bool quiet = false;
};

/// Exit codes: 0 identified and written, 1 identification failed or the run stopped (supervisor, lost link), 2 bad
/// input, 130 SIGINT (after the safe stop). calibration.yaml/json of an earlier run in out_dir are removed before
/// the run starts, so that a failed run leaves neither a stale nor a half-written file.
int run_calibrate(const CalibrateOptions& options);

}  // namespace hfpc::app
