// SPDX-License-Identifier: Apache-2.0
#pragma once
// The remote side of FRI 1.0 (the PC, report section 6.1): receives the KRC's measurement datagrams on a UDP port
// and answers each one, to the address it came from, with one command datagram built by fri::make_command
// (joint impedance, K = 0, D = 0, jntPos = msrJntPos, addJntTrq = tau only in CMD with quality >= BAD).
// Per cycle, in a run loop:
//
//   io::FriRemote fri({.port = 49938});
//   fri.request_command_mode(true);            // $FRI_FRM_INT[1] = 1: the KRL program may call friStart()
//   if (fri.receive(std::chrono::milliseconds(10))) {
//     io::to_robot_measurement(fri.measurement(), m);   // q, tau, time; the F/T comes from io::NetFtClient
//     fri.send(controller.update(...));         // answered within the cycle
//   }
//
// Faulty datagrams (wrong size, wrong id, non-finite fields), duplicates and late ones are counted and dropped;
// when several measurements are waiting only the newest is answered. Allocation-free after construction;
// only the constructor throws (UdpError: the port cannot be bound).
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "io/fri_protocol.hpp"
#include "io/sequence_tracker.hpp"
#include "io/udp_socket.hpp"
#include "model/robot_io.hpp"

namespace hfpc::io {

/// One measurement datagram in hfpc's types.
struct FriMeasurement {
  std::uint64_t cycle = 0;           ///< sendSeqCount unwrapped (first datagram: its own value)
  std::uint16_t send_seq_count = 0;  ///< as on the wire
  /// The KRC's time stamp (intf.timestamp). A float32: after about 2 h it resolves only ~1 ms, so take the time
  /// step from cycle * msr_sample_time_s, not from differences of time stamps.
  double time_s = 0.0;
  fri::State state = fri::State::off;
  fri::Quality quality = fri::Quality::unacceptable;
  fri::Control control = fri::Control::other;
  bool torque_allowed = false;  ///< CMD and quality >= BAD: the added torque of the answer is used
  std::uint16_t power = 0, error = 0, warning = 0;
  double msr_sample_time_s = 0.0;  ///< the cycle time FRI was opened with
  /// The KRC's statistics of our answers (its last 100 datagrams).
  double answer_rate = 0.0, latency_s = 0.0, jitter_s = 0.0, miss_rate = 0.0;
  std::uint32_t miss_counter = 0;
  JointVector q_msr_rad = JointVector::Zero();
  JointVector q_cmd_rad = JointVector::Zero();  ///< cmdJntPos + cmdJntPosFriOffset (the KRC's set point)
  JointVector tau_msr_Nm = JointVector::Zero();
  JointVector tau_ext_est_Nm = JointVector::Zero();
  JointVector gravity_Nm = JointVector::Zero();  ///< the KRC's gravity torque
  /// msrCartPos: the TCP's frame in the base as the KRC measures it, [R | p] (3 x 4, m).
  Eigen::Matrix<double, 3, 4> T_b_tcp_msr = Eigen::Matrix<double, 3, 4>::Zero();
  /// The KRC's Jacobian of the TCP, base axes, rows as FRI sends them: x y z (m/rad), then rz ry rx (rad/rad).
  Eigen::Matrix<double, 6, kNumJoints> jacobian_fri = Eigen::Matrix<double, 6, kNumJoints>::Zero();
  JointMatrix mass_matrix = JointMatrix::Zero();       ///< the KRC's joint-space mass matrix, kg m^2
  std::array<std::int32_t, fri::kUserSize> krl_int{};  ///< $FRI_TO_INT[1..16]
};

/// Fills what FRI carries into a RobotMeasurement: cycle, time, q_msr, tau_msr. ft_raw_s (the Net F/T),
/// torque_saturated and joint_limit_hit (FRI does not report them) are left as they are.
void to_robot_measurement(const FriMeasurement& fri, RobotMeasurement& out) noexcept;

struct FriRemoteConfig {
  std::string bind_address = "0.0.0.0";
  std::uint16_t port = fri::kDefaultPort;
  /// Largest sendSeqCount jump still read as loss or reordering (beyond: the KRC restarted FRI).
  int resync_window = 1000;
};

struct FriRemoteCounters {
  std::uint64_t datagrams = 0;            ///< everything that arrived on the port
  std::uint64_t measurements = 0;         ///< returned by receive()
  std::uint64_t wrong_size = 0;           ///< not 916 bytes
  std::uint64_t wrong_datagram_id = 0;    ///< not 0x2006 (or a packetSize that disagrees)
  std::uint64_t invalid_enum = 0;         ///< state or quality out of range
  std::uint64_t non_finite = 0;           ///< a NaN or infinite float
  std::uint64_t superseded = 0;           ///< valid, but a newer one was waiting: not answered
  std::uint64_t receive_timeouts = 0;     ///< receive() calls without a new measurement
  std::uint64_t receive_errors = 0;       ///< system errors while receiving
  std::uint64_t answers = 0;              ///< command datagrams sent
  std::uint64_t answers_with_torque = 0;  ///< ... carrying the requested torque (torque_allowed)
  std::uint64_t non_finite_torque = 0;    ///< requested torque not finite: zero sent
  std::uint64_t send_errors = 0;
  std::uint64_t send_without_measurement = 0;  ///< send() with nothing new to answer: nothing sent
  SequenceCounts sequence;                     ///< duplicates, out of order (late), lost, resyncs of sendSeqCount
};

class FriRemote {
 public:
  /// Binds the UDP port; throws UdpError (e.g. the port is in use) or std::invalid_argument (bad config).
  explicit FriRemote(const FriRemoteConfig& config);

  /// Waits up to timeout for the next valid, new measurement; drains whatever else is waiting and keeps the
  /// newest. True when there is one to answer (measurement(), then send()).
  bool receive(std::chrono::nanoseconds timeout) noexcept;
  const FriMeasurement& measurement() const noexcept { return measurement_; }
  /// The decoded datagram as it came (every field, e.g. the Jacobian).
  const fri::MsrData& raw_measurement() const noexcept { return msr_; }

  /// Answers the last received measurement once, to its source address (the rule of fri::make_command).
  /// False when nothing is waiting for an answer or the send failed (both counted).
  bool send(const RobotCommand& command) noexcept;
  /// The KRL request carried by every answer from now on: true = $FRI_FRM_INT[1] = 1 (switch to CMD).
  void request_command_mode(bool request) noexcept { request_command_mode_ = request; }
  bool command_mode_requested() const noexcept { return request_command_mode_; }

  const FriRemoteCounters& counters() const noexcept { return counters_; }
  /// Where the last measurement came from (the KRC).
  const UdpEndpoint& krc_endpoint() const noexcept { return krc_; }
  std::uint16_t local_port() const noexcept { return socket_.local_port(); }
  fri::TorqueVerdict last_verdict() const noexcept { return last_verdict_; }

 private:
  void convert() noexcept;

  UdpSocket socket_;
  SequenceTracker<std::uint16_t> sequence_;
  std::array<std::uint8_t, 2048> buffer_{};
  std::array<std::uint8_t, fri::kCmdDatagramBytes> out_{};
  fri::MsrData scratch_;
  fri::MsrData msr_;
  fri::CmdData cmd_;
  FriMeasurement measurement_;
  UdpEndpoint krc_;
  bool pending_answer_ = false;
  bool request_command_mode_ = false;
  bool have_cycle_ = false;
  std::uint16_t send_seq_count_ = 0;
  fri::TorqueVerdict last_verdict_ = fri::TorqueVerdict::monitor;
  FriRemoteCounters counters_;
};

}  // namespace hfpc::io
