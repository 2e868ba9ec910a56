// SPDX-License-Identifier: Apache-2.0
#include <chrono>
#include <iostream>

#include "app/control_loop.hpp"
#include "app/fri_link.hpp"
#include "app/payload_io.hpp"
#include "app/run_log.hpp"
#include "app/run_outputs.hpp"
#include "app/run_parts.hpp"
#include "app/tare.hpp"
#include "io/config.hpp"
#include "io/console.hpp"
#include "io/fri_robot.hpp"
#include "io/json_summary.hpp"
#include "io/realtime.hpp"
#include "io/statistics.hpp"
#include "task/phase_plan.hpp"

namespace hfpc::app {

namespace {

/// The link's configuration from --robot, --ft and the scenario (bad input: io::ConfigError naming the option).
io::FriRobotConfig remote_config(const RunOptions& options, const PreparedRun& prepared) {
  const Scenario& scenario = prepared.scenario;
  const RemoteLinkOptions link{*options.robot_url, options.ft_url.value_or(""), options.ft_counts_per_N,
                               options.ft_counts_per_Nm};
  const double dt = scenario.world.control_period_s;
  const io::FriRobotConfig config =
      fri_robot_config(link, dt, static_cast<std::size_t>((scenario.max_duration_s + kSafeStopGrace_s) / dt) + 16);
  // The payload is identified on the arm by its own command (docs/fri.md, "Calibrating over FRI"): a tour of the
  // whole workspace is a step the user takes on purpose, once per hand, not a side effect of a contact task.
  if (!prepared.calibration_record)
    throw io::ConfigError("--robot " + link.robot_url +
                          ": no payload calibration: identify it on the arm first with\n  hfpc calibrate " +
                          options.scenario_file.string() + " --robot " + link.robot_url + " --ft " + link.ft_url +
                          " --out runs/calibration\nthen give --calibration runs/calibration/calibration.yaml (or "
                          "calibration.file); the offsets are tared again on the robot before the task");
  if (scenario.supervisor.ft_stale_s <= 0.0)
    throw io::ConfigError(
        scenario.file.string() +
        ": supervisor.ft_stale_s = 0 turns the stale-F/T check off; over Net F/T it is what stops the task "
        "when the stream stalls: must be > 0 with --robot");
  return config;
}

/// summary.json's "remote" block: the round trip over the task, the real-time grants and the link's counters.
RemoteSummary remote_summary(const RunOptions& options, const io::FriRobot& robot, const io::RealtimeSetup& rt,
                             std::uint32_t krc_misses_in_task) {
  RemoteSummary remote;
  remote.robot = *options.robot_url;
  remote.ft = *options.ft_url;
  const io::SampleSummary trips = io::summarize_samples(robot.round_trips_us());
  remote.round_trip_us = {trips.median, trips.p99, trips.max};
  remote.round_trips = robot.round_trips_us().size();
  remote.realtime_priority = rt.fifo;
  remote.memory_locked = rt.locked;
  remote.counters = link_counters_json(robot);
  // The KRC's own count of answers it did not get in time, over the task (each one held the last command).
  remote.counters["krc_missed_answers_in_task"] = krc_misses_in_task;
  return remote;
}

}  // namespace

int run_remote_scenario(const RunOptions& options, const model::RobotModel& model, PreparedRun& prepared) {
  const Scenario& scenario = prepared.scenario;
  const io::FriRobotConfig config = remote_config(options, prepared);
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / scenario.name;

  RemoteSession session(config, options.quiet);  // UdpError: the port cannot be bound (exit 1)
  io::FriRobot& robot = session.robot();
  const auto wall_start = Clock::now();
  io::OutputDir out(out_dir);
  std::optional<RunLog> log;
  if (options.log.enabled()) log.emplace(out.file("log.csv"), false);
  task::ContactTask task;
  task::Supervisor supervisor;
  supervisor.configure(model, scenario.supervisor);
  const task::PhasePlan plan = task::plan_phases(scenario.task);
  io::ProgressBar progress(plan.total_s(), options.quiet ? nullptr : stderr);
  ScenarioCycle cycle(model, task, supervisor, nullptr, log ? &*log : nullptr, progress, config.max_cycles, plan,
                      options.log.every_n_cycles);
  session.connect();
  session.bias_ft();  // report 4.2: the hand still and free
  session.enter_command_mode();
  if (!options.quiet) std::cerr << "hfpc: taring the F/T offsets\n";

  PayloadSource payload;
  payload.record = *prepared.calibration_record;
  payload.payload = tare_payload_offsets(robot, model, scenario.task.approach, scenario.arm.frames.sensor,
                                         to_payload(payload.record, model));
  task.configure(model, scenario.task, payload.payload);
  const RobotMeasurement start = robot.measure();
  const double t_task_start = start.time_s;
  const control::Outcome started = task.start(start.time_s, start, robot.applied_command_Nm());
  if (!started.ok) throw std::runtime_error("approach refused: " + started.message);  // ~RemoteSession: MON
  robot.clear_round_trips();                                                          // the task's only
  const std::uint32_t krc_misses_at_start = robot.fri().measurement().miss_counter;
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = kSafeStopGrace_s;
  limits.interrupt = &g_interrupt_requested;
  const LoopResult loop = run_control_loop(robot, cycle, limits);
  const double robot_time_end_s = robot.measure().time_s;
  const std::uint32_t krc_misses_in_task = robot.fri().measurement().miss_counter - krc_misses_at_start;
  session.finish();  // MON, normal scheduling
  progress.finish();
  if (log) log->close();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (!options.quiet && loop.end == LoopEnd::robot_lost) std::cerr << "hfpc: the FRI link was lost (no measurement)\n";

  std::vector<task::PhaseEvent> phase_events;
  const FinishedRun finished{scenario, options, nullptr,      robot_time_end_s, task,  supervisor,
                             cycle,    payload, t_task_start, Pose::Identity(), wall_s};
  RunSummary summary = build_summary(finished, phase_events);
  summary.remote = remote_summary(options, robot, session.realtime(), krc_misses_in_task);
  io::write_json_atomic(out.file("summary.json"), to_json(summary));
  if (options.figures && log)
    render_figures(out_dir, scenario, phase_events, robot_time_end_s - t_task_start, options.quiet, false);
  if (!options.quiet) print_run_table(summary, out_dir);
  if (loop.interrupted) return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailed;
}

}  // namespace hfpc::app
