// SPDX-License-Identifier: Apache-2.0
#pragma once
// What `hfpc sweep` reads back from each run's summary.json, and the sweep.csv and sweep.json it writes from them.
// Internal to app.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/sweep.hpp"

namespace hfpc::app {

/// A drawn value as the sweep writes it (the --set argument, sweep.csv): 6 significant digits.
std::string format_value(double value);

/// What one run left behind, reduced to the sweep's columns.
struct RunResult {
  int index = 0;
  std::uint64_t seed = 0;
  std::vector<double> values;
  int exit_code = -1;  ///< the process's; -1 killed by a signal
  bool has_summary = false;
  bool success = false;
  bool aborted = false;
  std::string abort_reason;
  double force_error_max_abs_N = NAN;
  double force_error_rms_N = NAN;
  double true_error_max_abs_N = NAN;
  double peak_N = NAN;
  double position_rms_mm = NAN;
  double position_max_mm = NAN;
  double orientation_max_deg = NAN;
  double displacement_m = NAN;
  double overhang_m = NAN;
  double realtime_factor = NAN;
  double max_abs_torque_ratio = NAN;
  std::optional<bool> nan_torque;
  double safety_limit_N = NAN;
  std::optional<bool> unsafe;         ///< empty: some safety field is missing and the known ones are all fine
  double min_link_clearance_m = NAN;  ///< safety.min_link_clearance_m (ground truth)
  double link_contacts = NAN;         ///< safety.link_contacts: cycles with a link contact
  std::string closest_link;
  std::optional<bool> grasp_success;  ///< summary.json "grasp" (issue 12); empty: the run had no grasp
  double grasp_lift_m = NAN;
  double grasp_hold_slip_m = NAN;
  std::string grasp_reason;
};

/// A run that ran its task and wrote its summary: succeeded (0), failed its criteria or stopped safely (1), or
/// interrupted after its safe stop (130). Anything else (bad input, a crash, a signal) is a failed run.
bool finished_run(const RunResult& r);

/// Fills r from the run's summary.json (left as it is when the file is missing or unreadable).
void read_summary(const std::filesystem::path& file, RunResult& r);

/// sweep.csv: one row per run, its drawn values and its figures.
std::string sweep_csv(const std::vector<VaryRange>& ranges, const std::vector<RunResult>& results);

/// sweep.json: the counts, the success rate and the figures' distributions over the runs.
nlohmann::json sweep_json(const SweepOptions& options, const std::string& scenario_name,
                          const std::vector<VaryRange>& ranges, const std::vector<RunResult>& results,
                          const std::filesystem::path& calibration, bool interrupted);

}  // namespace hfpc::app
