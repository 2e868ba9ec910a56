// SPDX-License-Identifier: Apache-2.0
#include "app/run_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/config_command.hpp"
#include "app/control_loop.hpp"
#include "app/data_dir.hpp"
#include "app/payload_io.hpp"
#include "app/run_log.hpp"
#include "app/run_outputs.hpp"
#include "app/run_success.hpp"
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
#include "io/fri_robot.hpp"
#include "io/json_summary.hpp"
#include "io/realtime.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "model/collision_geometry.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/offscreen_renderer.hpp"
#include "sim/simulated_robot.hpp"
#include "task/phase_plan.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

std::atomic<bool> g_interrupt_requested{false};

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names = {"log.csv",          "summary.json",    "scenario.resolved.yaml",
                                                 "force.png",        "tracking.png",    "snapshot.png",
                                                 "calibration.yaml", "calibration.json"};
  return names;
}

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
  std::string calibration_path;  ///< of calibration_record
  std::string resolved_yaml;     ///< scenario.resolved.yaml
};

/// scenario.resolved.yaml: the scenario file with every override of the command line applied (--set, --seed as
/// world.seed, --calibration as calibration.file), so that `hfpc run scenario.resolved.yaml --controller C`
/// repeats the run.
std::string resolved_run_yaml(const RunOptions& options, const PreparedRun& run) {
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("world.seed=" + std::to_string(*options.seed));
  if (!run.calibration_path.empty())
    overrides.push_back("calibration.file=\"" +
                        std::filesystem::absolute(run.calibration_path).lexically_normal().string() + "\"");
  return "# " + io::hfpc_version_line() + ": " + std::filesystem::absolute(options.scenario_file).string() +
         " resolved (--controller " + task::to_string(options.controller) + ")\n" +
         scenario_yaml_with_overrides(options.scenario_file, overrides);
}

/// Removes the outputs of an earlier run from out_dir, and says which foreign files it leaves there. An input of
/// this run that sits there under an output's name (--calibration DIR/calibration.yaml) is kept.
void clear_earlier_outputs(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& inputs,
                           bool quiet) {
  std::vector<std::string> own, known = {"run.log"};
  for (const std::string& name : run_output_names()) {
    bool is_input = false;
    for (const std::filesystem::path& input : inputs) {
      std::error_code ec;
      is_input = is_input || std::filesystem::equivalent(out_dir / name, input, ec);
    }
    (is_input ? known : own).push_back(name);
  }
  const io::ClearedOutputs cleared = io::clear_outputs(out_dir, own, known);
  if (quiet) return;
  for (const std::filesystem::path& p : cleared.foreign)
    std::cerr << "hfpc: warning: " << p.string() << " is not an hfpc output; left alone\n";
}

PreparedRun prepare_run(const RunOptions& options, const model::RobotModel& model) {
  PreparedRun run{load_scenario(options.scenario_file, options.overrides, model), std::nullopt, {}, {}};
  Scenario& scenario = run.scenario;
  scenario.world.urdf_path = robot_urdf_path().string();
  if (options.seed) scenario.world.seed = *options.seed;
  scenario.task.mode = options.controller;
  const std::string calibration_path =
      options.calibration_file ? options.calibration_file->string() : scenario.calibration_file;
  if (!calibration_path.empty()) {
    run.calibration_path = calibration_path;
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
  run.resolved_yaml = resolved_run_yaml(options, run);
  return run;
}

/// The payload the task compensates: the calibration file's, tared again here (its offsets belong to the bias of
/// that calibration run), or identified now in simulation (calibration.yaml/json written to out_dir).
struct PayloadSource {
  sensing::PayloadParameters payload;
  io::CalibrationRecord record;
  double calibration_time_s = 0.0;
  std::string calibration_file;  ///< absolute; empty: identified in this run
};

PayloadSource payload_for_run(PreparedRun& run, sim::SimulatedRobot& simulated, const model::RobotModel& model,
                              const std::filesystem::path& out_dir, bool quiet) {
  const Scenario& scenario = run.scenario;
  PayloadSource source;
  if (run.calibration_record) {
    source.record = *run.calibration_record;
    source.calibration_file = std::filesystem::absolute(run.calibration_path).lexically_normal().string();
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
  const sim::SimulatedRobot* robot;  ///< nullptr: a real robot, no ground truth
  double robot_time_s;               ///< the robot's clock at the end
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

void render_snapshot(const sim::SimulatedRobot& robot, const io::OutputDir& out, bool quiet) {
  try {
    sim::OffscreenRenderer renderer(robot.mj_model(), 960, 720);
    sim::write_png(out.file("snapshot.png"), renderer.render(robot.mj_data(), "overview"));
  } catch (const std::exception& e) {
    if (!quiet) std::cerr << "hfpc: snapshot skipped: " << e.what() << "\n";
  }
}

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

/// `hfpc run --robot fri://... --ft netft://...`: the same task, supervisor and outputs as in the simulator, on
/// the robot behind FRI (io::FriRobot); no ground truth.
int run_remote_scenario(const RunOptions& options, const model::RobotModel& model, PreparedRun& prepared) {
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
  const auto max_cycles = static_cast<std::size_t>((scenario.max_duration_s + kSafeStopGrace_s) / dt) + 16;
  config.max_cycles = max_cycles;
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
  ScenarioCycle cycle(model, task, supervisor, nullptr, log ? &*log : nullptr, progress, max_cycles, plan,
                      options.log.every_n_cycles);

  const auto link_step = [&](bool ok, const char* what) {
    if (ok) return;
    io::leave_realtime(rt);
    throw std::runtime_error(std::string("fri: ") + what + ": " + robot.last_error());
  };
  if (!options.quiet)
    std::cerr << "hfpc: waiting for FRI measurements on " << fri_host << ":" << robot.fri().local_port()
              << " and Net F/T records from " << ft_host << ":" << ft_port << "\n";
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
  summary.remote = remote;
  io::write_json_atomic(out.file("summary.json"), to_json(summary));
  if (options.figures && log)
    render_figures(out_dir, scenario, phase_events, robot_time_end_s - t_task_start, options.quiet, false);
  if (!options.quiet) print_run_table(summary, out_dir);
  if (loop.interrupted) return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailed;
}

}  // namespace

int run_scenario(const RunOptions& options) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(robot_urdf_path());
  PreparedRun prepared = prepare_run(options, model);
  if (options.robot_url) return run_remote_scenario(options, model, prepared);
  if (options.ft_url) throw io::ConfigError("--ft " + *options.ft_url + " needs --robot fri://HOST:PORT");
  const Scenario& scenario = prepared.scenario;
  const std::filesystem::path out_dir =
      options.out_dir ? *options.out_dir : std::filesystem::path("runs") / scenario.name;
  sim::SimulatedRobot simulated(scenario.world);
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
      render_snapshot(simulated, out, options.quiet);
      snapshot_taken = true;
    });
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = kSafeStopGrace_s;
  limits.interrupt = &g_interrupt_requested;
  const LoopResult loop = run_control_loop(robot, cycle, limits);
  progress.finish();
  const double t_end = robot.measure().time_s - t_task_start;
  if (log) log->close();
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();

  std::vector<task::PhaseEvent> phase_events;
  const FinishedRun finished{scenario, options, &simulated,   robot.measure().time_s, task,  supervisor,
                             cycle,    payload, t_task_start, T_ws_object_start,      wall_s};
  const RunSummary summary = build_summary(finished, phase_events);
  io::write_json_atomic(out.file("summary.json"), to_json(summary));

  if (options.figures && log) render_figures(out_dir, scenario, phase_events, t_end, options.quiet);
  if (options.render && !snapshot_taken) render_snapshot(simulated, out, options.quiet);
  if (!options.quiet) print_run_table(summary, out_dir);
  if (loop.interrupted) return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailed;
}

}  // namespace hfpc::app
