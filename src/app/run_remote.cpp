// SPDX-License-Identifier: Apache-2.0
#include <chrono>
#include <iostream>

#include "app/control_loop.hpp"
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

/// The link's counters for summary.json.
nlohmann::json link_counters_json(const io::FriRobot& robot) {
  const io::FriRobotCounters& r = robot.counters();
  const io::FriRemoteCounters& f = robot.fri().counters();
  const io::NetFtCounters& n = robot.ft().counters();
  return {{"cycles", r.cycles},
          {"measurement_timeouts", r.measurement_timeouts},
          {"cycles_without_torque", r.cycles_without_torque},
          {"ft_stale_cycles", r.ft_stale_cycles},
          {"fri",
           {{"datagrams", f.datagrams},
            {"measurements", f.measurements},
            {"answers", f.answers},
            {"answers_with_torque", f.answers_with_torque},
            {"wrong_size", f.wrong_size},
            {"wrong_datagram_id", f.wrong_datagram_id},
            {"invalid_enum", f.invalid_enum},
            {"non_finite", f.non_finite},
            {"superseded", f.superseded},
            {"duplicates", f.sequence.duplicates},
            {"out_of_order", f.sequence.out_of_order},
            {"lost", f.sequence.lost},
            {"resyncs", f.sequence.resyncs},
            {"non_finite_torque", f.non_finite_torque},
            {"send_errors", f.send_errors},
            {"krc_answer_rate", robot.fri().measurement().answer_rate},
            {"krc_miss_counter", robot.fri().measurement().miss_counter}}},
          {"netft",
           {{"datagrams", n.datagrams},
            {"records", n.records},
            {"wrong_size", n.wrong_size},
            {"status_errors", n.status_errors},
            {"latched_status", robot.ft().latched_status()},
            {"foreign", n.foreign},
            {"duplicates", n.sequence.duplicates},
            {"out_of_order", n.sequence.out_of_order},
            {"lost", n.sequence.lost}}}};
}

/// HOST and PORT of "SCHEME://HOST[:PORT]" (bad input: io::ConfigError naming the option).
std::pair<std::string, std::uint16_t> parse_url(const std::string& option, const std::string& url,
                                                const std::string& scheme, std::optional<std::uint16_t> default_port) {
  const std::string prefix = scheme + "://";
  const auto bad = [&](const std::string& why) {
    return io::ConfigError(option + " " + url + ": " + why + " (expected " + prefix + "HOST" +
                           (default_port ? "[:PORT]" : ":PORT") + ", HOST a dotted IPv4 address)");
  };
  if (url.rfind(prefix, 0) != 0) throw bad("not a " + prefix + " address");
  const std::string rest = url.substr(prefix.size());
  const std::size_t colon = rest.find(':');
  const std::string host = rest.substr(0, colon);
  std::uint16_t port = default_port.value_or(0);
  if (colon != std::string::npos) {
    const std::string digits = rest.substr(colon + 1);
    if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos ||
        std::stoul(digits) > 65535)
      throw bad("the port is not a number in [0, 65535]");
    port = static_cast<std::uint16_t>(std::stoul(digits));
  } else if (!default_port) {
    throw bad("no port");
  }
  try {
    io::make_endpoint(host, port);
  } catch (const io::UdpError& e) {
    throw bad(e.what());
  }
  return {host, port};
}

/// How long the set-up waits for the link (the first datagrams, command mode).
constexpr std::chrono::milliseconds kConnectTimeout{5000};
constexpr std::chrono::milliseconds kModeSwitchTimeout{3000};
/// Cycles the F/T bias is given to show in the stream before the tare averages it.
constexpr int kBiasSettleCycles = 20;

/// The link's configuration from --robot, --ft and the scenario (bad input: io::ConfigError naming the option).
io::FriRobotConfig fri_robot_config(const RunOptions& options, const PreparedRun& prepared) {
  const Scenario& scenario = prepared.scenario;
  if (!options.ft_url)
    throw io::ConfigError("--robot " + *options.robot_url + " needs --ft netft://HOST[:PORT] (the F/T sensor)");
  const auto [fri_host, fri_port] = parse_url("--robot", *options.robot_url, "fri", std::nullopt);
  const auto [ft_host, ft_port] = parse_url("--ft", *options.ft_url, "netft", io::netft::kRdtPort);
  if (!prepared.calibration_record)
    throw io::ConfigError(
        "--robot " + *options.robot_url +
        ": the payload calibration does not run over FRI: give --calibration FILE (or calibration.file), a "
        "calibration.yaml from `hfpc calibrate` (e.g. --from-csv with readings recorded on the arm); the offsets "
        "are tared again on the robot");
  if (scenario.supervisor.ft_stale_cycles <= 0)
    throw io::ConfigError(
        scenario.file.string() +
        ": supervisor.ft_stale_cycles = 0 turns the stale-F/T check off; over Net F/T it is what stops the task "
        "when the stream stalls: must be > 0 with --robot");
  io::FriRobotConfig config;
  config.fri.bind_address = fri_host;
  config.fri.port = fri_port;
  config.ft.sensor_address = ft_host;
  config.ft.sensor_port = ft_port;
  config.ft.bind_address = fri_host == "127.0.0.1" ? "127.0.0.1" : "0.0.0.0";
  config.ft.counts = {options.ft_counts_per_N, options.ft_counts_per_Nm};
  try {
    config.ft.counts.validate();
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError(std::string("--ft-counts-per-N / --ft-counts-per-Nm: ") + e.what());
  }
  const double dt = scenario.world.control_period_s;
  config.control_period_s = dt;
  config.max_cycles = static_cast<std::size_t>((scenario.max_duration_s + kSafeStopGrace_s) / dt) + 16;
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
  const io::FriRobotConfig config = fri_robot_config(options, prepared);
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / scenario.name;

  const io::RealtimeSetup rt = io::enter_realtime(80);
  if (!options.quiet) std::cerr << "hfpc: real time: " << rt.message << "\n";
  io::FriRobot robot(config);  // UdpError: the port cannot be bound (exit 1)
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

  const auto link_step = [&](bool ok, const char* what) {
    if (ok) return;
    io::leave_realtime(rt);
    throw std::runtime_error(std::string("fri: ") + what + ": " + robot.last_error());
  };
  if (!options.quiet)
    std::cerr << "hfpc: waiting for FRI measurements on " << config.fri.bind_address << ":" << robot.fri().local_port()
              << " and Net F/T records from " << config.ft.sensor_address << ":" << config.ft.sensor_port << "\n";
  link_step(robot.connect(kConnectTimeout), "connect");
  link_step(robot.bias_ft(kBiasSettleCycles), "F/T bias");  // report 4.2: the hand still and free
  link_step(robot.enter_command_mode(kModeSwitchTimeout), "command mode");
  if (!options.quiet) std::cerr << "hfpc: KRC in command mode; taring the F/T offsets\n";

  PayloadSource payload;
  payload.record = *prepared.calibration_record;
  payload.payload = tare_payload_offsets(robot, model, scenario.task.approach, to_payload(payload.record, model));
  task.configure(model, scenario.task, payload.payload);
  const RobotMeasurement start = robot.measure();
  const double t_task_start = start.time_s;
  const control::Outcome started = task.start(start.time_s, start, robot.applied_command_Nm());
  if (!started.ok) {
    robot.leave_command_mode(kModeSwitchTimeout);
    io::leave_realtime(rt);
    throw std::runtime_error("approach refused: " + started.message);
  }
  robot.clear_round_trips();  // the task's only
  const std::uint32_t krc_misses_at_start = robot.fri().measurement().miss_counter;
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = kSafeStopGrace_s;
  limits.interrupt = &g_interrupt_requested;
  const LoopResult loop = run_control_loop(robot, cycle, limits);
  const double robot_time_end_s = robot.measure().time_s;
  const std::uint32_t krc_misses_in_task = robot.fri().measurement().miss_counter - krc_misses_at_start;
  const bool back_in_monitor = robot.connected() && robot.leave_command_mode(kModeSwitchTimeout);
  io::leave_realtime(rt);
  progress.finish();
  if (log) log->close();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (!options.quiet) {
    if (loop.end == LoopEnd::robot_lost) std::cerr << "hfpc: the FRI link was lost (no measurement)\n";
    if (!back_in_monitor) std::cerr << "hfpc: the KRC did not confirm monitor mode at the end\n";
  }

  std::vector<task::PhaseEvent> phase_events;
  const FinishedRun finished{scenario, options, nullptr,      robot_time_end_s, task,  supervisor,
                             cycle,    payload, t_task_start, Pose::Identity(), wall_s};
  RunSummary summary = build_summary(finished, phase_events);
  summary.remote = remote_summary(options, robot, rt, krc_misses_in_task);
  io::write_json_atomic(out.file("summary.json"), to_json(summary));
  if (options.figures && log)
    render_figures(out_dir, scenario, phase_events, robot_time_end_s - t_task_start, options.quiet, false);
  if (!options.quiet) print_run_table(summary, out_dir);
  if (loop.interrupted) return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailed;
}

}  // namespace hfpc::app
