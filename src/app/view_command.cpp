// SPDX-License-Identifier: Apache-2.0
#include "app/view_command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "app/cli_checks.hpp"
#include "app/scenario_cycle.hpp"
#include "io/config.hpp"
#include "sim/window_viewer.hpp"

namespace hfpc::app {

CLI::App* add_view_command(CLI::App& app, ViewCommandLine& v) {
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Run a scenario live in an interactive MuJoCo window (GLFW), paced to real time: space pauses and resumes, "
      "N (or the right arrow) steps one control cycle while paused, C shows or hides the contact points and force "
      "arrows, the mouse turns (left), lifts (right) and zooms (wheel) the camera that follows the palm; Esc or "
      "closing the window stops the run safely (exit 130). Writes the run folder as `hfpc run` does");
  cmd->add_option("scenario", v.scenario_file, "Scenario file (scenarios/*.yaml)")->required();
  cmd->add_option("--out", v.out_dir, "Output directory (default runs/<scenario name>)");
  cmd->add_option("--set", v.overrides, "Override a scenario key by its dotted path (repeatable)");
  v.seed_option = cmd->add_option("--seed", v.seed, "Random seed (overrides world.seed)")->check(seed_range());
  cmd->add_option("--controller", v.controller, "hybrid | report | position, as for hfpc run")
      ->check(CLI::IsMember({"hybrid", "report", "position"}))
      ->capture_default_str();
  cmd->add_option("--calibration", v.calibration_file, "calibration.yaml (skips the calibration run)");
  cmd->add_option("--screenshot", v.screenshot, "FILE.png: save the window once, at --screenshot-at-s");
  cmd->add_option("--screenshot-at-s", v.screenshot_at_s, "When to save --screenshot, s of the run")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  return cmd;
}

namespace {

std::string newton(double value_N) {
  if (!std::isfinite(value_N)) return "-";  // e.g. no set point before the contact
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f N", value_N);
  return text;
}

/// What the window shows and does after every cycle; shared by the copies std::function makes.
struct LiveView {
  std::unique_ptr<sim::WindowViewer> viewer;
  std::string screenshot;
  double screenshot_at_s = 0.0;

  void after(const CycleRecord& r) {
    char time[32];
    std::snprintf(time, sizeof time, "%.3f s", r.t_s);
    const std::string values = std::string(time) + "\n" + task::to_string(r.phase) + "\n" + newton(r.force_ref_N) +
                               "\n" + newton(r.force_meas_N) + "\n" + newton(r.force_true_N);
    if (!screenshot.empty() && r.t_s >= screenshot_at_s) {
      viewer->screenshot(screenshot);
      std::cerr << "hfpc: " << screenshot << ": the window at t = " << r.t_s << " s\n";
      screenshot.clear();
    }
    if (!viewer->after_cycle(r.t_s, "time\nphase\nforce set point\nmeasured (F/T)\ntrue contact force", values))
      g_interrupt_requested.store(true);  // the window was closed: a safe stop, as Ctrl-C
  }
};

}  // namespace

int run_view(const ViewCommandLine& v) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0'))
    throw io::ConfigError(
        "view: no display (DISPLAY is not set); for a headless machine use xvfb-run, or hfpc run "
        "--video");
  RunOptions run;
  run.scenario_file = v.scenario_file;
  run.overrides = v.overrides;
  if (!v.out_dir.empty()) run.out_dir = v.out_dir;
  if (!v.calibration_file.empty()) run.calibration_file = v.calibration_file;
  if (v.seed_option != nullptr && v.seed_option->count() > 0) run.seed = v.seed;
  run.controller = task::control_mode_from_string(v.controller);
  auto live = std::make_shared<LiveView>();
  live->screenshot = v.screenshot;
  live->screenshot_at_s = v.screenshot_at_s;
  run.watch = [live](ScenarioCycle& cycle, const sim::SimulatedRobot& robot) {
    live->viewer = std::make_unique<sim::WindowViewer>(robot, "hfpc view");
    cycle.on_record([live](const CycleRecord& r) { live->after(r); });
  };
  const int code = run_scenario(run);
  live->viewer.reset();
  return code;
}

}  // namespace hfpc::app
