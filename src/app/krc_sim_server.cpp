// SPDX-License-Identifier: Apache-2.0
#include "app/krc_sim_server.hpp"

#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "app/exit_codes.hpp"
#include "io/console.hpp"
#include "io/fri_protocol.hpp"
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

/// What the KRC computes from its own model (the plant's identified inertials, sim::SimulatedRobot::krc_model())
/// every cycle: the measurement datagram's model fields, and in monitor mode the KRL program's joint impedance
/// holding the pose at which monitor mode began (docs/fri.md, KRL: $STIFFNESS.AXISSTIFFNESS 1000 Nm/rad, normalised
/// damping 0.7: D_i = 2 x 0.7 x sqrt(K B_ii(q))).
class KrcModelTerms {
 public:
  static constexpr double kHoldStiffness_Nm_per_rad = 1000.0;
  static constexpr double kHoldDampingRatio = 0.7;

  KrcModelTerms(const model::RobotModel& krc_model, const std::string& tcp_frame)
      : model_(krc_model), data_(krc_model), tcp_(krc_model.frame_id(tcp_frame)) {}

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

/// The simulated KRC and Net F/T box: sockets, the world, the KRC's state machine, and one cycle at a time in real
/// time (see run()).
class KrcSimServer {
 public:
  KrcSimServer(const KrcSimOptions& o, const Scenario& scenario, const sim::WorldConfig& world,
               const io::KrcConfig& krc_config, const io::netft::CountsPerUnit& counts)
      : o_(o),
        cycle_s_(krc_config.cycle_s),
        robot_(world),
        krc_terms_((robot_.reset(scenario.initial_q_rad), robot_.krc_model()), scenario.arm.frames.contact),
        fri_socket_("127.0.0.1", 0),
        ft_socket_("127.0.0.1", o.ft_port),
        remote_(io::make_endpoint("127.0.0.1", o.fri_port)),
        krc_(krc_config),
        box_(counts),
        q_hold_rad_(scenario.initial_q_rad),
        q_previous_rad_(scenario.initial_q_rad) {
    msr_.robot.control = io::fri::Control::joint_impedance;
    msr_.robot.power = 0x7F;  // all seven drives powered
    msr_.robot.temperature.fill(30.0f);
    latencies_us_.reserve(2'000'000);  // answer latencies for the summary (capped: about 100 minutes at 3 ms)
    if (!o.quiet)
      std::fprintf(stderr,
                   "krc-sim: %s on 127.0.0.1: FRI measurements every %.3g ms from port %u to %u, Net F/T RDT on %u\n"
                   "krc-sim: world.plant.command_delay_cycles %d -> %d, lost_datagram_probability %g -> 0 (the "
                   "network delays and loses now); MON until the remote asks for CMD ($FRI_FRM_INT[1] = 1)\n",
                   scenario.name.c_str(), o.cycle_ms, fri_socket_.local_port(), o.fri_port, ft_socket_.local_port(),
                   scenario.world.plant.command_delay_cycles, o.plant_delay_cycles,
                   scenario.world.plant.lost_datagram_probability);
  }

  /// Cycles paced with clock_nanosleep on absolute deadlines until SIGINT or --duration-s: the Net F/T records and
  /// the measurement out, the answer window, the KRC's verdict, one step of the world.
  void run() {
    const std::int64_t period_ns = std::llround(cycle_s_ * 1e9);
    start_ns_ = to_ns(now_monotonic());
    std::int64_t next_ns = start_ns_;
    while (!g_interrupt_requested.load()) {
      if (o_.duration_s > 0.0 && static_cast<double>(next_ns - start_ns_) * 1e-9 >= o_.duration_s) {
        end_reason_ = "--duration-s";
        break;
      }
      const RobotMeasurement m = robot_.measure();
      stream_ft(m);
      send_measurement(m);
      answer_window(std::max(next_ns, to_ns(now_monotonic())) + std::llround(cycle_s_ * o_.answer_window * 1e9));
      step_world(m, krc_.end_cycle());
      // Real time: the next cycle starts one period after this one (or now, after an overrun).
      next_ns += period_ns;
      const std::int64_t now_ns = to_ns(now_monotonic());
      if (now_ns > next_ns + period_ns) {
        ++overruns_;
        next_ns = now_ns;
      }
      const timespec wake = from_ns(next_ns);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR)
        if (g_interrupt_requested.load()) break;
    }
  }

  std::string summary() const;

 private:
  double elapsed_s() const { return static_cast<double>(to_ns(now_monotonic()) - start_ns_) * 1e-9; }

  /// The Net F/T stream at the sensor's rate (world.sensor.sample_rate_Hz): every sample the simulated sensor
  /// delivered during the last cycle, the newest being this measurement's reading (none in a cycle without a new
  /// sample, as the box); while the world stands still (--hold-until-command), that reading once per cycle.
  void stream_ft(const RobotMeasurement& m) {
    if (!box_.streaming()) return;
    const std::span<const Wrench> samples = robot_.ft_samples_last_cycle();
    std::uint64_t ft_sequence = robot_.ft_deliveries() - samples.size();
    for (const Wrench& sample : samples)
      if (box_.next_record(sample, static_cast<std::uint32_t>(++ft_sequence), 0, record_))
        if (!ft_socket_.send_to(record_, box_.client()).ok()) ++send_errors_;
    if (!world_running_ && box_.next_record(m.ft_raw_s, static_cast<std::uint32_t>(ft_sequence), 0, record_))
      if (!ft_socket_.send_to(record_, box_.client()).ok()) ++send_errors_;
  }

  void send_measurement(const RobotMeasurement& m) {
    krc_terms_.fill(m, msr_);
    krc_.begin_cycle(elapsed_s(), msr_);
    msr_.intf.timestamp_s = static_cast<float>(m.time_s);  // the robot's clock (with its jitter)
    io::fri::encode(msr_, out_);
    if (!fri_socket_.send_to(out_, remote_).ok()) ++send_errors_;
  }

  /// Answers and RDT requests as they come until deadline_ns. A cycle that started late (the simulator is no hard
  /// real-time KRC) still gives the remote its whole window.
  void answer_window(std::int64_t deadline_ns) {
    for (;;) {
      const std::int64_t remaining_ns = deadline_ns - to_ns(now_monotonic());
      if (remaining_ns <= 0) break;
      const int ready = io::wait_readable(fri_socket_, ft_socket_, std::chrono::nanoseconds(remaining_ns));
      io::UdpEndpoint from;
      if (ready & 1)
        for (io::UdpResult r; (r = fri_socket_.receive_from(in_, from, std::chrono::nanoseconds(0))).ok();)
          krc_.on_datagram(std::span<const std::uint8_t>(in_.data(), std::min(r.bytes, in_.size())), elapsed_s());
      if (ready & 2)
        for (io::UdpResult r; (r = ft_socket_.receive_from(in_, from, std::chrono::nanoseconds(0))).ok();)
          on_rdt_request(std::span<const std::uint8_t>(in_.data(), std::min(r.bytes, in_.size())), from);
    }
  }

  void on_rdt_request(std::span<const std::uint8_t> datagram, const io::UdpEndpoint& from) {
    const io::RdtStreamer::Action a = box_.on_request(datagram, from);
    if (a == io::RdtStreamer::Action::bias) robot_.ft_bias();
    if (!o_.quiet && a != io::RdtStreamer::Action::none)
      std::fprintf(stderr, "krc-sim: t = %.3f s: Net F/T %s from %s\n", elapsed_s(),
                   a == io::RdtStreamer::Action::start  ? "start streaming"
                   : a == io::RdtStreamer::Action::stop ? "stop streaming"
                   : a == io::RdtStreamer::Action::bias ? "bias"
                                                        : "request rejected (malformed)",
                   io::to_string(from).c_str());
  }

  /// The KRC's verdict on the cycle, then the world one cycle on. In MON the KRC holds the pose at which MON began
  /// with its own joint impedance. With --hold-until-command the world is not stepped at all until the first CMD:
  /// the arm stands still at its start pose, and a remote's first command meets the state `hfpc run` starts from
  /// (the bias, too, is taken in that state).
  void step_world(const RobotMeasurement& m, const io::KrcCycleResult& r) {
    ++quality_cycles_[static_cast<std::size_t>(r.quality)];
    if (r.answered && latencies_us_.size() < latencies_us_.capacity()) latencies_us_.push_back(r.latency_s * 1e6);
    if (!o_.quiet) print_events(r);
    const bool commanding = msr_.intf.state == io::fri::State::command;
    world_running_ = world_running_ || commanding || !o_.hold_until_command;
    if (!commanding && !holding_) q_hold_rad_ = m.q_msr_rad;
    holding_ = !commanding;
    if (world_running_) {
      command_.tau_add_Nm =
          commanding ? r.tau_add_Nm
                     : krc_terms_.monitor_hold_Nm(q_hold_rad_, m.q_msr_rad, (m.q_msr_rad - q_previous_rad_) / cycle_s_);
      robot_.command(command_);
      robot_.step_cycle();
    }
    q_previous_rad_ = m.q_msr_rad;
  }

  void print_events(const io::KrcCycleResult& r) {
    if (r.event == io::KrcEvent::stopped)
      std::fprintf(stderr, "krc-sim: t = %.3f s: STOP: %s -> MON, the joint impedance holds the arm\n", elapsed_s(),
                   io::to_string(r.stop_reason));
    else if (r.event != io::KrcEvent::none)
      std::fprintf(stderr, "krc-sim: t = %.3f s: %s (quality %s)\n", elapsed_s(), io::to_string(r.event),
                   io::fri::to_string(r.quality));
    if (krc_.counters().start_refused != refusals_seen_) {
      refusals_seen_ = krc_.counters().start_refused;
      std::fprintf(stderr, "krc-sim: t = %.3f s: CMD request refused: %s\n", elapsed_s(), krc_.last_refusal());
    }
  }

  const KrcSimOptions& o_;
  double cycle_s_;
  sim::SimulatedRobot robot_;
  KrcModelTerms krc_terms_;
  io::UdpSocket fri_socket_, ft_socket_;
  io::UdpEndpoint remote_;
  io::KrcStateMachine krc_;
  io::RdtStreamer box_;
  io::fri::MsrData msr_;
  std::array<std::uint8_t, io::fri::kMsrDatagramBytes> out_{};
  std::array<std::uint8_t, 2048> in_{};
  std::array<std::uint8_t, io::netft::kRecordBytes> record_{};
  RobotCommand command_;
  std::vector<double> latencies_us_;
  std::array<std::uint64_t, 4> quality_cycles_{};
  std::uint64_t overruns_ = 0, send_errors_ = 0, refusals_seen_ = 0;
  std::int64_t start_ns_ = 0;
  const char* end_reason_ = "SIGINT";
  bool world_running_ = false, holding_ = false;
  JointVector q_hold_rad_, q_previous_rad_;
};

std::string KrcSimServer::summary() const {
  const io::KrcCounters& c = krc_.counters();
  const io::SampleSummary lat = io::summarize_samples(latencies_us_);
  io::TextTable t({"krc-sim", "value"});
  t.add_row({"ended by", end_reason_});
  t.add_row({"cycles / wall time [s]", std::to_string(c.cycles) + " / " + io::TextTable::number(elapsed_s(), 2)});
  t.add_row({"state at the end", io::fri::to_string(krc_.state())});
  t.add_row({"answers in time / missing", std::to_string(c.answers) + " / " + std::to_string(c.missing)});
  t.add_row({"late / duplicate / unexpected",
             std::to_string(c.late) + " / " + std::to_string(c.duplicates) + " / " + std::to_string(c.unexpected)});
  t.add_row({"wrong size / wrong id / non-finite", std::to_string(c.wrong_size) + " / " +
                                                       std::to_string(c.wrong_datagram_id) + " / " +
                                                       std::to_string(c.non_finite)});
  t.add_row({"CMD cycles with torque / held", std::to_string(c.torque_cycles) + " / " + std::to_string(c.held_cycles)});
  t.add_row({"MON->CMD / CMD->MON / stops", std::to_string(c.entered_command) + " / " + std::to_string(c.left_command) +
                                                " / " + std::to_string(c.stops)});
  t.add_row({"cycles PERFECT / OK / BAD / UNACCEPTABLE",
             std::to_string(quality_cycles_[3]) + " / " + std::to_string(quality_cycles_[2]) + " / " +
                 std::to_string(quality_cycles_[1]) + " / " + std::to_string(quality_cycles_[0])});
  t.add_row({"answer latency median / p99 / max [us]", io::TextTable::number(lat.median, 1) + " / " +
                                                           io::TextTable::number(lat.p99, 1) + " / " +
                                                           io::TextTable::number(lat.max, 1)});
  t.add_row({"Net F/T records sent / requests (rejected)", std::to_string(box_.records_sent()) + " / " +
                                                               std::to_string(box_.requests()) + " (" +
                                                               std::to_string(box_.rejected_requests()) + ")"});
  t.add_row({"cycle overruns / send errors", std::to_string(overruns_) + " / " + std::to_string(send_errors_)});
  return t.render();
}

}  // namespace

std::string serve_krc_sim(const KrcSimOptions& options, const Scenario& scenario, const sim::WorldConfig& world,
                          const io::KrcConfig& krc_config, const io::netft::CountsPerUnit& counts) {
  KrcSimServer server(options, scenario, world, krc_config, counts);
  server.run();
  return server.summary();
}

}  // namespace hfpc::app
