// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc view SCENARIO.yaml`: `hfpc run` with its task live in an interactive MuJoCo window (sim::WindowViewer;
// built only when GLFW is found): paced to real time, space pauses, N steps one cycle, C toggles the contacts,
// Esc or closing the window stops the run safely as Ctrl-C does (exit 130). The run folder is written as by
// `hfpc run`.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "app/run_scenario.hpp"

namespace hfpc::app {

struct ViewCommandLine {
  std::string scenario_file, out_dir, calibration_file, controller = "hybrid", screenshot;
  std::vector<std::string> overrides;
  std::uint64_t seed = 0;
  CLI::Option* seed_option = nullptr;
  double screenshot_at_s = 1.0;
};

CLI::App* add_view_command(CLI::App& app, ViewCommandLine& command_line);

/// The run's exit code; no display is bad input (io::ConfigError, exit 2) before anything is written.
int run_view(const ViewCommandLine& command_line);

}  // namespace hfpc::app
