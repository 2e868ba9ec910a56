// SPDX-License-Identifier: Apache-2.0
#include "app/run_scenario.hpp"
#include "app/arm_file.hpp"

#include <chrono>
#include <iostream>

#include "app/control_loop.hpp"
#include "app/data_dir.hpp"
#include "app/payload_io.hpp"
#include "app/run_log.hpp"
#include "app/run_outputs.hpp"
#include "app/run_parts.hpp"
#include "app/run_video.hpp"
#include "app/sim_calibration.hpp"
#include "app/sim_robot_adapter.hpp"
#include "app/tare.hpp"
#include "io/config.hpp"
#include "io/console.hpp"
#include "io/json_summary.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/offscreen_renderer.hpp"
#include "task/phase_plan.hpp"

namespace hfpc::app {

std::atomic<bool> g_interrupt_requested{false};

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names = {"log.csv",          "summary.json",    "scenario.resolved.yaml",
                                                 "force.png",        "tracking.png",    "snapshot.png",
                                                 "calibration.yaml", "calibration.json"};
  return names;
}

namespace {

PayloadSource payload_for_run(PreparedRun& run, sim::SimulatedRobot& simulated, const model::RobotModel& model,
                              const std::filesystem::path& out_dir, bool quiet) {
  const Scenario& scenario = run.scenario;
  PayloadSource source;
  if (run.calibration_record) {
    source.record = *run.calibration_record;
    source.calibration_file = std::filesystem::absolute(run.calibration_path).lexically_normal().string();
    SimRobotAdapter robot(simulated);
    source.payload = tare_payload_offsets(robot, model, scenario.task.approach, scenario.arm.frames.sensor,
                                          to_payload(source.record, model));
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

}  // namespace

void render_snapshot(const sim::SimulatedRobot& robot, const io::OutputDir& out, bool quiet, const char* camera) {
  try {
    sim::OffscreenRenderer renderer(robot.mj_model(), 960, 720);
    sim::write_png(out.file("snapshot.png"), renderer.render(robot.mj_data(), camera));
  } catch (const std::exception& e) {
    if (!quiet) std::cerr << "hfpc: snapshot skipped: " << e.what() << "\n";
  }
}

int run_scenario(const RunOptions& options) {
  const model::RobotModel model = load_scenario_arm(options.scenario_file, options.overrides).model;
  PreparedRun prepared = prepare_run(options, model);
  if (options.robot_url) return run_remote_scenario(options, model, prepared);
  if (options.ft_url) throw io::ConfigError("--ft " + *options.ft_url + " needs --robot fri://HOST:PORT");
  if (options.video) check_video_option(*options.video);
  const Scenario& scenario = prepared.scenario;
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / scenario.name;
  sim::SimulatedRobot simulated(scenario.world);
  std::optional<RunVideo> video;
  if (options.video)
    video.emplace(simulated, *options.video, scenario.name + " (" + to_string(options.controller) + ")");
  simulated.reset(scenario.initial_q_rad);
  simulated.suspend_faults();  // injected faults belong to the task, not to the calibration
  simulated.ft_bias();         // report 4.2: bias with the hand still and free
  const auto wall_start = Clock::now();

  clear_earlier_outputs(out_dir, {options.scenario_file, prepared.calibration_path}, options.quiet);
  io::OutputDir out(out_dir);
  out.write_text("scenario.resolved.yaml", prepared.resolved_yaml);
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

  std::optional<RunLog> log;
  if (options.log.enabled()) log.emplace(out.file("log.csv"));
  const Pose T_ws_object_start = simulated.ground_truth().T_ws_object;
  const task::PhasePlan plan = task::plan_phases(scenario.task);
  io::ProgressBar progress(plan.total_s(), options.quiet ? nullptr : stderr);
  const double dt = scenario.world.control_period_s;
  const auto max_cycles = static_cast<std::size_t>(scenario.max_duration_s / dt) + 16;
  ScenarioCycle cycle(model, task, supervisor, &simulated, log ? &*log : nullptr, progress, max_cycles, plan,
                      options.log.every_n_cycles);
  // With a grasp the snapshot shows the hand holding the object (issue 12), else the end of the task.
  bool snapshot_taken = false;
  if (options.render && scenario.task.grasp.enabled)
    cycle.on_hold([&] {
      render_snapshot(simulated, out, options.quiet, sim::mjcf_names::grasp_camera);
      snapshot_taken = true;
    });
  if (video) film_cycles(cycle, *video);
  if (options.watch) options.watch(cycle, simulated);
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = kSafeStopGrace_s;
  limits.interrupt = &g_interrupt_requested;
  const LoopResult loop = run_control_loop(robot, cycle, limits);
  progress.finish();
  if (video) finish_run_video(*video, options.quiet);
  const double t_end = robot.measure().time_s - t_task_start;
  if (log) log->close();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();

  std::vector<task::PhaseEvent> phase_events;
  const FinishedRun finished{scenario, options, &simulated,   robot.measure().time_s, task,  supervisor,
                             cycle,    payload, t_task_start, T_ws_object_start,      wall_s};
  const RunSummary summary = build_summary(finished, phase_events);
  io::write_json_atomic(out.file("summary.json"), to_json(summary));

  if (options.figures && log) render_figures(out_dir, scenario, phase_events, t_end, options.quiet);
  if (options.render && !snapshot_taken) render_snapshot(simulated, out, options.quiet, sim::mjcf_names::camera);
  if (!options.quiet) print_run_table(summary, out_dir);
  if (loop.interrupted) return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailed;
}

}  // namespace hfpc::app
