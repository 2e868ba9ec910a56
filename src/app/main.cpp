// SPDX-License-Identifier: Apache-2.0
// hfpc: the command line. Exit codes (app/exit_codes.hpp, README "Exit codes"): 0 success, 1 the task ran and
// failed or stopped safely, 2 bad input of any kind (nothing written), 130 SIGINT after a safe stop.
#include <CLI/CLI.hpp>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include "app/calibrate.hpp"
#include "app/cli_checks.hpp"
#include "app/config_command.hpp"
#include "app/data_dir.hpp"
#include "app/exit_codes.hpp"
#include "app/krc_sim.hpp"
#include "app/model_check.hpp"
#include "app/run_scenario.hpp"
#include "app/sweep.hpp"
#include "io/config.hpp"
#include "io/version.hpp"
#include "model/robot_model.hpp"

namespace {

void on_sigint(int) { hfpc::app::g_interrupt_requested.store(true); }

bool is_command(const CLI::App& app, const std::string& word) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->check_name(word)) return true;
  return false;
}

std::string command_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

/// CLI11's parse, its errors mapped onto the contract: help and --version exit 0, everything else is bad input
/// (exit 2) with an "hfpc:" message. A first word that is no command is named as such (CLI11 would only say that
/// a subcommand is required).
int parse_command_line(CLI::App& app, int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "hfpc: a command is required (" << command_names(app) << "); see hfpc --help\n";
    return hfpc::app::kExitBadInput;
  }
  const std::string first = argv[1];
  if (first[0] == '-' && first != "-h" && first != "--help" && first != "--version") {
    std::cerr << "hfpc: unknown option '" << first << "' before the command (commands: " << command_names(app)
              << "); see hfpc --help\n";
    return hfpc::app::kExitBadInput;
  }
  if (first[0] != '-' && !is_command(app, first)) {
    std::cerr << "hfpc: unknown command '" << first << "' (commands: " << command_names(app) << "); see hfpc --help\n";
    return hfpc::app::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "hfpc: " << e.what() << "; see hfpc --help\n";
    return hfpc::app::kExitBadInput;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hfpc: hybrid force/position control of a KUKA LWR4+ with an ATI Mini45 and a soft hand, simulated in MuJoCo.\n"
      "Runs the report's experiments (press a button, drag a banana, drag a ruler) and the F/T calibration;\n"
      "krc-sim serves the simulated robot over FRI 1.0 and Net F/T RDT on 127.0.0.1 (docs/fri.md).\n"
      "Exit codes: 0 success, 1 the task ran and failed or stopped safely, 2 bad input (nothing written),\n"
      "130 interrupted (SIGINT) after a safe stop with the log kept."};
  app.set_version_flag("--version", hfpc::io::hfpc_version_line(),
                       "Print the version and the git description of the build, then exit");
  app.require_subcommand(1);
  app.footer(
      "Examples:\n  hfpc run scenarios/drag_ruler.yaml\n"
      "  hfpc run scenarios/drag_banana.yaml --set world.table.height_offset_m=0.005 --controller position\n"
      "  hfpc calibrate --out runs/calibration\n  hfpc model-check\n"
      "  hfpc krc-sim scenarios/drag_ruler.yaml --fri-port 49938 --ft-port 49152 --duration-s 60");

  hfpc::app::RunOptions run;
  std::string controller = "hybrid";
  std::uint64_t seed = 0;
  std::string out_dir, calibration_file;
  CLI::App* run_cmd = app.add_subcommand("run",
                                         "Run a scenario: calibrate the F/T payload, approach, contact, task, "
                                         "release, retreat; write log.csv, summary.json and figures");
  run_cmd->add_option("scenario", run.scenario_file, "Scenario file (scenarios/*.yaml)")->required();
  run_cmd->add_option("--out", out_dir, "Output directory (default runs/<scenario name>)");
  run_cmd->add_option("--set", run.overrides,
                      "Override a scenario key by its dotted path, e.g. --set world.table.height_offset_m=0.005 "
                      "(repeatable; the key must exist)");
  CLI::Option* seed_opt =
      run_cmd->add_option("--seed", seed, "Random seed of the simulated sensor (overrides world.seed)")
          ->check(hfpc::app::seed_range());
  run_cmd
      ->add_option("--controller", controller,
                   "hybrid: the report's hybrid impedance structure with integral force action (docs/control.md); "
                   "report: the report's controller exactly (eq. 8 with controller.report gains, no integral); "
                   "position: pure position control on all six DoFs (the baseline the report argues against)")
      ->check(CLI::IsMember({"hybrid", "report", "position"}))
      ->capture_default_str();
  run_cmd->add_option("--calibration", calibration_file,
                      "calibration.yaml from `hfpc calibrate` (skips the calibration run; overrides calibration.file)");
  std::string robot_url, ft_url;
  run_cmd->add_option("--robot", robot_url,
                      "fri://HOST:PORT: drive the robot behind FRI 1.0 (HOST:PORT: this PC's address on the KRC link "
                      "and the port the KRC sends to, e.g. fri://192.168.0.1:49938; `hfpc krc-sim` on "
                      "fri://127.0.0.1:49938); needs --ft and --calibration; no ground truth. Default: the "
                      "in-process simulator. docs/fri.md");
  run_cmd->add_option("--ft", ft_url, "netft://HOST[:PORT]: the ATI Net F/T box (RDT, port 49152 by default)");
  run_cmd->add_option("--ft-counts-per-N", run.ft_counts_per_N, "Net F/T force scale (the box's calibration page)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  run_cmd->add_option("--ft-counts-per-Nm", run.ft_counts_per_Nm, "Net F/T torque scale, counts/Nm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  run_cmd->add_flag(
      "--render", run.render,
      "Also write snapshot.png, a rendered frame at the end of the task (with a grasp: 1 s into the hold)");
  run_cmd->add_flag(
      "--no-figures", [&](std::int64_t) { run.figures = false; }, "Do not render force.png and tracking.png");
  run_cmd->add_flag("--quiet", run.quiet, "No progress bar and no summary table");
  std::string run_log_mode = "full";
  run_cmd
      ->add_option("--log", run_log_mode,
                   "log.csv: full (every cycle), decimate:N (every Nth cycle) or none (no log.csv, no figures); "
                   "summary.json always comes from every cycle")
      ->capture_default_str();

  hfpc::app::CalibrateOptions cal;
  CLI::App* cal_cmd = app.add_subcommand(
      "calibrate",
      "Identify the F/T payload (mass, centre of mass, offsets; report section 4.3) from still poses of "
      "the simulated robot, or offline from a CSV of recorded readings; writes calibration.yaml/json");
  cal_cmd->add_option("--out", cal.out_dir, "Output directory")->capture_default_str();
  cal_cmd->add_option("--poses", cal.poses_file,
                      "Pose list (.yaml with `poses:` [and `unit: deg`] or .csv with q1..q7) instead of --pose-set");
  cal_cmd
      ->add_option("--pose-set", cal.pose_set,
                   "optimal: poses chosen for information (D-optimal); report60: the report's 60-pose set")
      ->capture_default_str();
  cal_cmd->add_option("--pose-count", cal.pose_count, "Number of poses of --pose-set (report60: its first N)")
      ->capture_default_str()
      ->check(CLI::Range(3, 60));
  cal_cmd->add_option("--from-csv", cal.csv_file,
                      "Identify offline from recorded readings (columns q1..q7 or gx,gy,gz, then fx,fy,fz,tx,ty,tz)");
  cal_cmd->add_option("--seed", cal.seed, "Random seed of the simulated sensor")
      ->capture_default_str()
      ->check(hfpc::app::seed_range());
  cal_cmd->add_option("--samples", cal.samples_per_pose, "Samples averaged per pose")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cal_cmd->add_flag("--quiet", cal.quiet, "No progress bar");

  std::string urdf_path;  // default: the data folder's (app/data_dir.hpp), found when the command runs
  CLI::App* model_cmd = app.add_subcommand("model-check", "Print the robot's frames, masses and mass matrix");
  model_cmd->add_option("--urdf", urdf_path, "Robot description (default: models/lwr4plus.urdf of the data folder)")
      ->check(CLI::ExistingFile);

  hfpc::app::SweepOptions sweep;
  CLI::App* sweep_cmd = hfpc::app::add_sweep_command(app, sweep);

  hfpc::app::KrcSimOptions krc_sim;
  CLI::App* krc_sim_cmd = hfpc::app::add_krc_sim_command(app, krc_sim);
  hfpc::app::ConfigOptions config;
  CLI::App* config_cmd = hfpc::app::add_config_command(app, config);

  if (const int parsed = parse_command_line(app, argc, argv); parsed >= 0) return parsed;
  std::signal(SIGINT, on_sigint);
  try {
    if (run_cmd->parsed()) {
      if (!out_dir.empty()) run.out_dir = out_dir;
      if (!calibration_file.empty()) run.calibration_file = calibration_file;
      if (!robot_url.empty()) run.robot_url = robot_url;
      if (!ft_url.empty()) run.ft_url = ft_url;
      if (run.robot_url && run.render) throw hfpc::io::ConfigError("--render needs the simulator (not with --robot)");
      if (seed_opt->count() > 0) run.seed = seed;
      run.log = hfpc::app::parse_run_log_mode(run_log_mode);
      run.controller = hfpc::task::control_mode_from_string(controller);
      return hfpc::app::run_scenario(run);
    }
    if (cal_cmd->parsed()) return hfpc::app::run_calibrate(cal);
    if (sweep_cmd->parsed()) return hfpc::app::run_sweep(sweep);
    if (krc_sim_cmd->parsed()) return hfpc::app::run_krc_sim(krc_sim);
    if (model_cmd->parsed())
      return hfpc::app::run_model_check(urdf_path.empty() ? hfpc::app::robot_urdf_path().string() : urdf_path,
                                        std::cout);
    if (config_cmd->parsed()) return hfpc::app::run_config_command(config, std::cout);
  } catch (const hfpc::io::ConfigError& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return hfpc::app::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return hfpc::app::kExitBadInput;
  } catch (const hfpc::app::DataDirError& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return hfpc::app::kExitBadInput;
  } catch (const hfpc::app::Interrupted& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return hfpc::app::kExitInterrupted;
  } catch (const std::exception& e) {
    std::cerr << "hfpc: " << e.what() << "\n";
    return hfpc::app::kExitFailed;
  }
  return hfpc::app::kExitSuccess;
}
