// SPDX-License-Identifier: Apache-2.0
// hfpc: the command line. Exit codes (app/exit_codes.hpp, README "Exit codes"): 0 success, 1 the task ran and
// failed or stopped safely, 2 bad input of any kind (nothing written), 130 SIGINT after a safe stop.
#include <CLI/CLI.hpp>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include "app/calibrate.hpp"
#include "app/cli_commands.hpp"
#include "app/config_command.hpp"
#include "app/data_dir.hpp"
#include "app/exit_codes.hpp"
#include "app/fri_check.hpp"
#include "app/krc_sim.hpp"
#include "app/model_check.hpp"
#include "app/replay.hpp"
#include "app/run_scenario.hpp"
#include "app/sweep.hpp"
#ifdef HFPC_HAVE_VIEWER
#include "app/view_command.hpp"
#endif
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
      "  hfpc run scenarios/press_button.yaml --video runs/press_button.mp4\n"
      "  hfpc replay runs/drag_ruler --video runs/drag_ruler.mp4\n"
      "  hfpc calibrate --out runs/calibration\n  hfpc model-check\n"
      "  hfpc krc-sim scenarios/drag_ruler.yaml --fri-port 49938 --ft-port 49152 --duration-s 60");

  hfpc::app::RunCommandLine run;
  CLI::App* run_cmd = hfpc::app::add_run_command(app, run);
  hfpc::app::CalibrateCommandLine cal;
  CLI::App* cal_cmd = hfpc::app::add_calibrate_command(app, cal);

  std::string urdf_path;  // default: the data folder's (app/data_dir.hpp), found when the command runs
  CLI::App* model_cmd = app.add_subcommand("model-check", "Print the robot's frames, masses and mass matrix");
  model_cmd
      ->add_option("--urdf", urdf_path, "Robot description (default: the URDF of the data folder's arms/lwr4plus.yaml)")
      ->check(CLI::ExistingFile);

  hfpc::app::SweepOptions sweep;
  CLI::App* sweep_cmd = hfpc::app::add_sweep_command(app, sweep);

  hfpc::app::FriCheckCommandLine fri_check;
  CLI::App* fri_check_cmd = hfpc::app::add_fri_check_command(app, fri_check);
  hfpc::app::KrcSimOptions krc_sim;
  CLI::App* krc_sim_cmd = hfpc::app::add_krc_sim_command(app, krc_sim);
  hfpc::app::ReplayOptions replay;
  CLI::App* replay_cmd = hfpc::app::add_replay_command(app, replay);
#ifdef HFPC_HAVE_VIEWER
  hfpc::app::ViewCommandLine view;
  CLI::App* view_cmd = hfpc::app::add_view_command(app, view);
#endif
  hfpc::app::ConfigOptions config;
  CLI::App* config_cmd = hfpc::app::add_config_command(app, config);

  if (const int parsed = parse_command_line(app, argc, argv); parsed >= 0) return parsed;
  std::signal(SIGINT, on_sigint);
  try {
    if (run_cmd->parsed()) return hfpc::app::run_scenario(hfpc::app::run_options(run));
    if (cal_cmd->parsed()) return hfpc::app::run_calibrate(hfpc::app::calibrate_options(cal));
    if (sweep_cmd->parsed()) return hfpc::app::run_sweep(sweep);
    if (krc_sim_cmd->parsed()) return hfpc::app::run_krc_sim(krc_sim);
    if (fri_check_cmd->parsed()) return hfpc::app::run_fri_check(fri_check);
    if (model_cmd->parsed()) return hfpc::app::run_model_check(urdf_path, std::cout);
    if (config_cmd->parsed()) return hfpc::app::run_config_command(config, std::cout);
    if (replay_cmd->parsed()) return hfpc::app::run_replay(replay);
#ifdef HFPC_HAVE_VIEWER
    if (view_cmd->parsed()) return hfpc::app::run_view(view);
#endif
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
