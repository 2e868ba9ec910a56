// SPDX-License-Identifier: Apache-2.0
#include "app/run_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/control_loop.hpp"
#include "app/payload_io.hpp"
#include "app/run_log.hpp"
#include "app/run_outputs.hpp"
#include "app/run_summary.hpp"
#include "app/scenario.hpp"
#include "app/scenario_cycle.hpp"
#include "app/sim_calibration.hpp"
#include "app/sim_robot_adapter.hpp"
#include "app/tare.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration_file.hpp"
#include "io/config.hpp"
#include "io/console.hpp"
#include "io/json_summary.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "model/collision_geometry.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/offscreen_renderer.hpp"
#include "sim/simulated_robot.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

std::atomic<bool> g_interrupt_requested{false};

namespace {

using Clock = std::chrono::steady_clock;

/// How far past the time limit the loop waits for the safe stop's retreat before it cuts the run off.
constexpr double kSafeStopGrace_s = 10.0;

double overhang_of_ruler(const sim::WorldConfig& world, const Pose& T_ws_ruler) {
  // Ends of the ruler along its own x axis; the table's far edge is at x_ws = edge (objects past it, x < edge).
  const Vector3 half_axis = T_ws_ruler.linear().col(0) * (0.5 * world.ruler.length_m);
  const double min_x = std::min((T_ws_ruler.translation() + half_axis).x(), (T_ws_ruler.translation() - half_axis).x());
  return world.table.edge_x_ws_m - min_x;
}

/// The scenario with the command line applied, its calibration file read, its pre-contact pose checked: all
/// before anything is written (bad input: io::ConfigError).
struct PreparedRun {
  Scenario scenario;
  std::optional<io::CalibrationRecord> calibration_record;
};

PreparedRun prepare_run(const RunOptions& options, const model::RobotModel& model) {
  PreparedRun run{load_scenario(options.scenario_file, options.overrides, model), std::nullopt};
  Scenario& scenario = run.scenario;
  scenario.world.urdf_path = HFPC_DEFAULT_URDF;
  if (options.seed) scenario.world.seed = *options.seed;
  scenario.task.mode = options.controller;
  const std::string calibration_path =
      options.calibration_file ? options.calibration_file->string() : scenario.calibration_file;
  if (!calibration_path.empty()) {
    try {
      run.calibration_record = io::read_calibration_yaml(calibration_path);
    } catch (const io::CalibrationFileError& e) {
      throw io::ConfigError(e.what());
    }
  }
  // The pre-contact pose must be reachable from the start.
  const control::IkSolution ik =
      control::solve_ik(model, task::pre_contact_pose_b(scenario.task), scenario.initial_q_rad, scenario.task.approach);
  if (!ik.outcome.ok)
    throw io::ConfigError(
        scenario.file.string() +
        ": task.contact_point_ws_m: the pre-contact pose is outside the workspace: " + ik.outcome.message);
  return run;
}

/// The payload the task compensates: the calibration file's, tared again here (its offsets belong to the bias of
/// that calibration run), or identified now in simulation (calibration.yaml/json written to out_dir).
struct PayloadSource {
  sensing::PayloadParameters payload;
  io::CalibrationRecord record;
  double calibration_time_s = 0.0;
};

PayloadSource payload_for_run(PreparedRun& run, sim::SimulatedRobot& simulated, const model::RobotModel& model,
                              const std::filesystem::path& out_dir, bool quiet) {
  const Scenario& scenario = run.scenario;
  PayloadSource source;
  if (run.calibration_record) {
    source.record = *run.calibration_record;
    SimRobotAdapter robot(simulated);
    source.payload = tare_payload_offsets(robot, model, scenario.task.approach, to_payload(source.record, model));
    return source;
  }
  const task::CalibrationTaskConfig calibration = planned_calibration(scenario, model);
  if (!quiet) std::cerr << "hfpc: calibrating the F/T payload (" << calibration.poses_rad.size() << " poses)\n";
  const SimCalibrationResult cal = calibrate_in_simulation(simulated, model, calibration, quiet);
  source.calibration_time_s = cal.sim_time_s;
  source.record = to_record(cal.identification, "simulation seed " + std::to_string(scenario.world.seed));
  io::write_calibration_files(out_dir, source.record);
  source.payload = to_payload(source.record, model);
  return source;
}

/// The supervisor's contact force limit at the task's largest set point (the safety figure of the sweeps).
double safety_limit_N(const Scenario& scenario) {
  double largest_setpoint_N = scenario.task.kind == task::TaskKind::drag ? scenario.task.drag_force_N : 0.0;
  for (const task::ForceSetpoint& sp : scenario.task.setpoints)
    largest_setpoint_N = std::max(largest_setpoint_N, sp.force_N);
  return std::max(scenario.supervisor.contact_force_factor * largest_setpoint_N,
                  scenario.supervisor.contact_force_floor_N);
}

SafetySummary safety_summary(const Scenario& scenario, const RunExtremes& x, const task::Supervisor& supervisor,
                             bool aborted, double t_task_start) {
  const auto& capsules = model::lwr4plus_link_capsules();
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

/// The task's outcome against the scenario's success criteria.
bool meets_criteria(const Scenario& scenario, const task::ContactTask& task, bool has_segments,
                    const ObjectSummary& object) {
  bool criteria = task.phase() == task::Phase::done && !task.safe_stopped() && has_segments;
  const SuccessCriteria& success = scenario.success;
  if (success.overhang_min_m) criteria = criteria && object.overhang_m && *object.overhang_m >= *success.overhang_min_m;
  if (success.displacement_min_m) criteria = criteria && object.displacement_m >= *success.displacement_min_m;
  if (success.button_travel_min_m) criteria = criteria && object.button_travel_max_m >= *success.button_travel_min_m;
  return criteria;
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
  } else if (g.dropped) {
    why << "the object fell out of the hand before it was put back";
  } else if (g.lift_m < kGraspLiftMin_m) {
    why << "the object rose " << g.lift_m << " m, below " << kGraspLiftMin_m << " m: the hand did not hold it";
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

/// Everything a run leaves in memory when its loop has ended.
struct FinishedRun {
  const Scenario& scenario;
  const RunOptions& options;
  const sim::SimulatedRobot& robot;
  const task::ContactTask& task;
  const task::Supervisor& supervisor;
  const ScenarioCycle& cycle;
  const PayloadSource& payload;
  double t_task_start;
  Pose T_ws_object_start;
  double wall_s;
};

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
  s.controller = task::to_string(run.options.controller);
  s.aborted = aborted;
  if (aborted) s.abort_reason = run.task.safe_stop_reason();
  s.sim_time_s = run.robot.measure().time_s;
  s.wall_time_s = run.wall_s;
  s.realtime_factor = s.sim_time_s / run.wall_s;
  s.calibration_sim_time_s = run.payload.calibration_time_s;
  s.force = metrics.force;
  s.tracking = metrics.tracking;
  const sim::GroundTruth truth = run.robot.ground_truth();
  s.object.displacement_m = (truth.T_ws_object.translation() - run.T_ws_object_start.translation()).head<2>().norm();
  if (scenario.world.object == sim::ObjectKind::ruler)
    s.object.overhang_m = overhang_of_ruler(scenario.world, truth.T_ws_object);
  s.object.button_travel_max_m = run.cycle.extremes().max_button_travel_m;
  s.success = meets_criteria(scenario, run.task, !segments.empty(), s.object);
  if (scenario.task.grasp.enabled) {
    s.grasp = grasp_summary(run.cycle.grasp(), run.task);
    s.success = s.success && s.grasp->success;
  }
  std::vector<double> step_us;
  step_us.reserve(run.cycle.records().size());
  for (const CycleRecord& r : run.cycle.records()) step_us.push_back(r.step_us);
  const io::SampleSummary steps = io::summarize_samples(step_us);
  s.control_step_us = {steps.median, steps.p99, steps.max};
  const io::CalibrationRecord& c = run.payload.record;
  s.calibration = {c.mass_kg, {c.com_m.x(), c.com_m.y(), c.com_m.z()}, c.residual_rms_N};
  s.safety = safety_summary(scenario, run.cycle.extremes(), run.supervisor, aborted, run.t_task_start);
  s.plant = plant_json(run.robot.config());
  s.seed = scenario.world.seed;
  s.table_height_offset_m = scenario.world.table.height_offset_m;
  for (const task::PhaseEvent& e : phase_events)
    s.phases.push_back({e.t_s, task::to_string(e.from), task::to_string(e.to), e.reason});
  return s;
}

void render_snapshot(const sim::SimulatedRobot& robot, const io::OutputDir& out, bool quiet) {
  try {
    sim::OffscreenRenderer renderer(robot.mj_model(), 960, 720);
    sim::write_png(out.file("snapshot.png"), renderer.render(robot.mj_data(), "overview"));
  } catch (const std::exception& e) {
    if (!quiet) std::cerr << "hfpc: snapshot skipped: " << e.what() << "\n";
  }
}

}  // namespace

int run_scenario(const RunOptions& options) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(HFPC_DEFAULT_URDF);
  PreparedRun prepared = prepare_run(options, model);
  const Scenario& scenario = prepared.scenario;
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / scenario.name;
  sim::SimulatedRobot simulated(scenario.world);
  simulated.reset(scenario.initial_q_rad);
  simulated.suspend_faults();  // injected faults belong to the task, not to the calibration
  simulated.ft_bias();         // report 4.2: bias with the hand still and free
  const auto wall_start = Clock::now();

  io::OutputDir out(out_dir);
  const PayloadSource payload = payload_for_run(prepared, simulated, model, out_dir, options.quiet);

  task::ContactTask task;
  task.configure(model, scenario.task, payload.payload);
  task::Supervisor supervisor;
  supervisor.configure(model, scenario.supervisor);
  SimRobotAdapter robot(simulated);
  const RobotMeasurement start = robot.measure();
  const double t_task_start = start.time_s;
  simulated.start_faults_at(t_task_start);
  const control::Outcome started = task.start(start.time_s, start, robot.applied_command_Nm());
  if (!started.ok) throw std::runtime_error("approach refused: " + started.message);

  RunLog log(out.file("log.csv"));
  const Pose T_ws_object_start = simulated.ground_truth().T_ws_object;
  io::ProgressBar progress(scenario.max_duration_s, options.quiet ? nullptr : stderr);
  const double dt = scenario.world.control_period_s;
  const auto max_cycles = static_cast<std::size_t>(scenario.max_duration_s / dt) + 16;
  ScenarioCycle cycle(model, task, supervisor, simulated, log, progress, max_cycles);
  // With a grasp the snapshot shows the hand holding the object (issue 12), else the end of the task.
  bool snapshot_taken = false;
  if (options.render && scenario.task.grasp.enabled)
    cycle.on_hold([&] {
      render_snapshot(simulated, out, options.quiet);
      snapshot_taken = true;
    });
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = kSafeStopGrace_s;
  limits.interrupt = &g_interrupt_requested;
  run_control_loop(robot, cycle, limits);
  progress.finish();
  const double t_end = robot.measure().time_s - t_task_start;
  log.close();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();

  std::vector<task::PhaseEvent> phase_events;
  const FinishedRun finished{scenario, options,      simulated,         task,  supervisor, cycle,
                             payload,  t_task_start, T_ws_object_start, wall_s};
  const RunSummary summary = build_summary(finished, phase_events);
  io::write_json_atomic(out.file("summary.json"), to_json(summary));

  if (options.figures) render_figures(out_dir, scenario, phase_events, t_end, options.quiet);
  if (options.render && !snapshot_taken) render_snapshot(simulated, out, options.quiet);
  if (!options.quiet) print_run_table(summary, out_dir);
  return 0;
}

}  // namespace hfpc::app
