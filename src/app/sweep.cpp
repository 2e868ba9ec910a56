// SPDX-License-Identifier: Apache-2.0
#include "app/sweep.hpp"
#include "app/arm_file.hpp"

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
#include "app/sweep_process.hpp"
#include "app/sweep_results.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration_file.hpp"
#include "io/config.hpp"
#include "io/json_summary.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {
namespace {

using json = nlohmann::json;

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

// Calibrates once on the base scenario (the drawn values are not applied: the hand hangs free, and a varied
// true payload is then exactly a payload estimate that is off), as `hfpc run` would before its task.
std::filesystem::path calibrate_once(const Scenario& base, const std::filesystem::path& dir,
                                     const model::RobotModel& model, bool quiet) {
  sim::WorldConfig world = base.world;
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

namespace {

/// Checks every option and range before anything is written or run (bad input: io::ConfigError); the base
/// scenario.
Scenario check_sweep(const SweepOptions& options, std::vector<VaryRange>& ranges, const model::RobotModel& model) {
  if (options.runs < 1) throw io::ConfigError("--n: at least one run");
  parse_run_log_mode(options.log);
  const io::ParamSpec* seed_spec = find_scenario_param("world.seed");
  if (seed_spec != nullptr && static_cast<double>(options.seed) + options.runs - 1 > seed_spec->hi)
    throw io::ConfigError("--seed " + std::to_string(options.seed) + " with --n " + std::to_string(options.runs) +
                          ": the last run's seed would pass world.seed's bound " + bound_text(*seed_spec));
  for (const std::string& v : options.vary) ranges.push_back(parse_vary(v));
  for (std::size_t a = 0; a < ranges.size(); ++a)
    for (std::size_t b = a + 1; b < ranges.size(); ++b)
      if (ranges[a].key == ranges[b].key) throw io::ConfigError("--vary " + ranges[a].key + ": given twice");
  Scenario base = check_ranges(options, ranges, model);
  if (options.calibration_file) {
    try {
      io::read_calibration_yaml(*options.calibration_file);
    } catch (const io::CalibrationFileError& e) {
      throw io::ConfigError(e.what());
    }
  }
  return base;
}

/// The calibration every run uses: --calibration, the scenario's calibration.file, or one made now on the base
/// scenario (empty when that fails, after saying why).
std::filesystem::path sweep_calibration(const SweepOptions& options, const Scenario& base,
                                        const std::filesystem::path& out_dir, const model::RobotModel& model) {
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
      return {};
    }
  }

  return calibration;
}

/// The command line of run `r`: `hfpc run` on the scenario with the drawn values as --set overrides.
std::vector<std::string> run_arguments(const SweepOptions& options, const RunResult& r,
                                       const std::filesystem::path& run_dir, const std::filesystem::path& calibration,
                                       const std::vector<VaryRange>& ranges, const RunLogMode& log_mode) {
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
  for (const std::string& o : with_values(options.overrides, ranges, r.values)) {
    args.push_back("--set");
    args.push_back(o);
  }
  return args;
}

void print_sweep_result(const nlohmann::json& summary, int runs_started, int runs, bool interrupted,
                        const std::filesystem::path& out_dir) {
  std::cerr << "hfpc sweep: " << summary["runs"] << " runs, success rate " << summary["success_rate"] << ", "
            << summary["aborted"] << " aborted, " << summary["unsafe"] << " unsafe, " << summary["failed_runs"]
            << " failed; peak force max " << summary["peak_N"]["max"] << " N\n";
  if (!summary["safety_fields_missing"].empty())
    std::cerr << "hfpc sweep: the runs' summary.json lack " << summary["safety_fields_missing"].dump()
              << ": unsafe is unknown for " << summary["unsafe_unknown"] << " runs\n";
  if (interrupted) std::cerr << "hfpc sweep: interrupted after " << runs_started << " of " << runs << " runs\n";
  std::cerr << "hfpc sweep: results in " << out_dir.string() << "/sweep.csv and sweep.json\n";
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  std::vector<VaryRange> ranges;
  const model::RobotModel model = load_scenario_arm(options.scenario_file, options.overrides).model;
  const Scenario base = check_sweep(options, ranges, model);
  const RunLogMode log_mode = parse_run_log_mode(options.log);
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / ("sweep_" + base.name);
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  clear_earlier_sweep(out_dir, options.quiet);
  io::OutputDir out(out_dir);
  const std::filesystem::path calibration = sweep_calibration(options, base, out_dir, model);
  if (calibration.empty()) return kExitFailed;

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
      running[spawn_run(run_arguments(options, r, run_dir, calibration, ranges, log_mode), run_dir / "run.log")] = next;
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
  if (!options.quiet) print_sweep_result(summary, next, options.runs, interrupted, out_dir);
  if (interrupted) return kExitInterrupted;
  return failed > 0 ? kExitFailed : kExitSuccess;
}

}  // namespace hfpc::app
