// SPDX-License-Identifier: Apache-2.0
#include "app/krc_sim.hpp"

#include <time.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/cli_checks.hpp"
#include "app/data_dir.hpp"
#include "app/run_scenario.hpp"
#include "app/scenario.hpp"
#include "io/config.hpp"
#include "io/console.hpp"
#include "io/fri_protocol.hpp"
#include "io/krc_state_machine.hpp"
#include "io/netft_rdt.hpp"
#include "io/statistics.hpp"
#include "io/udp_socket.hpp"
#include "model/kinematics.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {

namespace {

constexpr long kNsPerS = 1'000'000'000;

timespec now_monotonic() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t;
}

std::int64_t to_ns(const timespec& t) noexcept { return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec; }

timespec from_ns(std::int64_t ns) noexcept {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNsPerS);
  t.tv_nsec = static_cast<long>(ns % kNsPerS);
  return t;
}

io::fri::JointFloats to_floats(const JointVector& v) noexcept {
  io::fri::JointFloats f{};
  for (int j = 0; j < kNumJoints; ++j) f[static_cast<std::size_t>(j)] = static_cast<float>(v[j]);
  return f;
}

io::fri::Quality quality_from_string(const std::string& name) {
  if (name == "perfect") return io::fri::Quality::perfect;
  if (name == "ok") return io::fri::Quality::ok;
  if (name == "bad") return io::fri::Quality::bad;
  throw io::ConfigError("--start-quality: '" + name + "' is not one of perfect, ok, bad");
}

/// What the KRC computes from its own model (the plant's identified inertials, sim::SimulatedRobot::krc_model())
/// every cycle: the measurement datagram's model fields, and in monitor mode the KRL program's joint impedance
/// holding the pose at which monitor mode began (docs/fri.md, KRL: $STIFFNESS.AXISSTIFFNESS 1000 Nm/rad, normalised
/// damping 0.7: D_i = 2 x 0.7 x sqrt(K B_ii(q))).
class KrcModelTerms {
 public:
  static constexpr double kHoldStiffness_Nm_per_rad = 1000.0;
  static constexpr double kHoldDampingRatio = 0.7;

  explicit KrcModelTerms(const model::RobotModel& krc_model)
      : model_(krc_model), data_(krc_model), tcp_(krc_model.frame_id("palm")) {}

  /// msrJntPos (and cmdJntPos: with K = 0 the KRL set point adds no torque, krc-sim reports it at the measured
  /// position), msrJntTrq, msrCartPos (the TCP E in the base, 3 x 4 row major), the Jacobian (base axes, rows x y
  /// z rz ry rx), the mass matrix, the gravity torque, and estExtJntTrq as the static estimate tau_msr - g(q) (a
  /// real KRC also subtracts the arm's dynamics; krc-sim's tau_msr is the applied torque, so at rest this is the
  /// added torque plus the torque sensor's offset and noise). estExtTcpFT stays zero.
  void fill(const RobotMeasurement& m, io::fri::MsrData& msr) {
    msr.data.msr_jnt_pos = to_floats(m.q_msr_rad);
    msr.data.cmd_jnt_pos = msr.data.msr_jnt_pos;
    msr.data.msr_jnt_trq = to_floats(m.tau_msr_Nm);
    model::forward_kinematics(model_, data_, m.q_msr_rad);
    const JointVector& g = model::compute_gravity(model_, data_);
    msr.data.gravity = to_floats(g);
    msr.data.est_ext_jnt_trq = to_floats(m.tau_msr_Nm - g);
    B_ = model::compute_mass_matrix(model_, data_);
    for (int r = 0; r < kNumJoints; ++r)
      for (int c = 0; c < kNumJoints; ++c)
        msr.data.mass_matrix[static_cast<std::size_t>(r * kNumJoints + c)] = static_cast<float>(B_(r, c));
    const Pose T_b_tcp = model::frame_pose(model_, data_, tcp_);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        msr.data.msr_cart_pos[static_cast<std::size_t>(4 * r + c)] = static_cast<float>(T_b_tcp.linear()(r, c));
      msr.data.msr_cart_pos[static_cast<std::size_t>(4 * r + 3)] = static_cast<float>(T_b_tcp.translation()[r]);
    }
    model::frame_jacobian(model_, data_, tcp_, J_b_);
    constexpr int kFriRow[6] = {0, 1, 2, 5, 4, 3};  // FRI: x y z rz ry rx; hfpc: x y z rx ry rz
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < kNumJoints; ++c)
        msr.data.jacobian[static_cast<std::size_t>(r * kNumJoints + c)] = static_cast<float>(J_b_(kFriRow[r], c));
  }

  /// The monitor-mode hold at the mass matrix of the last fill(): K (q_hold - q) - D qd.
  JointVector monitor_hold_Nm(const JointVector& q_hold_rad, const JointVector& q_rad, const JointVector& qd_rad_s) {
    JointVector tau;
    for (int i = 0; i < kNumJoints; ++i) {
      const double damping = 2.0 * kHoldDampingRatio * std::sqrt(kHoldStiffness_Nm_per_rad * B_(i, i));
      tau[i] = kHoldStiffness_Nm_per_rad * (q_hold_rad[i] - q_rad[i]) - damping * qd_rad_s[i];
    }
    return tau;
  }

 private:
  const model::RobotModel& model_;
  model::RobotData data_;
  model::FrameId tcp_;
  JointMatrix B_ = JointMatrix::Identity();
  Jacobian J_b_ = Jacobian::Zero();
};

}  // namespace

CLI::App* add_krc_sim_command(CLI::App& app, KrcSimOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "krc-sim",
      "Serve a scenario's simulated robot over the network on 127.0.0.1, as a KUKA KRC with FRI 1.0 and an ATI "
      "Net F/T box would: every cycle a measurement datagram (916 bytes) goes to --fri-port and the answer "
      "(376 bytes) is taken from whoever answers; RDT requests on --ft-port start a stream of the simulated "
      "sensor to the requester. The KRC side starts in monitor mode (MON), switches to command mode (CMD) when the "
      "answers carry $FRI_FRM_INT[1] = 1 and the link quality is good enough, holds the last command on a missing "
      "answer and stops after --max-missed in a row; in MON its own joint impedance (1000 Nm/rad, damping 0.7) holds "
      "the "
      "pose at which MON began. The command delay and lost datagrams "
      "come from the network: world.plant.command_delay_cycles (unless --plant-delay-cycles) and "
      "lost_datagram_probability are set to 0. "
      "Runs in real time until Ctrl-C or --duration-s. docs/fri.md");
  cmd->add_option("scenario", o.scenario_file, "Scenario file (scenarios/*.yaml): its world and start pose")
      ->required();
  cmd->add_option("--fri-port", o.fri_port, "UDP port on 127.0.0.1 the measurements are sent to (the remote's)")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--ft-port", o.ft_port, "UDP port on 127.0.0.1 the simulated Net F/T listens on for RDT requests")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--cycle-ms", o.cycle_ms,
                  "FRI cycle time, ms (friOpen): a whole multiple of world.physics_timestep_s; replaces "
                  "world.control_period_s")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--duration-s", o.duration_s, "Stop after this many seconds of wall time (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--max-missed", o.max_missed,
                  "In CMD: consecutive missing answers (each holding the last command) before the KRC stops")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--start-quality", o.start_quality,
                  "Lowest link quality at which a CMD request is granted: perfect (as the public KRL examples), ok, "
                  "bad")
      ->capture_default_str()
      ->check(CLI::IsMember({"perfect", "ok", "bad"}));
  cmd->add_option("--answer-window", o.answer_window,
                  "Share of the cycle the KRC waits for the answer before stepping the robot")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 0.95));
  cmd->add_option("--plant-delay-cycles", o.plant_delay_cycles,
                  "Command delay the simulated plant adds on top of the network, cycles (world.plant."
                  "command_delay_cycles; 0: an answer in time acts from the next physics cycle, 1: as `hfpc run`)")
      ->capture_default_str()
      ->check(CLI::Range(0, 5));
  cmd->add_option("--counts-per-N", o.force_counts_per_N, "Net F/T force scale of the streamed records, counts/N")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  cmd->add_option("--counts-per-Nm", o.torque_counts_per_Nm, "Net F/T torque scale, counts/Nm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  cmd->add_option("--set", o.overrides, "Override a scenario key (repeatable), as for `hfpc run`");
  cmd->add_option("--seed", o.seed, "Random seed of the simulated sensor and plant (overrides world.seed)")
      ->check(seed_range());
  cmd->add_flag("--hold-until-command", o.hold_until_command,
                "Do not step the world before the first CMD cycle (the arm stands still at its start pose: for a "
                "comparison with the in-process run); by default the KRC's joint impedance holds it in MON");
  cmd->add_flag("--quiet", o.quiet, "Only errors; no events and no summary");
  return cmd;
}

int run_krc_sim(const KrcSimOptions& o) {
  // Everything is checked before a socket is opened.
  if (!(o.cycle_ms >= 1.0 && o.cycle_ms <= 100.0))
    throw io::ConfigError("--cycle-ms: " + std::to_string(o.cycle_ms) + " is out of range: allowed [1, 100] ms");
  if (!(o.duration_s >= 0.0 && std::isfinite(o.duration_s)))
    throw io::ConfigError("--duration-s: must be a finite number >= 0");
  if (!(o.answer_window >= 0.1 && o.answer_window <= 0.95))
    throw io::ConfigError("--answer-window: allowed [0.1, 0.95] of the cycle");
  const model::RobotModel model = model::RobotModel::from_urdf_file(robot_urdf_path());
  Scenario scenario = load_scenario(o.scenario_file, o.overrides, model);
  sim::WorldConfig world = scenario.world;
  world.urdf_path = robot_urdf_path().string();
  if (o.seed) world.seed = *o.seed;
  const double cycle_s = o.cycle_ms * 1e-3;
  const double steps = cycle_s / world.physics_timestep_s;
  if (std::abs(steps - std::round(steps)) > 1e-6)
    throw io::ConfigError("--cycle-ms: " + std::to_string(o.cycle_ms) +
                          " ms is not a whole multiple of world.physics_timestep_s (" +
                          std::to_string(world.physics_timestep_s * 1e3) + " ms)");
  world.control_period_s = cycle_s;
  const int delay_was = world.plant.command_delay_cycles;
  const double loss_was = world.plant.lost_datagram_probability;
  if (o.plant_delay_cycles < 0 || o.plant_delay_cycles > sim::PlantConfig::kMaxCommandDelayCycles)
    throw io::ConfigError("--plant-delay-cycles: allowed [0, 5]");
  world.plant.command_delay_cycles = o.plant_delay_cycles;  // 0: the delay is the network's
  world.plant.lost_datagram_probability = 0.0;

  io::KrcConfig krc_config;
  krc_config.cycle_s = cycle_s;
  krc_config.max_consecutive_misses = o.max_missed;
  krc_config.min_quality_to_start = quality_from_string(o.start_quality);
  krc_config.validate();
  io::netft::CountsPerUnit counts{o.force_counts_per_N, o.torque_counts_per_Nm};
  counts.validate();

  sim::SimulatedRobot robot(world);
  robot.reset(scenario.initial_q_rad);
  KrcModelTerms krc_terms(robot.krc_model());

  io::UdpSocket fri_socket("127.0.0.1", 0);
  io::UdpSocket ft_socket("127.0.0.1", o.ft_port);
  const io::UdpEndpoint remote = io::make_endpoint("127.0.0.1", o.fri_port);
  if (!o.quiet) {
    std::fprintf(stderr,
                 "krc-sim: %s on 127.0.0.1: FRI measurements every %.3g ms from port %u to %u, Net F/T RDT on %u\n"
                 "krc-sim: world.plant.command_delay_cycles %d -> %d, lost_datagram_probability %g -> 0 (the "
                 "network delays and loses now); MON until the remote asks for CMD ($FRI_FRM_INT[1] = 1)\n",
                 scenario.name.c_str(), o.cycle_ms, fri_socket.local_port(), o.fri_port, ft_socket.local_port(),
                 delay_was, o.plant_delay_cycles, loss_was);
  }

  io::KrcStateMachine krc(krc_config);
  io::RdtStreamer box(counts);
  io::fri::MsrData msr;
  msr.robot.control = io::fri::Control::joint_impedance;
  msr.robot.power = 0x7F;  // all seven drives powered
  msr.robot.temperature.fill(30.0f);
  std::array<std::uint8_t, io::fri::kMsrDatagramBytes> out{};
  std::array<std::uint8_t, 2048> in{};
  std::array<std::uint8_t, io::netft::kRecordBytes> record{};
  RobotCommand command;

  // Answer latencies for the summary (capped: about 100 minutes at 3 ms).
  std::vector<double> latencies_us;
  latencies_us.reserve(2'000'000);
  std::array<std::uint64_t, 4> quality_cycles{};
  std::uint64_t overruns = 0, send_errors = 0, refusals_seen = 0;
  const std::int64_t period_ns = std::llround(cycle_s * 1e9);
  const std::int64_t window_ns = std::llround(cycle_s * o.answer_window * 1e9);
  const std::int64_t start_ns = to_ns(now_monotonic());
  const auto elapsed_s = [&] { return static_cast<double>(to_ns(now_monotonic()) - start_ns) * 1e-9; };
  std::int64_t next_ns = start_ns;
  const char* end_reason = "SIGINT";
  bool world_running = false;
  bool holding = false;
  JointVector q_hold_rad = scenario.initial_q_rad, q_previous_rad = scenario.initial_q_rad;

  for (std::uint64_t k = 0;; ++k) {
    if (g_interrupt_requested.load()) break;
    if (o.duration_s > 0.0 && static_cast<double>(next_ns - start_ns) * 1e-9 >= o.duration_s) {
      end_reason = "--duration-s";
      break;
    }
    const RobotMeasurement m = robot.measure();
    // The Net F/T stream at the sensor's rate (world.sensor.sample_rate_Hz): every sample the simulated sensor
    // delivered during the last cycle, the newest being this measurement's reading (none in a cycle without a new
    // sample, as the box); while the world stands still (--hold-until-command), that reading once per cycle.
    if (box.streaming()) {
      const std::span<const Wrench> samples = robot.ft_samples_last_cycle();
      std::uint64_t ft_sequence = robot.ft_deliveries() - samples.size();
      for (const Wrench& sample : samples)
        if (box.next_record(sample, static_cast<std::uint32_t>(++ft_sequence), 0, record))
          if (!ft_socket.send_to(record, box.client()).ok()) ++send_errors;
      if (!world_running && box.next_record(m.ft_raw_s, static_cast<std::uint32_t>(ft_sequence), 0, record))
        if (!ft_socket.send_to(record, box.client()).ok()) ++send_errors;
    }
    krc_terms.fill(m, msr);
    krc.begin_cycle(elapsed_s(), msr);
    msr.intf.timestamp_s = static_cast<float>(m.time_s);  // the robot's clock (with its jitter)
    io::fri::encode(msr, out);
    if (!fri_socket.send_to(out, remote).ok()) ++send_errors;

    // The answer window: answers and RDT requests as they come. A cycle that started late (the simulator is no
    // hard real-time KRC) still gives the remote its whole window.
    const std::int64_t deadline_ns = std::max(next_ns, to_ns(now_monotonic())) + window_ns;
    for (;;) {
      const std::int64_t remaining_ns = deadline_ns - to_ns(now_monotonic());
      if (remaining_ns <= 0) break;
      const int ready = io::wait_readable(fri_socket, ft_socket, std::chrono::nanoseconds(remaining_ns));
      io::UdpEndpoint from;
      if (ready & 1)
        for (io::UdpResult r; (r = fri_socket.receive_from(in, from, std::chrono::nanoseconds(0))).ok();)
          krc.on_datagram(std::span<const std::uint8_t>(in.data(), std::min(r.bytes, in.size())), elapsed_s());
      if (ready & 2) {
        for (io::UdpResult r; (r = ft_socket.receive_from(in, from, std::chrono::nanoseconds(0))).ok();) {
          const io::RdtStreamer::Action a =
              box.on_request(std::span<const std::uint8_t>(in.data(), std::min(r.bytes, in.size())), from);
          if (a == io::RdtStreamer::Action::bias) robot.ft_bias();
          if (!o.quiet && a != io::RdtStreamer::Action::none)
            std::fprintf(stderr, "krc-sim: t = %.3f s: Net F/T %s from %s\n", elapsed_s(),
                         a == io::RdtStreamer::Action::start  ? "start streaming"
                         : a == io::RdtStreamer::Action::stop ? "stop streaming"
                         : a == io::RdtStreamer::Action::bias ? "bias"
                                                              : "request rejected (malformed)",
                         io::to_string(from).c_str());
        }
      }
    }

    const io::KrcCycleResult& r = krc.end_cycle();
    ++quality_cycles[static_cast<std::size_t>(r.quality)];
    if (r.answered && latencies_us.size() < latencies_us.capacity()) latencies_us.push_back(r.latency_s * 1e6);
    if (!o.quiet) {
      if (r.event == io::KrcEvent::stopped)
        std::fprintf(stderr, "krc-sim: t = %.3f s: STOP: %s -> MON, the joint impedance holds the arm\n", elapsed_s(),
                     io::to_string(r.stop_reason));
      else if (r.event != io::KrcEvent::none)
        std::fprintf(stderr, "krc-sim: t = %.3f s: %s (quality %s)\n", elapsed_s(), io::to_string(r.event),
                     io::fri::to_string(r.quality));
      if (krc.counters().start_refused != refusals_seen) {
        refusals_seen = krc.counters().start_refused;
        std::fprintf(stderr, "krc-sim: t = %.3f s: CMD request refused: %s\n", elapsed_s(), krc.last_refusal());
      }
    }
    // In MON the KRC holds the pose at which MON began with its own joint impedance. With --hold-until-command
    // the world is not stepped at all until the first CMD: the arm stands still at its start pose, and a remote's
    // first command meets the state `hfpc run` starts from (the bias, too, is taken in that state).
    const bool commanding = msr.intf.state == io::fri::State::command;
    world_running = world_running || commanding || !o.hold_until_command;
    if (!commanding && !holding) q_hold_rad = m.q_msr_rad;
    holding = !commanding;
    if (world_running) {
      command.tau_add_Nm =
          commanding ? r.tau_add_Nm
                     : krc_terms.monitor_hold_Nm(q_hold_rad, m.q_msr_rad, (m.q_msr_rad - q_previous_rad) / cycle_s);
      robot.command(command);
      robot.step_cycle();
    }
    q_previous_rad = m.q_msr_rad;

    // Real time: the next cycle starts one period after this one (or now, after an overrun).
    next_ns += period_ns;
    const std::int64_t now_ns = to_ns(now_monotonic());
    if (now_ns > next_ns + period_ns) {
      ++overruns;
      next_ns = now_ns;
    }
    const timespec wake = from_ns(next_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR)
      if (g_interrupt_requested.load()) break;
  }

  if (!o.quiet) {
    const io::KrcCounters& c = krc.counters();
    const io::SampleSummary lat = io::summarize_samples(latencies_us);
    io::TextTable t({"krc-sim", "value"});
    t.add_row({"ended by", end_reason});
    t.add_row({"cycles / wall time [s]", std::to_string(c.cycles) + " / " + io::TextTable::number(elapsed_s(), 2)});
    t.add_row({"state at the end", io::fri::to_string(krc.state())});
    t.add_row({"answers in time / missing", std::to_string(c.answers) + " / " + std::to_string(c.missing)});
    t.add_row({"late / duplicate / unexpected",
               std::to_string(c.late) + " / " + std::to_string(c.duplicates) + " / " + std::to_string(c.unexpected)});
    t.add_row({"wrong size / wrong id / non-finite", std::to_string(c.wrong_size) + " / " +
                                                         std::to_string(c.wrong_datagram_id) + " / " +
                                                         std::to_string(c.non_finite)});
    t.add_row(
        {"CMD cycles with torque / held", std::to_string(c.torque_cycles) + " / " + std::to_string(c.held_cycles)});
    t.add_row({"MON->CMD / CMD->MON / stops", std::to_string(c.entered_command) + " / " +
                                                  std::to_string(c.left_command) + " / " + std::to_string(c.stops)});
    t.add_row({"cycles PERFECT / OK / BAD / UNACCEPTABLE",
               std::to_string(quality_cycles[3]) + " / " + std::to_string(quality_cycles[2]) + " / " +
                   std::to_string(quality_cycles[1]) + " / " + std::to_string(quality_cycles[0])});
    t.add_row({"answer latency median / p99 / max [us]", io::TextTable::number(lat.median, 1) + " / " +
                                                             io::TextTable::number(lat.p99, 1) + " / " +
                                                             io::TextTable::number(lat.max, 1)});
    t.add_row({"Net F/T records sent / requests (rejected)", std::to_string(box.records_sent()) + " / " +
                                                                 std::to_string(box.requests()) + " (" +
                                                                 std::to_string(box.rejected_requests()) + ")"});
    t.add_row({"cycle overruns / send errors", std::to_string(overruns) + " / " + std::to_string(send_errors)});
    std::cout << t.render();
  }
  return 0;
}

}  // namespace hfpc::app
