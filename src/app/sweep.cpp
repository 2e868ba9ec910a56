// SPDX-License-Identifier: Apache-2.0
#include "app/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli_checks.hpp"
#include "app/data_dir.hpp"
#include "app/exit_codes.hpp"
#include "app/payload_io.hpp"
#include "app/run_scenario.hpp"
#include "app/run_summary.hpp"
#include "app/scenario.hpp"
#include "app/scenario_params.hpp"
#include "app/sim_calibration.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration_file.hpp"
#include "io/config.hpp"
#include "io/json_summary.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "sim/simulated_robot.hpp"

extern char** environ;

namespace hfpc::app {
namespace {

using json = nlohmann::json;

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string run_name(int index) {
  char text[16];
  std::snprintf(text, sizeof text, "run_%04d", index);
  return text;
}

std::vector<std::string> with_values(std::vector<std::string> overrides, const std::vector<VaryRange>& ranges,
                                     const std::vector<double>& values) {
  for (std::size_t k = 0; k < ranges.size(); ++k) overrides.push_back(ranges[k].key + "=" + format_value(values[k]));
  return overrides;
}

// Checks every range against the scenario's own bounds before anything runs (both ends must load); whether a key
// takes only whole numbers (the draws are then rounded) comes from its declaration (scenario_params.cpp).
Scenario check_ranges(const SweepOptions& options, std::vector<VaryRange>& ranges, const model::RobotModel& model) {
  Scenario base = load_scenario(options.scenario_file, options.overrides, model);
  for (VaryRange& range : ranges) {
    const auto load_with = [&](double value) {
      std::vector<std::string> overrides = options.overrides;
      overrides.push_back(range.key + "=" + format_value(value));
      load_scenario(options.scenario_file, overrides, model);
    };
    try {
      load_with(range.lo);
      load_with(range.hi);
    } catch (const io::ConfigError& e) {
      throw io::ConfigError("--vary " + range.key + "=" + format_value(range.lo) + ":" + format_value(range.hi) + ": " +
                            e.what());
    }
    range.integer = scenario_param_is_integer(range.key);
  }
  return base;
}

// A small progress bar of its own: runs done out of N, failures, and the time left.
class SweepProgress {
 public:
  SweepProgress(int total, bool enabled) : total_(total), enabled_(enabled && ::isatty(STDERR_FILENO) != 0) {}
  void update(int done, int failed) {
    if (!enabled_) return;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    const int width = 30;
    const int filled = total_ > 0 ? width * done / total_ : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    char text[160];
    if (done > 0) {
      const double left_s = elapsed_s / done * (total_ - done);
      std::snprintf(text, sizeof text, "\r[%s] %d / %d runs  %d failed  %.0f s left   ", bar.c_str(), done, total_,
                    failed, left_s);
    } else {
      std::snprintf(text, sizeof text, "\r[%s] %d / %d runs   ", bar.c_str(), done, total_);
    }
    std::fputs(text, stderr);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fputs("\n", stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool enabled_;
  Clock::time_point start_ = Clock::now();
};

pid_t spawn_run(const std::vector<std::string>& args, const std::filesystem::path& log_path) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("sweep: cannot start a run: " + std::string(std::strerror(error)));
  return pid;
}

// What one run left behind, reduced to the sweep's columns.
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
};

/// A run that ran its task and wrote its summary: succeeded (0), failed its criteria or stopped safely (1), or
/// interrupted after its safe stop (130). Anything else (bad input, a crash, a signal) is a failed run.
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
  // The run's own verdict, by the same rule (older summaries lack some figures: then unknown unless already unsafe).
  r.unsafe = unsafe_verdict(r.nan_torque, r.max_abs_torque_ratio, r.peak_N, r.safety_limit_N, r.aborted);
}

std::string csv_number(double value) { return std::isfinite(value) ? format_value(value) : ""; }

std::string csv_text(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string tri_state(const std::optional<bool>& value) { return value ? (*value ? "true" : "false") : "unknown"; }

std::string sweep_csv(const std::vector<VaryRange>& ranges, const std::vector<RunResult>& results) {
  std::ostringstream csv;
  csv << "run,seed";
  for (const VaryRange& r : ranges) csv << "," << r.key;
  csv << ",exit_code,success,aborted,abort_reason,force_error_max_abs_N,force_error_rms_N,true_error_max_abs_N,"
         "peak_N,position_rms_mm,position_max_mm,orientation_max_deg,displacement_m,overhang_m,realtime_factor,"
         "max_abs_torque_ratio,nan_torque,safety_limit_N,unsafe,min_link_clearance_m,link_contacts,closest_link\n";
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
        << "\n";
  }
  return csv.str();
}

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

json sweep_json(const SweepOptions& options, const std::string& scenario_name, const std::vector<VaryRange>& ranges,
                const std::vector<RunResult>& results, const std::filesystem::path& calibration, bool interrupted) {
  int finished = 0, succeeded = 0, aborted = 0, unsafe = 0, unknown = 0, failed = 0;
  double peak_not_aborted_N = NAN;
  double min_clearance_m = NAN;  // the smallest true link clearance over all runs, its run and link
  int min_clearance_run = -1;
  std::string min_clearance_link;
  int runs_with_link_contact = 0;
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
  };
}

// Calibrates once on the base scenario (the drawn values are not applied: the hand hangs free, and a varied
// true payload is then exactly a payload estimate that is off), as `hfpc run` would before its task.
std::filesystem::path calibrate_once(const Scenario& base, const std::filesystem::path& dir,
                                     const model::RobotModel& model, bool quiet) {
  sim::WorldConfig world = base.world;
  world.urdf_path = robot_urdf_path().string();
  sim::SimulatedRobot robot(world);
  robot.reset(base.initial_q_rad);
  robot.ft_bias();
  const task::CalibrationTaskConfig calibration = planned_calibration(base, model);
  if (!quiet)
    std::cerr << "hfpc sweep: calibrating the F/T payload once (" << calibration.poses_rad.size() << " poses)\n";
  const SimCalibrationResult cal = calibrate_in_simulation(robot, model, calibration, true);
  io::write_calibration_files(dir,
                              to_record(cal.identification, "sweep calibration, seed " + std::to_string(world.seed)));
  return dir / "calibration.yaml";
}

bool is_run_dir_name(const std::string& name) {
  return name.size() == 8 && name.rfind("run_", 0) == 0 &&
         std::all_of(name.begin() + 4, name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// Removes an earlier sweep's outputs from out_dir: sweep.csv, sweep.json, the calibration folder's files and
/// every run_NNNN folder's (run.log included), each folder itself once empty. Foreign files are left alone, with
/// a warning.
void clear_earlier_sweep(const std::filesystem::path& out_dir, bool quiet) {
  std::vector<std::string> run_names = run_output_names();
  run_names.push_back("run.log");
  std::vector<std::filesystem::path> foreign;
  const auto clear_folder = [&](const std::filesystem::path& dir, const std::vector<std::string>& names) {
    const io::ClearedOutputs cleared = io::clear_outputs(dir, names);
    foreign.insert(foreign.end(), cleared.foreign.begin(), cleared.foreign.end());
    std::error_code ec;
    if (std::filesystem::is_empty(dir, ec) && !ec) std::filesystem::remove(dir, ec);
  };
  std::error_code ec;
  if (!std::filesystem::is_directory(out_dir, ec)) return;
  std::vector<std::filesystem::path> run_dirs;
  for (const std::filesystem::directory_entry& entry : std::filesystem::directory_iterator(out_dir))
    if (entry.is_directory() && is_run_dir_name(entry.path().filename().string())) run_dirs.push_back(entry.path());
  for (const std::filesystem::path& dir : run_dirs) clear_folder(dir, run_names);
  clear_folder(out_dir / "calibration", {"calibration.yaml", "calibration.json"});
  std::vector<std::string> known = {"calibration"};
  for (const std::filesystem::path& dir : run_dirs) known.push_back(dir.filename().string());
  const io::ClearedOutputs top = io::clear_outputs(out_dir, {"sweep.csv", "sweep.json"}, known);
  foreign.insert(foreign.end(), top.foreign.begin(), top.foreign.end());
  if (quiet) return;
  for (const std::filesystem::path& p : foreign)
    std::cerr << "hfpc sweep: warning: " << p.string() << " is not an hfpc output; left alone\n";
}

}  // namespace

VaryRange parse_vary(std::string_view text) {
  const auto fail = [&](const std::string& why) -> VaryRange {
    throw io::ConfigError("--vary " + std::string(text) + ": " + why + " (expected KEY=LO:HI, e.g. " +
                          "world.table.friction=0.2:0.6)");
  };
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) return fail("missing KEY=");
  const std::string range(text.substr(equals + 1));
  const std::size_t colon = range.find(':');
  if (colon == std::string::npos) return fail("missing ':' between LO and HI");
  const auto number = [&](const std::string& s, const char* what) {
    char* end = nullptr;
    const double value = s.empty() ? NAN : std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(value))
      fail(std::string(what) + " '" + s + "' is not a finite number");
    return value;
  };
  VaryRange r;
  r.key = std::string(text.substr(0, equals));
  r.lo = number(range.substr(0, colon), "LO");
  r.hi = number(range.substr(colon + 1), "HI");
  if (r.lo > r.hi) return fail("LO is greater than HI");
  return r;
}

std::vector<double> draw_values(const std::vector<VaryRange>& ranges, std::uint64_t seed, int run_index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(run_index)};
  std::mt19937_64 generator(seq);
  std::vector<double> values;
  for (const VaryRange& r : ranges) {
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(generator);
    double value = r.lo + u * (r.hi - r.lo);
    value = r.integer ? std::clamp(std::floor(r.lo + u * (r.hi - r.lo + 1.0)), r.lo, r.hi)
                      : std::strtod(format_value(value).c_str(), nullptr);
    values.push_back(value);
  }
  return values;
}

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Monte Carlo sweep: N runs of a scenario with keys drawn uniformly in ranges, one `hfpc run` process each, "
      "in parallel; writes DIR/sweep.csv (one row per run) and DIR/sweep.json (success rate, aborts, unsafe runs, "
      "force error and peak statistics)");
  cmd->add_option("scenario", options.scenario_file, "Scenario file (scenarios/*.yaml)")->required();
  cmd->add_option("--n", options.runs, "Number of runs")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--vary", options.vary,
                  "KEY=LO:HI: draw the scenario key (dotted path, as for --set) uniformly in [LO, HI] for each run "
                  "(repeatable), e.g. --vary world.table.height_offset_m=-0.02:0.02");
  cmd->add_option("--jobs", options.jobs, "Runs side by side (default: one per core)")->check(CLI::Range(1, 1024));
  cmd->add_option("--seed", options.seed, "Seed of the draws; run i gets the sensor seed SEED + i")
      ->capture_default_str()
      ->check(seed_range());
  cmd->add_option("--out", options.out_dir, "Output directory (default runs/sweep_<scenario name>)");
  cmd->add_option("--controller", options.controller, "hybrid | report | position, passed to every run")
      ->check(CLI::IsMember({"hybrid", "report", "position"}))
      ->capture_default_str();
  cmd->add_option("--set", options.overrides, "Override a scenario key in every run (repeatable)");
  cmd->add_option("--calibration", options.calibration_file,
                  "calibration.yaml for every run (default: calibrate once first, into DIR/calibration)");
  cmd->add_option("--log", options.log,
                  "Each run's log.csv: none, decimate:N (every Nth cycle) or full (8 MB a run); the metrics always "
                  "come from every cycle")
      ->capture_default_str();
  cmd->add_flag("--quiet", options.quiet, "No progress bar and no summary");
  return cmd;
}

int run_sweep(const SweepOptions& options) {
  // Everything is checked before anything is written or run.
  if (options.runs < 1) throw io::ConfigError("--n: at least one run");
  const RunLogMode log_mode = parse_run_log_mode(options.log);
  const io::ParamSpec* seed_spec = find_scenario_param("world.seed");
  if (seed_spec != nullptr && static_cast<double>(options.seed) + options.runs - 1 > seed_spec->hi)
    throw io::ConfigError("--seed " + std::to_string(options.seed) + " with --n " + std::to_string(options.runs) +
                          ": the last run's seed would pass world.seed's bound " + bound_text(*seed_spec));
  std::vector<VaryRange> ranges;
  for (const std::string& v : options.vary) ranges.push_back(parse_vary(v));
  for (std::size_t a = 0; a < ranges.size(); ++a)
    for (std::size_t b = a + 1; b < ranges.size(); ++b)
      if (ranges[a].key == ranges[b].key) throw io::ConfigError("--vary " + ranges[a].key + ": given twice");
  const model::RobotModel model = model::RobotModel::from_urdf_file(robot_urdf_path());
  const Scenario base = check_ranges(options, ranges, model);
  if (options.calibration_file) {
    try {
      io::read_calibration_yaml(*options.calibration_file);
    } catch (const io::CalibrationFileError& e) {
      throw io::ConfigError(e.what());
    }
  }
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / ("sweep_" + base.name);
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  clear_earlier_sweep(out_dir, options.quiet);
  io::OutputDir out(out_dir);
  std::filesystem::path calibration;
  if (options.calibration_file) {
    calibration = std::filesystem::absolute(*options.calibration_file);
  } else if (!base.calibration_file.empty()) {
    calibration = std::filesystem::absolute(base.calibration_file);
  } else {
    try {
      calibration = calibrate_once(base, out_dir / "calibration", model, options.quiet);
    } catch (const std::exception& e) {
      std::cerr << "hfpc sweep: calibration failed: " << e.what() << "\n";
      return 1;
    }
  }

  std::vector<RunResult> results(static_cast<std::size_t>(options.runs));
  std::map<pid_t, int> running;
  SweepProgress progress(options.runs, !options.quiet);
  int next = 0, done = 0, failed = 0;
  bool interrupted = false;
  const auto reap_one = [&] {
    int status = 0;
    pid_t pid = -1;
    do {
      pid = ::waitpid(-1, &status, 0);
    } while (pid < 0 && errno == EINTR);
    const auto it = running.find(pid);
    if (pid < 0 || it == running.end()) {
      running.clear();  // nothing of ours left
      return;
    }
    RunResult& r = results[static_cast<std::size_t>(it->second)];
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::filesystem::path run_dir = out_dir / run_name(r.index);
    read_summary(run_dir / "summary.json", r);
    std::error_code ec;
    if (std::filesystem::is_empty(run_dir / "run.log", ec) && !ec) std::filesystem::remove(run_dir / "run.log", ec);
    if (!finished_run(r)) ++failed;
    running.erase(it);
    ++done;
    progress.update(done, failed);
  };
  progress.update(0, 0);
  while (next < options.runs || !running.empty()) {
    interrupted = interrupted || g_interrupt_requested.load();
    if (next < options.runs && !interrupted && static_cast<int>(running.size()) < jobs) {
      RunResult& r = results[static_cast<std::size_t>(next)];
      r.index = next;
      r.seed = options.seed + static_cast<std::uint64_t>(next);
      r.values = draw_values(ranges, options.seed, next);
      const std::filesystem::path run_dir = out_dir / run_name(next);
      std::filesystem::create_directories(run_dir);
      std::vector<std::string> args = {"hfpc",
                                       "run",
                                       options.scenario_file.string(),
                                       "--out",
                                       run_dir.string(),
                                       "--seed",
                                       std::to_string(r.seed),
                                       "--controller",
                                       options.controller,
                                       "--calibration",
                                       calibration.string(),
                                       "--quiet",
                                       "--no-figures",
                                       "--log",
                                       log_mode.text()};
      for (const std::string& o : with_values(options.overrides, ranges, r.values)) {
        args.push_back("--set");
        args.push_back(o);
      }
      running[spawn_run(args, run_dir / "run.log")] = next;
      ++next;
    } else {
      reap_one();
    }
    if (interrupted && next < options.runs && running.empty()) break;
  }
  progress.finish();
  results.resize(static_cast<std::size_t>(next));

  out.write_text("sweep.csv", sweep_csv(ranges, results));
  const json summary = sweep_json(options, base.name, ranges, results, calibration, interrupted);
  io::write_json_atomic(out.file("sweep.json"), summary);
  if (!options.quiet) {
    std::cerr << "hfpc sweep: " << summary["runs"] << " runs, success rate " << summary["success_rate"] << ", "
              << summary["aborted"] << " aborted, " << summary["unsafe"] << " unsafe, " << summary["failed_runs"]
              << " failed; peak force max " << summary["peak_N"]["max"] << " N\n";
    if (!summary["safety_fields_missing"].empty())
      std::cerr << "hfpc sweep: the runs' summary.json lack " << summary["safety_fields_missing"].dump()
                << ": unsafe is unknown for " << summary["unsafe_unknown"] << " runs\n";
    if (interrupted) std::cerr << "hfpc sweep: interrupted after " << next << " of " << options.runs << " runs\n";
    std::cerr << "hfpc sweep: results in " << out_dir.string() << "/sweep.csv and sweep.json\n";
  }
  if (interrupted) return kExitInterrupted;
  return failed > 0 ? kExitFailed : kExitSuccess;
}

}  // namespace hfpc::app
