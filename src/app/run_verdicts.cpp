// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "app/run_outputs.hpp"
#include "app/run_parts.hpp"
#include "app/run_success.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "model/collision_geometry.hpp"
#include "sim/mjcf_builder.hpp"

namespace hfpc::app {

namespace {

double overhang_of_ruler(const sim::WorldConfig& world, const Pose& T_ws_ruler) {
  // Ends of the ruler along its own x axis; the table's far edge is at x_ws = edge (objects past it, x < edge).
  const Vector3 half_axis = T_ws_ruler.linear().col(0) * (0.5 * world.ruler.length_m);
  const double min_x = std::min((T_ws_ruler.translation() + half_axis).x(), (T_ws_ruler.translation() - half_axis).x());
  return world.table.edge_x_ws_m - min_x;
}

/// The supervisor's contact force limit at the task's largest set point (the safety figure of the sweeps).
double safety_limit_N(const Scenario& scenario) {
  double largest_setpoint_N = 0.0;
  for (const task::TaskStep& step : scenario.task.steps)
    if (step.kind == task::StepKind::press || step.kind == task::StepKind::drag)
      largest_setpoint_N = std::max(largest_setpoint_N, step.force_N);
  return std::max(scenario.supervisor.contact_force_factor * largest_setpoint_N,
                  scenario.supervisor.contact_force_floor_N);
}

SafetySummary safety_summary(const Scenario& scenario, const RunExtremes& x, const task::Supervisor& supervisor,
                             bool aborted, double t_task_start) {
  const model::LinkCapsules& capsules = scenario.world.link_capsules;
  SafetySummary s;
  if (supervisor.faulted()) {
    s.supervisor_fault = supervisor.first_fault().reason;
    s.supervisor_fault_time_s = supervisor.first_fault_time_s() - t_task_start;
  }
  s.safety_limit_N = safety_limit_N(scenario);
  s.max_true_force_N = x.max_true_force_N;
  s.max_abs_torque_ratio = x.max_torque_ratio;
  s.nan_torque = x.nan_torque;
  s.unsafe =
      unsafe_verdict(x.nan_torque, x.max_torque_ratio, x.max_true_force_N, s.safety_limit_N, aborted).value_or(false);
  s.rejected_ft_samples = supervisor.rejected_ft_samples();
  s.rejected_q_samples = supervisor.rejected_q_samples();
  s.min_link_clearance_m = x.min_link_clearance_m;
  if (x.closest_link >= 0) s.closest_link = capsules[static_cast<std::size_t>(x.closest_link)].name;
  s.link_contacts = x.link_contact_cycles;
  s.link_clearance_range_m = sim::kLinkClearanceRange_m;
  for (std::size_t k = 0; k < capsules.size(); ++k)
    if (capsules[k].measured()) s.min_link_clearance_by_link_m[capsules[k].name] = x.min_clearance_by_link_m[k];
  if (std::isfinite(x.min_supervisor_clearance_m)) s.min_supervisor_link_clearance_m = x.min_supervisor_clearance_m;
  return s;
}

/// The grasp's verdict (issue 12): lifted >= kGraspLiftMin_m, slipped < kGraspSlipMax_m during the hold, and put
/// back on the table (within 1 cm of where it lay) without falling out of the hand.
GraspSummary grasp_summary(const GraspTrack& g, const task::ContactTask& task) {
  constexpr double kPutBackTolerance_m = 0.01;
  GraspSummary s{g.attempted, false, g.lift_m, g.hold_slip_m, g.closure, g.motor_effort_max_Nm, std::nullopt};
  std::ostringstream why;
  why.precision(3);
  if (!g.attempted) {
    why << "the hand never closed: the run ended in phase " << task::to_string(task.phase())
        << (task.safe_stopped() ? std::string(" (") + task.safe_stop_reason() + ")" : std::string());
  } else if (g.lift_m < kGraspLiftMin_m) {
    why << "the object rose " << g.lift_m << " m, below " << kGraspLiftMin_m << " m: the hand did not hold it";
  } else if (g.dropped) {
    why << "the object fell out of the hand before it was put back";
  } else if (!(g.hold_slip_m < kGraspSlipMax_m)) {
    why << "the object slipped " << g.hold_slip_m << " m in the hand during the hold (limit " << kGraspSlipMax_m
        << " m)";
  } else if (std::abs(g.last_z_m - g.rest_z_m) > kPutBackTolerance_m) {
    why << "the object was not put back on the table (" << g.last_z_m - g.rest_z_m << " m from where it lay)";
  } else if (task.phase() != task::Phase::done || task.safe_stopped()) {
    why << "the run did not finish the grasp";
  }
  if (!why.str().empty() && g.attempted && task.safe_stopped())
    why << " (the run stopped safely: " << task.safe_stop_reason() << ")";
  s.success = why.str().empty();
  if (!s.success) s.reason = why.str();
  return s;
}

}  // namespace

RunSummary build_summary(const FinishedRun& run, std::vector<task::PhaseEvent>& phase_events) {
  const Scenario& scenario = run.scenario;
  std::vector<task::ForceSegment> segments = run.task.segments();
  for (task::ForceSegment& seg : segments) {
    seg.t0_s -= run.t_task_start;
    seg.t1_s -= run.t_task_start;
  }
  phase_events = run.task.events();
  for (task::PhaseEvent& e : phase_events) e.t_s -= run.t_task_start;
  const RunMetrics metrics = compute_metrics(run.cycle.records(), segments);
  const bool aborted = run.task.safe_stopped();
  RunSummary s;
  s.hfpc = io::hfpc_version_json();
  s.scenario = scenario.name;
  s.scenario_file = std::filesystem::absolute(run.options.scenario_file).lexically_normal().string();
  s.overrides = run.options.overrides;
  s.controller = task::to_string(run.options.controller);
  if (!run.payload.calibration_file.empty()) s.calibration_file = run.payload.calibration_file;
  // A real robot's plant is the robot itself (summary.json: "plant_profile": "robot").
  s.plant_profile = run.robot != nullptr ? sim::to_string(run.robot->config().plant.profile) : "robot";
  s.log = run.options.log.text();
  s.aborted = aborted;
  if (aborted) s.abort_reason = run.task.safe_stop_reason();
  s.sim_time_s = run.robot_time_s;
  s.wall_time_s = run.wall_s;
  s.realtime_factor = s.sim_time_s / run.wall_s;
  s.calibration_sim_time_s = run.payload.calibration_time_s;
  s.force = metrics.force;
  s.tracking = metrics.tracking;
  s.success_needs_ground_truth = needs_ground_truth(scenario.success);
  if (run.robot != nullptr) {
    const sim::GroundTruth truth = run.robot->ground_truth();
    s.object.displacement_m = (truth.T_ws_object.translation() - run.T_ws_object_start.translation()).head<2>().norm();
    if (scenario.world.object == sim::ObjectKind::ruler)
      s.object.overhang_m = overhang_of_ruler(scenario.world, truth.T_ws_object);
    s.object.button_travel_max_m = run.cycle.extremes().max_button_travel_m;
  } else {
    s.ground_truth = false;  // summary.json leaves the ground-truth figures out
  }
  std::vector<double> step_us;
  step_us.reserve(run.cycle.records().size());
  for (const CycleRecord& r : run.cycle.records()) step_us.push_back(r.step_us);
  const io::SampleSummary steps = io::summarize_samples(step_us);
  s.control_step_us = {steps.median, steps.p99, steps.max};
  const io::CalibrationRecord& c = run.payload.record;
  s.calibration = {c.mass_kg, {c.com_m.x(), c.com_m.y(), c.com_m.z()}, c.residual_rms_N};
  s.safety = safety_summary(scenario, run.cycle.extremes(), run.supervisor, aborted, run.t_task_start);
  if (run.robot != nullptr) s.plant = plant_json(run.robot->config());
  s.seed = scenario.world.seed;
  s.table_height_offset_m = scenario.world.table.height_offset_m;
  for (const task::PhaseEvent& e : phase_events)
    s.phases.push_back({e.t_s, task::to_string(e.from), task::to_string(e.to), e.reason});
  const bool completed = run.task.phase() == task::Phase::done && !run.task.safe_stopped();
  if (scenario.task.grasp.enabled && run.robot != nullptr) s.grasp = grasp_summary(run.cycle.grasp(), run.task);
  const SuccessVerdict verdict = judge_success(scenario.success, s, completed);
  s.success = verdict.success();
  s.success_criteria = verdict.criteria;
  return s;
}

}  // namespace hfpc::app
