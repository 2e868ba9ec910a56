// SPDX-License-Identifier: Apache-2.0
#include "io/fri_remote.hpp"

#include <algorithm>
#include <stdexcept>

#include "model/bound.hpp"
#include "model/require.hpp"

namespace hfpc::io {

namespace {

JointVector to_joints(const fri::JointFloats& v) noexcept {
  JointVector out;
  for (int j = 0; j < kNumJoints; ++j) out[j] = static_cast<double>(v[static_cast<std::size_t>(j)]);
  return out;
}

const FriRemoteConfig& validated(const FriRemoteConfig& c) {
  constexpr Require require{"io::FriRemoteConfig"};
  require(Bound{.lo = 1.0, .hi = 30000.0, .unit = "datagrams"}, "resync_window", c.resync_window);
  return c;
}

}  // namespace

void to_robot_measurement(const FriMeasurement& fri, RobotMeasurement& out) noexcept {
  out.cycle = fri.cycle;
  out.time_s = fri.time_s;
  out.q_msr_rad = fri.q_msr_rad;
  out.tau_msr_Nm = fri.tau_msr_Nm;
}

FriRemote::FriRemote(const FriRemoteConfig& config)
    : socket_(validated(config).bind_address, config.port), sequence_(config.resync_window) {}

bool FriRemote::receive(std::chrono::nanoseconds timeout) noexcept {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  bool got = false;
  for (;;) {
    // Once a measurement is in hand, only drain what is already waiting.
    const auto wait = got ? std::chrono::nanoseconds(0)
                          : std::max(std::chrono::nanoseconds(0),
                                     std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()));
    UdpEndpoint from;
    const UdpResult r = socket_.receive_from(buffer_, from, wait);
    if (r.status == UdpStatus::error) {
      ++counters_.receive_errors;
      break;
    }
    if (!r.ok()) {
      if (got || wait.count() == 0) break;
      continue;  // woken early (EINTR): wait for the rest of the time
    }
    ++counters_.datagrams;
    // A datagram larger than the buffer was truncated to the buffer's size, which is not 916 bytes either.
    const fri::FriError e =
        fri::decode(std::span<const std::uint8_t>(buffer_.data(), std::min(r.bytes, buffer_.size())), scratch_);
    switch (e) {
      case fri::FriError::ok:
        break;
      case fri::FriError::wrong_size:
        ++counters_.wrong_size;
        continue;
      case fri::FriError::wrong_datagram_id:
      case fri::FriError::wrong_packet_size:
        ++counters_.wrong_datagram_id;
        continue;
      case fri::FriError::invalid_state:
      case fri::FriError::invalid_quality:
        ++counters_.invalid_enum;
        continue;
      case fri::FriError::non_finite:
        ++counters_.non_finite;
        continue;
    }
    const SequenceVerdict verdict = sequence_.observe(scratch_.head.send_seq_count);
    counters_.sequence = sequence_.counts();
    if (!is_new(verdict)) continue;  // duplicate or late
    if (got) ++counters_.superseded;
    msr_ = scratch_;
    krc_ = from;
    got = true;
  }
  if (!got) {
    ++counters_.receive_timeouts;
    return false;
  }
  if (pending_answer_) ++counters_.superseded;  // the previous one was never answered
  convert();
  pending_answer_ = true;
  ++counters_.measurements;
  return true;
}

void FriRemote::convert() noexcept {
  FriMeasurement& m = measurement_;
  const std::uint16_t seq = msr_.head.send_seq_count;
  m.cycle = have_cycle_ ? m.cycle + static_cast<std::uint16_t>(seq - m.send_seq_count) : seq;
  have_cycle_ = true;
  m.send_seq_count = seq;
  m.time_s = msr_.intf.timestamp_s;
  m.state = msr_.intf.state;
  m.quality = msr_.intf.quality;
  m.control = msr_.robot.control;
  m.torque_allowed = fri::torque_allowed(msr_);
  m.power = msr_.robot.power;
  m.error = msr_.robot.error;
  m.warning = msr_.robot.warning;
  m.msr_sample_time_s = msr_.intf.desired_msr_sample_time_s;
  m.answer_rate = msr_.intf.stat.answer_rate;
  m.latency_s = msr_.intf.stat.latency_s;
  m.jitter_s = msr_.intf.stat.jitter_s;
  m.miss_rate = msr_.intf.stat.miss_rate;
  m.miss_counter = msr_.intf.stat.miss_counter;
  m.q_msr_rad = to_joints(msr_.data.msr_jnt_pos);
  m.q_cmd_rad = to_joints(msr_.data.cmd_jnt_pos) + to_joints(msr_.data.cmd_jnt_pos_fri_offset);
  m.tau_msr_Nm = to_joints(msr_.data.msr_jnt_trq);
  m.tau_ext_est_Nm = to_joints(msr_.data.est_ext_jnt_trq);
  m.gravity_Nm = to_joints(msr_.data.gravity);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.T_b_tcp_msr(r, c) = msr_.data.msr_cart_pos[static_cast<std::size_t>(4 * r + c)];
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < kNumJoints; ++c)
      m.jacobian_fri(r, c) = msr_.data.jacobian[static_cast<std::size_t>(kNumJoints * r + c)];
  for (int r = 0; r < kNumJoints; ++r)
    for (int c = 0; c < kNumJoints; ++c)
      m.mass_matrix(r, c) = msr_.data.mass_matrix[static_cast<std::size_t>(kNumJoints * r + c)];
  m.krl_int = msr_.krl.int_data;
}

bool FriRemote::send(const RobotCommand& command) noexcept {
  if (!pending_answer_) {
    ++counters_.send_without_measurement;
    return false;
  }
  pending_answer_ = false;
  last_verdict_ = fri::make_command(msr_, command.tau_add_Nm, request_command_mode_, ++send_seq_count_, cmd_);
  if (last_verdict_ == fri::TorqueVerdict::not_finite) ++counters_.non_finite_torque;
  fri::encode(cmd_, out_);
  const UdpResult r = socket_.send_to(out_, krc_);
  if (!r.ok()) {
    ++counters_.send_errors;
    return false;
  }
  ++counters_.answers;
  if (last_verdict_ == fri::TorqueVerdict::sent) ++counters_.answers_with_torque;
  return true;
}

}  // namespace hfpc::io
