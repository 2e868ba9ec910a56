// SPDX-License-Identifier: Apache-2.0
#include "app/cli_commands.hpp"

#include "app/cli_checks.hpp"
#include "io/config.hpp"
#include "task/calibration_task.hpp"

namespace hfpc::app {

CLI::App* add_run_command(CLI::App& app, RunCommandLine& a) {
  CLI::App* cmd = app.add_subcommand("run",
                                     "Run a scenario: calibrate the F/T payload, approach, contact, task, "
                                     "release, retreat; write log.csv, summary.json and figures");
  cmd->add_option("scenario", a.run.scenario_file, "Scenario file (scenarios/*.yaml)")->required();
  cmd->add_option("--out", a.out_dir, "Output directory (default runs/<scenario name>)");
  cmd->add_option("--set", a.run.overrides,
                  "Override a scenario key by its dotted path, e.g. --set world.table.height_offset_m=0.005 "
                  "(repeatable; the key must exist)");
  a.seed_option = cmd->add_option("--seed", a.seed, "Random seed of the simulated sensor (overrides world.seed)")
                      ->check(seed_range());
  cmd->add_option("--controller", a.controller,
                  "hybrid: the report's hybrid impedance structure with integral force action (docs/control.md); "
                  "report: the report's controller exactly (eq. 8 with controller.report gains, no integral); "
                  "position: pure position control on all six DoFs (the baseline the report argues against)")
      ->check(CLI::IsMember({"hybrid", "report", "position"}))
      ->capture_default_str();
  cmd->add_option("--calibration", a.calibration_file,
                  "calibration.yaml from `hfpc calibrate` (skips the calibration run; overrides calibration.file)");
  add_link_options(cmd, a.robot_url, a.link,
                   "fri://HOST:PORT: drive the robot behind FRI 1.0 (HOST:PORT: this PC's address on the KRC link "
                   "and the port the KRC sends to, e.g. fri://192.168.0.1:49938; `hfpc krc-sim` on "
                   "fri://127.0.0.1:49938); needs --ft and --calibration; no ground truth. Default: the "
                   "in-process simulator. docs/fri.md");
  cmd->add_flag("--render", a.run.render,
                "Also write snapshot.png, a rendered frame at the end of the task (with a grasp: 1 s into the hold)");
  cmd->add_option("--video", a.video_file,
                  "FILE.mp4: film the run, 1280x720 at 30 frames per simulated second, from a camera that follows "
                  "the palm, with the contact forces as arrows and the force and its set point in an overlay "
                  "(needs the ffmpeg command line; the results are the same as without it)");
  cmd->add_flag(
      "--no-figures", [&a](std::int64_t) { a.run.figures = false; }, "Do not render force.png and tracking.png");
  cmd->add_flag("--quiet", a.run.quiet, "No progress bar and no summary table");
  cmd->add_option("--log", a.log_mode,
                  "log.csv: full (every cycle), decimate:N (every Nth cycle) or none (no log.csv, no figures); "
                  "summary.json always comes from every cycle")
      ->capture_default_str();
  return cmd;
}

RunOptions run_options(const RunCommandLine& a) {
  RunOptions run = a.run;
  if (!a.out_dir.empty()) run.out_dir = a.out_dir;
  if (!a.calibration_file.empty()) run.calibration_file = a.calibration_file;
  if (!a.robot_url.empty()) run.robot_url = a.robot_url;
  if (!a.link.ft_url.empty()) run.ft_url = a.link.ft_url;
  run.ft_counts_per_N = a.link.ft_counts_per_N;
  run.ft_counts_per_Nm = a.link.ft_counts_per_Nm;
  if (run.robot_url && run.render) throw io::ConfigError("--render needs the simulator (not with --robot)");
  if (!a.video_file.empty()) run.video = a.video_file;
  if (run.robot_url && run.video) throw io::ConfigError("--video needs the simulator (not with --robot)");
  if (a.seed_option->count() > 0) run.seed = a.seed;
  run.log = parse_run_log_mode(a.log_mode);
  run.controller = task::control_mode_from_string(a.controller);
  return run;
}

CLI::App* add_calibrate_command(CLI::App& app, CalibrateCommandLine& c) {
  CalibrateOptions& options = c.calibrate;
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Identify the F/T payload (mass, centre of mass, offsets; report section 4.3) from still poses of "
      "the simulated robot, of the robot behind FRI (--robot, with a scenario), or offline from a CSV of recorded "
      "readings; writes calibration.yaml/json (an earlier pair in --out is removed first)");
  cmd->add_option("scenario", c.scenario,
                  "Scenario file: its calibration keys (and --set), its world in simulation, its control period and "
                  "supervisor limits with --robot");
  cmd->add_option("--set", options.overrides, "Override a scenario key (repeatable), as for `hfpc run`");
  cmd->add_option("--out", options.out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--poses", options.poses_file,
                  "Pose list (.yaml with `poses:` [and `unit: deg`] or .csv with q1..q7) instead of --pose-set");
  c.pose_options.push_back(
      cmd->add_option("--pose-set", options.pose_set,
                      "optimal: poses chosen for information (D-optimal); report60: the report's 60-pose set")
          ->capture_default_str());
  c.pose_options.push_back(
      cmd->add_option("--pose-count", options.pose_count, "Number of poses of --pose-set (report60: its first N)")
          ->capture_default_str()
          ->check(CLI::Range(3, 60)));
  cmd->add_option("--from-csv", options.csv_file,
                  "Identify offline from recorded readings (columns q1..q7 or gx,gy,gz, then fx,fy,fz,tx,ty,tz)");
  c.seed_option = cmd->add_option("--seed", options.seed,
                                  "Random seed of the simulated sensor (with a scenario: "
                                  "its world.seed)")
                      ->capture_default_str()
                      ->check(seed_range());
  c.pose_options.push_back(cmd->add_option("--samples", options.samples_per_pose, "Samples averaged per pose")
                               ->capture_default_str()
                               ->check(CLI::Range(static_cast<int>(task::CalibrationTaskConfig::kSamplesPerPose.lo),
                                                  static_cast<int>(task::CalibrationTaskConfig::kSamplesPerPose.hi))));
  add_link_options(cmd, c.robot_url, c.link,
                   "fri://HOST:PORT: calibrate the robot behind FRI 1.0 (as `hfpc run --robot`; needs a scenario and "
                   "--ft): connect, bias, MON -> CMD, the supervised tour, back to MON. docs/fri.md");
  cmd->add_flag("--quiet", options.quiet, "No progress bar");
  return cmd;
}

CalibrateOptions calibrate_options(const CalibrateCommandLine& c) {
  CalibrateOptions options = c.calibrate;
  if (!c.scenario.empty()) options.scenario_file = c.scenario;
  if (!c.scenario.empty() && c.seed_option->count() > 0) options.scenario_seed = options.seed;
  for (const CLI::Option* o : c.pose_options) options.pose_options_given = options.pose_options_given || o->count() > 0;
  options.link = link_options(c.robot_url, c.link);
  return options;
}

void add_link_options(CLI::App* cmd, std::string& robot_url, RemoteLinkOptions& link, const std::string& robot_doc) {
  cmd->add_option("--robot", robot_url, robot_doc);
  cmd->add_option("--ft", link.ft_url, "netft://HOST[:PORT]: the ATI Net F/T box (RDT, port 49152 by default)");
  cmd->add_option("--ft-counts-per-N", link.ft_counts_per_N, "Net F/T force scale (the box's calibration page)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  cmd->add_option("--ft-counts-per-Nm", link.ft_counts_per_Nm, "Net F/T torque scale, counts/Nm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
}

std::optional<RemoteLinkOptions> link_options(const std::string& robot_url, const RemoteLinkOptions& link) {
  if (robot_url.empty()) {
    if (!link.ft_url.empty()) throw io::ConfigError("--ft " + link.ft_url + " needs --robot fri://HOST:PORT");
    return std::nullopt;
  }
  RemoteLinkOptions out = link;
  out.robot_url = robot_url;
  return out;
}

}  // namespace hfpc::app
