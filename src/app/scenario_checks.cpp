// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hfpc::app {
namespace {

// The reader of a dotted key below root ("world.plant.timestamp_jitter_s"), for messages at that key.
// The node at a dotted key with list indices: "task.steps[2].press.force_N".
io::ConfigReader at_key(const io::ConfigReader& root, std::string_view dotted) {
  io::ConfigReader r = root;
  while (!dotted.empty()) {
    const std::size_t dot = std::min(dotted.find('.'), dotted.size());
    std::string_view name = dotted.substr(0, dot);
    const std::size_t bracket = name.find('[');
    r = r.at(name.substr(0, bracket));
    if (bracket != std::string_view::npos)
      r = r.as_list(0, std::numeric_limits<std::size_t>::max())
              .at(std::stoul(std::string(name.substr(bracket + 1, name.size() - bracket - 2))));
    dotted = dot < dotted.size() ? dotted.substr(dot + 1) : std::string_view{};
  }
  return r;
}

std::string num(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// The checks across keys of the world section (the world's own invariants, each at the key that breaks it).
void check_world_across(const io::ConfigReader& root, const sim::WorldConfig& w) {
  const auto check = [&](bool ok, std::string_view key, double value, const std::string& rule) {
    if (!ok) at_key(root, key).fail(num(value) + " is out of range: must be " + rule);
  };
  const double dt = w.physics_timestep_s, period = w.control_period_s, ratio = period / dt;
  check(period >= dt, "world.physics_timestep_s", dt, "<= the arm's control_period_s = " + num(period) + " s");
  check(std::abs(ratio - std::round(ratio)) < 1e-9 * ratio, "world.physics_timestep_s", dt,
        "a whole fraction of the arm's control_period_s = " + num(period) + " s");
  if (w.self_collision && !w.link_geometry)
    at_key(root, "world.self_collision").fail("true needs world.link_geometry: true (nothing to collide)");
  check(w.contact_timeconst_s >= 2.0 * dt, "world.contact.timeconst_s", w.contact_timeconst_s,
        ">= 2 physics steps = " + num(2.0 * dt) + " s");
  check(w.contact_solimp_dmax >= w.contact_solimp_dmin, "world.contact.solimp_dmax", w.contact_solimp_dmax,
        ">= world.contact.solimp_dmin = " + num(w.contact_solimp_dmin));
  check(w.ft.filter_cutoff_Hz < 0.25 / dt, "world.sensor.filter_cutoff_Hz", w.ft.filter_cutoff_Hz,
        "< a quarter of the physics rate = " + num(0.25 / dt) + " Hz");
  check(w.ft.sample_rate_Hz <= 1.0 / dt, "world.sensor.sample_rate_Hz", w.ft.sample_rate_Hz,
        "<= the physics rate = " + num(1.0 / dt) + " Hz");
  check(w.ft.latency_s <= sim::FtSensorConfig::kMaxLatencySteps * dt, "world.sensor.latency_s", w.ft.latency_s,
        "<= " + std::to_string(sim::FtSensorConfig::kMaxLatencySteps) +
            " physics steps = " + num(sim::FtSensorConfig::kMaxLatencySteps * dt) + " s");
  check(w.plant.timestamp_jitter_s <= 0.25 * period, "world.plant.timestamp_jitter_s", w.plant.timestamp_jitter_s,
        "<= the arm's control_period_s / 4 = " + num(0.25 * period) + " s");
  check(w.faults.ft_spike_rate_Hz * period <= 1.0, "world.faults.ft_spike_rate_Hz", w.faults.ft_spike_rate_Hz,
        "<= 1 / the arm's control_period_s = " + num(1.0 / period) + " Hz");
  check(w.faults.encoder_glitch_rate_Hz * period <= 1.0, "world.faults.encoder_glitch_rate_Hz",
        w.faults.encoder_glitch_rate_Hz, "<= 1 / the arm's control_period_s = " + num(1.0 / period) + " Hz");
  check(w.faults.timestamp_jitter_s < period, "world.faults.timestamp_jitter_s", w.faults.timestamp_jitter_s,
        "< the arm's control_period_s = " + num(period) + " s");
  const double payload = w.mismatch.payload_mass_kg;
  check(payload < 0.0 ? payload == -1.0 : payload > w.pad.mass_kg, "world.mismatch.payload_mass_kg", payload,
        "-1 (as the URDF) or > world.hand.pad_mass_kg = " + num(w.pad.mass_kg) + " kg");
}

// The steps of the task, at the key each was written at (a sequence's step or a shorthand's section).
void check_steps_across(const io::ConfigReader& root, const Scenario& s) {
  const std::vector<task::TaskStep>& steps = s.task.steps;
  const std::vector<std::string>& keys = s.task_step_keys;
  try {
    task::validate_steps(steps);
  } catch (const task::StepOrderError& e) {
    at_key(root, keys.at(e.index())).fail(e.rule());
  } catch (const std::invalid_argument&) {
    // A value: its declaration's bounds or the checks below report it at its key.
  }
  Eigen::Vector2d palm_xy_ws_m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const task::TaskStep& step = steps[i];
    const std::string& key = keys.at(i);
    if (step.kind == task::StepKind::move) palm_xy_ws_m = step.position_ws_m.head<2>();
    if (step.kind == task::StepKind::contact && step.detect_N >= step.force_N)
      at_key(root, key + ".detect_N")
          .fail(num(step.detect_N) + " is out of range: must be < " + key + ".force_N = " + num(step.force_N) + " N");
    const bool needs_hand = step.kind == task::StepKind::grasp || step.kind == task::StepKind::hand;
    if (needs_hand && s.world.softhand_path.empty())
      at_key(root, key + (step.kind == task::StepKind::grasp ? ".enabled" : ".closure"))
          .fail(std::string("a ") + task::to_string(step.kind) +
                " step needs the hand's fingers: world.hand.model softhand");
    if (step.kind != task::StepKind::drag) continue;
    const std::string displacement = key + ".displacement_ws_m";
    if (step.displacement_ws_m.norm() > 0.5)
      at_key(root, displacement)
          .fail(num(step.displacement_ws_m.norm()) + " is out of range: must be a length <= 0.5 m");
    // A drag must stay on the table: the palm's end point inside the table top.
    palm_xy_ws_m += step.displacement_ws_m;
    if (palm_xy_ws_m.x() <= s.world.table.edge_x_ws_m + 0.02)
      at_key(root, displacement)
          .fail("the drag ends off the table (palm x_ws = " + std::to_string(palm_xy_ws_m.x()) + " m, edge at " +
                std::to_string(s.world.table.edge_x_ws_m) + " m)");
  }
}

// The checks across keys of the task, controller and supervisor sections.
void check_task_across(const io::ConfigReader& root, const Scenario& s) {
  const auto check = [&](bool ok, std::string_view key, double value, const std::string& rule) {
    if (!ok) at_key(root, key).fail(num(value) + " is out of range: must be " + rule);
  };
  if (s.calibration.settle_max_s < s.calibration.settle_hold_s)
    at_key(root, "calibration.settle_max_s").fail("must be >= calibration.settle_hold_s");
  if (s.world.object == sim::ObjectKind::ruler && s.success.overhang_min_m && s.world.table.edge_x_ws_m >= 0.0)
    at_key(root, "world.table.edge_x_ws_m").fail("the ruler's edge must lie on the far side (< 0)");
  check_steps_across(root, s);
  const double period = s.world.control_period_s;
  check(s.task.ft_filter_cutoff_Hz < 0.5 / period, "controller.ft_filter_cutoff_Hz", s.task.ft_filter_cutoff_Hz,
        "< half the control rate = " + num(0.5 / period) + " Hz");
  const task::SupervisorConfig& sup = s.supervisor;
  check(sup.ft_stale_s == 0.0 || sup.ft_stale_s >= 2.0 * period, "supervisor.ft_stale_s", sup.ft_stale_s,
        "0 (off) or >= 2 control periods (the arm file's control_period_s) = " + num(2.0 * period) + " s");
  for (int i = 0; i < 3; ++i)
    check(sup.workspace_max_ws_m[i] > sup.workspace_min_ws_m[i], "supervisor.workspace_max_ws_m",
          sup.workspace_max_ws_m[i], "> supervisor.workspace_min_ws_m on every axis (axis " + std::to_string(i) + ")");
}

}  // namespace

void check_scenario_across_keys(const io::ConfigReader& root, const Scenario& s) {
  check_world_across(root, s.world);
  check_task_across(root, s);
}

}  // namespace hfpc::app
