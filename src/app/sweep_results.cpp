// SPDX-License-Identifier: Apache-2.0
#include "app/sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "app/exit_codes.hpp"
#include "app/run_summary.hpp"
#include "io/atomic_file.hpp"
#include "io/json_summary.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"

namespace hfpc::app {

using json = nlohmann::json;

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

bool finished_run(const RunResult& r) {
  return r.has_summary &&
         (r.exit_code == kExitSuccess || r.exit_code == kExitFailed || r.exit_code == kExitInterrupted);
}

void read_summary(const std::filesystem::path& file, RunResult& r) {
  RunSummary s;
  try {
    s = read_run_summary(file);
  } catch (const io::OutputError&) {
    return;
  }
  r.has_summary = true;
  r.success = s.success;
  r.aborted = s.aborted;
  if (s.abort_reason) r.abort_reason = *s.abort_reason;
  const double e_min = s.force.error_min_N;
  const double e_max = s.force.error_max_N;
  r.force_error_max_abs_N = std::max(std::abs(e_min), std::abs(e_max));
  if (std::isnan(e_min) || std::isnan(e_max)) r.force_error_max_abs_N = NAN;
  r.force_error_rms_N = s.force.error_rms_N;
  r.true_error_max_abs_N = std::max(std::abs(s.force.true_error_min_N), std::abs(s.force.true_error_max_N));
  r.peak_N = s.force.peak_N;
  r.position_rms_mm = s.tracking.position_rms_mm;
  r.position_max_mm = s.tracking.position_max_mm;
  r.orientation_max_deg = s.tracking.orientation_max_deg;
  r.displacement_m = s.object.displacement_m;
  r.overhang_m = s.object.overhang_m.value_or(NAN);
  r.realtime_factor = s.realtime_factor;
  r.max_abs_torque_ratio = s.safety.max_abs_torque_ratio;
  r.safety_limit_N = s.safety.safety_limit_N;
  if (s.has("safety.nan_torque")) r.nan_torque = s.safety.nan_torque;
  r.min_link_clearance_m = s.safety.min_link_clearance_m;
  if (s.has("safety.link_contacts")) r.link_contacts = static_cast<double>(s.safety.link_contacts);
  if (s.safety.closest_link) r.closest_link = *s.safety.closest_link;
  if (s.grasp) {
    r.grasp_success = s.grasp->success;
    r.grasp_lift_m = s.grasp->lift_m;
    r.grasp_hold_slip_m = s.grasp->hold_slip_m;
    r.grasp_reason = s.grasp->reason.value_or("");
  }
  // The run's own verdict, by the same rule (older summaries lack some figures: then unknown unless already unsafe).
  r.unsafe = unsafe_verdict(r.nan_torque, r.max_abs_torque_ratio, r.peak_N, r.safety_limit_N, r.aborted);
}

namespace {

std::string csv_number(double value) { return std::isfinite(value) ? format_value(value) : ""; }

std::string csv_text(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string tri_state(const std::optional<bool>& value) { return value ? (*value ? "true" : "false") : "unknown"; }

json distribution(const std::vector<RunResult>& results, double RunResult::*field) {
  std::vector<double> values;
  for (const RunResult& r : results)
    if (std::isfinite(r.*field)) values.push_back(r.*field);
  if (values.empty()) return {{"median", nullptr}, {"p95", nullptr}, {"max", nullptr}, {"count", 0}};
  return {{"median", io::percentile(values, 50.0)},
          {"p95", io::percentile(values, 95.0)},
          {"max", *std::max_element(values.begin(), values.end())},
          {"count", values.size()}};
}

}  // namespace

std::string sweep_csv(const std::vector<VaryRange>& ranges, const std::vector<RunResult>& results) {
  std::ostringstream csv;
  csv << "run,seed";
  for (const VaryRange& r : ranges) csv << "," << r.key;
  csv << ",exit_code,success,aborted,abort_reason,force_error_max_abs_N,force_error_rms_N,true_error_max_abs_N,"
         "peak_N,position_rms_mm,position_max_mm,orientation_max_deg,displacement_m,overhang_m,realtime_factor,"
         "max_abs_torque_ratio,nan_torque,safety_limit_N,unsafe,min_link_clearance_m,link_contacts,closest_link,"
         "grasp_success,grasp_lift_m,grasp_hold_slip_m,grasp_reason\n";
  for (const RunResult& r : results) {
    csv << r.index << "," << r.seed;
    for (double v : r.values) csv << "," << format_value(v);
    csv << "," << r.exit_code << "," << (r.success ? "true" : "false") << "," << (r.aborted ? "true" : "false") << ","
        << csv_text(r.abort_reason) << "," << csv_number(r.force_error_max_abs_N) << ","
        << csv_number(r.force_error_rms_N) << "," << csv_number(r.true_error_max_abs_N) << "," << csv_number(r.peak_N)
        << "," << csv_number(r.position_rms_mm) << "," << csv_number(r.position_max_mm) << ","
        << csv_number(r.orientation_max_deg) << "," << csv_number(r.displacement_m) << "," << csv_number(r.overhang_m)
        << "," << csv_number(r.realtime_factor) << "," << csv_number(r.max_abs_torque_ratio) << ","
        << tri_state(r.nan_torque) << "," << csv_number(r.safety_limit_N) << "," << tri_state(r.unsafe) << ","
        << csv_number(r.min_link_clearance_m) << "," << csv_number(r.link_contacts) << "," << csv_text(r.closest_link)
        << "," << (r.grasp_success ? (*r.grasp_success ? "true" : "false") : "") << "," << csv_number(r.grasp_lift_m)
        << "," << csv_number(r.grasp_hold_slip_m) << "," << csv_text(r.grasp_reason) << "\n";
  }
  return csv.str();
}

json sweep_json(const SweepOptions& options, const std::string& scenario_name, const std::vector<VaryRange>& ranges,
                const std::vector<RunResult>& results, const std::filesystem::path& calibration, bool interrupted) {
  int finished = 0, succeeded = 0, aborted = 0, unsafe = 0, unknown = 0, failed = 0;
  double peak_not_aborted_N = NAN;
  double min_clearance_m = NAN;  // the smallest true link clearance over all runs, its run and link
  int min_clearance_run = -1;
  std::string min_clearance_link;
  int runs_with_link_contact = 0;
  int grasps = 0, grasps_succeeded = 0;  // runs with a grasp (issue 12), and those whose grasp succeeded
  std::set<std::string> missing;
  for (const RunResult& r : results) {
    if (!finished_run(r)) {
      ++failed;
      continue;
    }
    ++finished;
    succeeded += r.success ? 1 : 0;
    aborted += r.aborted ? 1 : 0;
    if (r.unsafe.value_or(false)) ++unsafe;
    if (!r.unsafe) ++unknown;
    if (!r.aborted && std::isfinite(r.peak_N))
      peak_not_aborted_N = std::isnan(peak_not_aborted_N) ? r.peak_N : std::max(peak_not_aborted_N, r.peak_N);
    if (std::isnan(r.max_abs_torque_ratio)) missing.insert("safety.max_abs_torque_ratio");
    if (!r.nan_torque) missing.insert("safety.nan_torque");
    if (std::isnan(r.safety_limit_N)) missing.insert("safety.safety_limit_N");
    if (std::isfinite(r.min_link_clearance_m) &&
        (std::isnan(min_clearance_m) || r.min_link_clearance_m < min_clearance_m)) {
      min_clearance_m = r.min_link_clearance_m;
      min_clearance_run = r.index;
      min_clearance_link = r.closest_link;
    }
    if (std::isfinite(r.link_contacts) && r.link_contacts > 0) ++runs_with_link_contact;
    if (r.grasp_success) ++grasps;
    if (r.grasp_success.value_or(false)) ++grasps_succeeded;
  }
  json vary = json::array();
  for (const VaryRange& r : ranges)
    vary.push_back({{"key", r.key}, {"lo", r.lo}, {"hi", r.hi}, {"integer", r.integer}});
  return {
      {"hfpc", io::hfpc_version_json()},
      {"scenario", scenario_name},
      {"scenario_file", options.scenario_file.string()},
      {"controller", options.controller},
      {"seed", options.seed},
      {"vary", vary},
      {"overrides", options.overrides},
      {"calibration_file", calibration.string()},
      {"requested_runs", options.runs},
      {"interrupted", interrupted},
      {"runs", finished},
      {"failed_runs", failed},
      {"success_rate", finished > 0 ? json(static_cast<double>(succeeded) / finished) : json(nullptr)},
      {"succeeded", succeeded},
      {"aborted", aborted},
      {"unsafe", unsafe},
      {"unsafe_unknown", unknown},
      {"safety_fields_missing", missing},
      {"force_error_max_abs_N", distribution(results, &RunResult::force_error_max_abs_N)},
      {"peak_N", distribution(results, &RunResult::peak_N)},
      {"peak_N_max_not_aborted", io::number_or_null(peak_not_aborted_N)},
      {"true_error_max_abs_N", distribution(results, &RunResult::true_error_max_abs_N)},
      {"position_max_mm", distribution(results, &RunResult::position_max_mm)},
      {"min_link_clearance_m", io::number_or_null(min_clearance_m)},
      {"min_link_clearance_run", min_clearance_run >= 0 ? json(min_clearance_run) : json(nullptr)},
      {"min_link_clearance_link", min_clearance_link.empty() ? json(nullptr) : json(min_clearance_link)},
      {"runs_with_link_contact", runs_with_link_contact},
      {"grasp_runs", grasps},
      {"grasp_succeeded", grasps_succeeded},
  };
}

}  // namespace hfpc::app
