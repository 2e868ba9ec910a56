// SPDX-License-Identifier: Apache-2.0
#include "app/fri_check.hpp"
#include "app/arm_file.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_commands.hpp"
#include "app/control_loop.hpp"
#include "app/data_dir.hpp"
#include "app/exit_codes.hpp"
#include "app/scenario.hpp"
#include "control/approach_controller.hpp"
#include "io/config.hpp"
#include "io/json_summary.hpp"
#include "io/statistics.hpp"
#include "io/version.hpp"
#include "model/enum_names.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

namespace {

constexpr std::array<EnumName<FriCheckStep>, 3> kStepNames{{
    {FriCheckStep::monitor, "monitor"},
    {FriCheckStep::zero_torque, "zero-torque"},
    {FriCheckStep::hold, "hold"},
}};

FriCheckStep step_from_string(const std::string& name) {
  for (const EnumName<FriCheckStep>& step : kStepNames)
    if (name == step.name) return step.value;
  throw io::ConfigError("--step: '" + name + "' is not one of " + enum_names(kStepNames));
}

std::vector<std::string> step_names() {
  std::vector<std::string> names;
  for (const EnumName<FriCheckStep>& step : kStepNames) names.emplace_back(step.name);
  return names;
}

/// The KRC's answer rate (its last 100 datagrams) the monitor step needs, as the checklist asks (docs/fri.md).
constexpr double kMinAnswerRate = 0.99;

/// One step as a cycle of the control loop: zero torque, or the hold of the pose at activation; the supervisor's
/// verdict in command mode; and what the verdict needs (deviation from the start, link quality).
class FriCheckCycle final : public CycleHandler {
 public:
  FriCheckCycle(const FriCheckOptions& options, const model::RobotModel& model, const Scenario& scenario,
                const io::FriRobot& robot, task::Supervisor& supervisor)
      : options_(options), robot_(robot), supervisor_(supervisor), q_start_rad_(robot.measure().q_msr_rad) {
    hold_.configure(model, scenario.task.approach);
    hold_.activate(robot.measure(), robot.applied_command_Nm());
    limit_rad_ = options.step == FriCheckStep::zero_torque ? options.max_drift_rad : options.max_deviation_rad;
  }

  std::optional<RobotCommand> update(const CycleContext& cycle) override {
    const RobotMeasurement& m = cycle.measurement;
    if (cycle.interrupt_requested || cycle.t_s >= options_.duration_s) return std::nullopt;
    for (int j = 0; j < kNumJoints; ++j) {
      const double deviation = std::abs(m.q_msr_rad[j] - q_start_rad_[j]);
      if (deviation > max_deviation_rad_) {
        max_deviation_rad_ = deviation;
        max_deviation_joint_ = j;
      }
    }
    if (options_.step == FriCheckStep::monitor) return RobotCommand{};
    if (!m.torque_accepted) return fail("the KRC left command mode (or the link quality fell below BAD)");
    if (max_deviation_rad_ > limit_rad_)
      return fail(options_.step == FriCheckStep::zero_torque ? "a joint drifted beyond --max-drift-rad"
                                                             : "a joint deviated beyond --max-deviation-rad");
    const RobotCommand command =
        options_.step == FriCheckStep::hold ? hold_.update(m.time_s, cycle.dt_s, m) : RobotCommand{};
    const task::SupervisorVerdict verdict = supervisor_.check(m.time_s, cycle.dt_s, m, status_, command);
    if (!verdict.ok()) return fail(verdict.reason);
    return command;
  }

  void record(const CycleContext&, const RobotCommand&, double) override {
    const io::FriMeasurement& f = robot_.fri().measurement();
    ++quality_cycles_[static_cast<std::size_t>(f.quality)];
    if (f.state == io::fri::State::command) ++command_cycles_;
    max_krc_latency_s_ = std::max(max_krc_latency_s_, f.latency_s);
  }

  const char* failure() const { return failure_; }
  double max_deviation_rad() const { return max_deviation_rad_; }
  int max_deviation_joint() const { return max_deviation_joint_; }
  const JointVector& q_start_rad() const { return q_start_rad_; }
  const std::array<std::uint64_t, 4>& quality_cycles() const { return quality_cycles_; }
  std::uint64_t command_cycles() const { return command_cycles_; }
  double max_krc_latency_s() const { return max_krc_latency_s_; }

 private:
  std::optional<RobotCommand> fail(const char* reason) {
    failure_ = reason;
    return std::nullopt;
  }

  const FriCheckOptions& options_;
  const io::FriRobot& robot_;
  task::Supervisor& supervisor_;
  control::ApproachController hold_;
  task::TaskStatus status_;  ///< approach phase: no workspace box, no contact force set point
  JointVector q_start_rad_;
  double limit_rad_ = 0.0;
  double max_deviation_rad_ = 0.0;
  int max_deviation_joint_ = -1;
  std::array<std::uint64_t, 4> quality_cycles_{};
  std::uint64_t command_cycles_ = 0;
  double max_krc_latency_s_ = 0.0;
  const char* failure_ = nullptr;
};

nlohmann::json joints_json(const JointVector& q) { return std::vector<double>(q.data(), q.data() + kNumJoints); }

/// The verdict of a step that ran: the first reason it fails, or empty.
/// The measurement rate is reported, not judged: a KRC sends at its cycle, so fewer measurements mean lost ones
/// (counted from sendSeqCount); krc-sim on a loaded PC sends late instead, which the KRC's own quality shows.
std::string failure_of(const FriCheckOptions& o, const FriCheckCycle& cycle, const io::FriRobot& robot,
                       const LoopResult& loop, bool back_in_monitor) {
  const io::FriRemoteCounters& f = robot.fri().counters();
  std::ostringstream why;
  if (cycle.failure() != nullptr)
    why << cycle.failure();
  else if (loop.end == LoopEnd::robot_lost)
    why << "the FRI link was lost (no measurement for 0.2 s)";
  else if (!back_in_monitor)
    why << "the KRC did not confirm monitor mode at the end";
  else if (f.wrong_size + f.wrong_datagram_id + f.non_finite + f.invalid_enum > 0)
    why << "faulty datagrams on the link (wrong size, wrong id, invalid or non-finite fields)";
  else if (o.step == FriCheckStep::monitor && robot.fri().measurement().answer_rate < kMinAnswerRate)
    why << "the KRC's answer rate " << robot.fri().measurement().answer_rate << " is below " << kMinAnswerRate;
  else if (f.sequence.lost + f.sequence.duplicates + f.sequence.out_of_order > 0)
    why << "measurements lost, duplicated or reordered on the link (sendSeqCount)";
  return why.str();
}

}  // namespace

CLI::App* add_fri_check_command(CLI::App& app, FriCheckCommandLine& c) {
  FriCheckOptions& o = c.options;
  CLI::App* cmd = app.add_subcommand(
      "fri-check",
      "The first-run checklist's steps 1-3 on the robot behind FRI (docs/fri.md), each ending back in monitor "
      "mode with a verdict: --step monitor (MON only: link rate, quality, round trip, joints), zero-torque (CMD with "
      "K = D = 0 and tau = 0: the drift), hold (CMD, a joint-space PD holding the pose at activation: the worst "
      "deviation)");
  cmd->add_option("scenario", o.scenario_file,
                  "Scenario file: its arm's control_period_s, supervisor.* limits and task.approach gains")
      ->required();
  cmd->add_option("--set", o.overrides, "Override a scenario key (repeatable), as for `hfpc run`");
  add_link_options(cmd, c.robot_url, o.link, "fri://HOST:PORT: where this PC receives the KRC's measurements");
  cmd->add_option("--step", c.step, "monitor | zero-torque | hold")
      ->capture_default_str()
      ->check(CLI::IsMember(step_names()));
  cmd->add_option("--duration-s", o.duration_s, "How long the step runs, s")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  cmd->add_option("--max-drift-rad", o.max_drift_rad, "zero-torque: fail (and stop) beyond this drift of a joint")
      ->capture_default_str()
      ->check(CLI::Range(1e-4, 1.0));
  cmd->add_option("--max-deviation-rad", o.max_deviation_rad, "hold: fail (and stop) beyond this deviation of a joint")
      ->capture_default_str()
      ->check(CLI::Range(1e-5, 1.0));
  cmd->add_option("--out", c.out_file, "Write a JSON summary of the step to this file");
  cmd->add_flag("--quiet", o.quiet, "Only the verdict line");
  return cmd;
}

int run_fri_check(const FriCheckCommandLine& c) {
  FriCheckOptions o = c.options;
  o.step = step_from_string(c.step);
  if (!(o.duration_s > 0.0 && o.duration_s <= 600.0)) throw io::ConfigError("--duration-s: allowed (0, 600] s");
  const std::optional<RemoteLinkOptions> link = link_options(c.robot_url, o.link);
  if (!link) throw io::ConfigError("fri-check: needs --robot fri://HOST:PORT and --ft netft://HOST[:PORT]");
  const model::RobotModel model = load_scenario_arm(o.scenario_file, o.overrides).model;
  const Scenario scenario = load_scenario(o.scenario_file, o.overrides, model);
  const double dt = scenario.world.control_period_s;
  RemoteSession session(fri_robot_config(*link, dt, static_cast<std::size_t>(o.duration_s / dt) + 64), o.quiet);
  io::FriRobot& robot = session.robot();
  session.connect();
  if (o.step != FriCheckStep::monitor) session.enter_command_mode();
  task::Supervisor supervisor;
  supervisor.configure(model, scenario.supervisor);
  FriCheckCycle cycle(o, model, scenario, robot, supervisor);
  robot.clear_round_trips();
  LoopLimits limits;
  limits.interrupt = &g_interrupt_requested;
  const auto wall_start = std::chrono::steady_clock::now();
  const LoopResult loop = run_control_loop(robot, cycle, limits);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const bool back_in_monitor = session.finish();
  const double rate_Hz = static_cast<double>(loop.cycles) / std::max(wall_s, 1e-9);
  const std::string failure = failure_of(o, cycle, robot, loop, back_in_monitor);
  const bool interrupted = loop.interrupted;
  const bool pass = failure.empty() && !interrupted;
  const io::SampleSummary trips = io::summarize_samples(robot.round_trips_us());
  const auto& quality = cycle.quality_cycles();
  nlohmann::json j = {
      {"hfpc", io::hfpc_version_json()},
      {"step", enum_name(kStepNames, o.step)},
      {"robot", link->robot_url},
      {"ft", link->ft_url},
      {"pass", pass},
      {"reason", interrupted ? "interrupted (SIGINT)" : failure},
      {"wall_time_s", wall_s},
      {"cycles", loop.cycles},
      {"command_mode_cycles", cycle.command_cycles()},
      {"measurement_rate_Hz", rate_Hz},
      {"krc_rate_Hz", 1.0 / dt},
      {"quality_cycles",
       {{"perfect", quality[3]}, {"ok", quality[2]}, {"bad", quality[1]}, {"unacceptable", quality[0]}}},
      {"krc_answer_rate", robot.fri().measurement().answer_rate},
      {"krc_latency_max_s", cycle.max_krc_latency_s()},
      {"round_trip_us", {{"median", trips.median}, {"p99", trips.p99}, {"max", trips.max}}},
      {"q_start_rad", joints_json(cycle.q_start_rad())},
      {"q_end_rad", joints_json(robot.measure().q_msr_rad)},
      {"max_deviation_rad", cycle.max_deviation_rad()},
      {"max_deviation_joint", cycle.max_deviation_joint() + 1},
      {"back_in_monitor", back_in_monitor},
      {"counters", link_counters_json(robot)}};
  if (!c.out_file.empty()) io::write_json_atomic(c.out_file, j);
  std::cout << "hfpc fri-check " << enum_name(kStepNames, o.step) << ": " << (pass ? "PASS" : "FAIL") << ": "
            << loop.cycles << " cycles at " << rate_Hz << " Hz, quality PERFECT/OK/BAD/UNACCEPTABLE " << quality[3]
            << "/" << quality[2] << "/" << quality[1] << "/" << quality[0] << ", round trip median " << trips.median
            << " us (p99 " << trips.p99 << "), worst joint deviation " << cycle.max_deviation_rad() << " rad (joint "
            << cycle.max_deviation_joint() + 1 << "), back in MON: " << (back_in_monitor ? "yes" : "no")
            << (pass ? std::string() : "; " + j["reason"].get<std::string>()) << "\n";
  if (interrupted) return kExitInterrupted;
  return pass ? kExitSuccess : kExitFailed;
}

}  // namespace hfpc::app
