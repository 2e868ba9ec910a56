// SPDX-License-Identifier: Apache-2.0
#include "app/replay.hpp"
#include "app/arm_file.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "app/data_dir.hpp"
#include "app/exit_codes.hpp"
#include "app/run_video.hpp"
#include "app/scenario.hpp"
#include "io/config.hpp"
#include "io/json_summary.hpp"
#include "model/robot_model.hpp"
#include "sim/logged_state.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {

CLI::App* add_replay_command(CLI::App& app, ReplayOptions& options) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Re-render a finished run from its folder (scenario.resolved.yaml and log.csv): joint positions, the object, "
      "the button and the pad as logged; the hand's fingers are not logged and stay open");
  cmd->add_option("run_dir", options.run_dir, "The run's output folder (hfpc run --out)")->required();
  cmd->add_option("--video", options.video,
                  "FILE.mp4: 1280x720, 30 frames per simulated second (one per row when log.csv has fewer), a "
                  "camera that follows the palm, contact-force arrows, the force and its set point; needs ffmpeg")
      ->required();
  cmd->add_flag("--quiet", options.quiet, "No message");
  return cmd;
}

namespace {

/// log.csv read column by column (the phase as text, everything else as numbers).
struct LoggedRun {
  std::vector<std::string> phase;
  std::unordered_map<std::string, std::vector<double>> columns;
  const std::vector<double>* column(const std::string& name) const {
    const auto it = columns.find(name);
    return it == columns.end() ? nullptr : &it->second;
  }
};

LoggedRun read_log(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) throw io::ConfigError(csv.string() + ": cannot read the log's header");
  std::vector<std::string> names;
  for (std::stringstream fields(line); std::getline(fields, line, ',');) names.push_back(line);
  LoggedRun run;
  std::vector<std::vector<double>*> targets;
  for (const std::string& n : names) targets.push_back(n == "phase" ? nullptr : &run.columns[n]);
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    std::stringstream fields(line);
    std::string field;
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (!std::getline(fields, field, ','))
        throw io::ConfigError(csv.string() + ":" + std::to_string(row) + ": fewer fields than the header has");
      if (targets[k] == nullptr) {
        run.phase.push_back(field);
        continue;
      }
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end == field.c_str())
        throw io::ConfigError(csv.string() + ":" + std::to_string(row) + ": " + names[k] + " = '" + field +
                              "' is not a number");
      targets[k]->push_back(value);
    }
  }
  return run;
}

/// The cycles between two rows, from the time column.
long logged_every_n_cycles(const std::vector<double>& t_s, double control_period_s) {
  if (t_s.size() < 2) return 1;
  const double period_s = (t_s.back() - t_s.front()) / static_cast<double>(t_s.size() - 1);
  return std::max(1L, std::lround(period_s / control_period_s));
}

std::string text_of(const std::filesystem::path& file, const std::string& key) {
  if (!std::filesystem::exists(file)) return {};
  const nlohmann::json j = io::read_json_file(file);
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

}  // namespace

int run_replay(const ReplayOptions& options) {
  const std::filesystem::path scenario_file = options.run_dir / "scenario.resolved.yaml";
  const std::filesystem::path csv = options.run_dir / "log.csv";
  if (!std::filesystem::is_regular_file(scenario_file))
    throw io::ConfigError(options.run_dir.string() + ": no scenario.resolved.yaml (not an hfpc run folder?)");
  if (!std::filesystem::is_regular_file(csv))
    throw io::ConfigError(options.run_dir.string() + ": no log.csv (a run with --log none cannot be replayed)");
  check_video_option(options.video);
  const model::RobotModel model = load_scenario_arm(scenario_file, {}).model;
  Scenario scenario = load_scenario(scenario_file, {}, model);
  const LoggedRun log = read_log(csv);
  const std::vector<double>* t = log.column("t_s");
  std::array<const std::vector<double>*, kNumJoints> q{};
  for (int j = 0; j < kNumJoints; ++j) {
    q[static_cast<std::size_t>(j)] = log.column("q" + std::to_string(j + 1) + "_rad");
    if (q[static_cast<std::size_t>(j)] == nullptr)
      throw io::ConfigError(csv.string() + ": no column q" + std::to_string(j + 1) + "_rad");
  }
  if (t == nullptr || t->empty()) throw io::ConfigError(csv.string() + ": no rows with a t_s column");
  const auto column_or_null = [&](const char* name) { return log.column(name); };
  const std::vector<double>*obj_x = column_or_null("obj_x_ws_m"), *obj_y = column_or_null("obj_y_ws_m"),
        *obj_z = column_or_null("obj_z_ws_m"), *obj_yaw = column_or_null("obj_yaw_rad"),
        *button = column_or_null("button_travel_m"), *pad = column_or_null("pad_compression_m"),
        *f_ref = column_or_null("force_ref_N"), *f_meas = column_or_null("force_meas_N"),
        *f_true = column_or_null("force_true_N");

  const double dt = scenario.world.control_period_s;
  const long every_n = logged_every_n_cycles(*t, dt);
  const double row_period_s = static_cast<double>(every_n) * dt;
  const bool frame_per_row = row_period_s > 1.0 / kVideoFps;
  const double period_s = frame_per_row ? row_period_s : 1.0 / kVideoFps;
  if (!options.quiet && every_n > 1)
    std::cerr << "hfpc: log.csv has one row every " << every_n << " cycles (" << 1000.0 * row_period_s << " ms)"
              << (frame_per_row ? ": the video has one frame per row, " + std::to_string(1.0 / period_s) +
                                      " frames per simulated second"
                                : ": 30 frames per simulated second, each the nearest row at or after it")
              << "\n";
  sim::SimulatedRobot robot(scenario.world);
  const std::string controller = text_of(options.run_dir / "summary.json", "controller");
  RunVideo video(robot, options.video, scenario.name + (controller.empty() ? "" : " (" + controller + ")") + " replay",
                 period_s);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const auto at = [&](const std::vector<double>* c, std::size_t r) { return c != nullptr ? (*c)[r] : kNaN; };
  for (std::size_t r = 0; r < t->size(); ++r) {
    // A log sparser than the video's rate: every row is a frame (its times jitter around the row period).
    if (!frame_per_row && !video.frame_due((*t)[r])) continue;
    sim::LoggedState state;
    for (int j = 0; j < kNumJoints; ++j) state.q_rad[j] = (*q[static_cast<std::size_t>(j)])[r];
    if (obj_x && obj_y && obj_z && obj_yaw && std::isfinite((*obj_x)[r]))
      state.object = sim::LoggedObjectPose{Vector3((*obj_x)[r], (*obj_y)[r], (*obj_z)[r]), (*obj_yaw)[r]};
    if (button != nullptr && std::isfinite((*button)[r])) state.button_travel_m = (*button)[r];
    if (pad != nullptr && std::isfinite((*pad)[r])) state.pad_compression_m = (*pad)[r];
    sim::show_logged_state(robot, state);
    video.add_frame({(*t)[r], log.phase[r], at(f_ref, r), at(f_meas, r), at(f_true, r)});
  }
  video.finish();
  if (!options.quiet)
    std::cerr << "hfpc: " << options.video.string() << ": " << video.frames() << " frames, " << t->back()
              << " s of the run\n";
  return kExitSuccess;
}

}  // namespace hfpc::app
