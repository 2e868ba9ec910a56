// SPDX-License-Identifier: Apache-2.0
#include "io/krc_state_machine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/bound.hpp"
#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::io {

namespace {

constexpr Require require{"io::KrcConfig"};

void check_range(double v, double lo, double hi, const char* name, const char* unit) {
  require(Bound{.lo = lo, .hi = hi, .unit = unit}, name, v);
}

bool at_least(fri::Quality q, fri::Quality level) noexcept {
  return static_cast<std::uint16_t>(q) >= static_cast<std::uint16_t>(level);
}

}  // namespace

void KrcConfig::validate() const {
  check_range(cycle_s, 0.001, 0.1, "cycle_s", "s (FRI: 1-100 ms)");
  check_range(statistics_window, 1, kMaxStatisticsWindow, "statistics_window", "datagrams");
  const KrcQualityThresholds& q = quality;
  check_range(q.bad_min_answer_rate, 0.0, 1.0, "quality.bad_min_answer_rate", "");
  check_range(q.ok_min_answer_rate, q.bad_min_answer_rate, 1.0, "quality.ok_min_answer_rate", "(>= BAD's)");
  check_range(q.perfect_min_answer_rate, q.ok_min_answer_rate, 1.0, "quality.perfect_min_answer_rate", "(>= OK's)");
  check_range(q.bad_max_latency_cycles, 0.0, 10.0, "quality.bad_max_latency_cycles", "cycles");
  check_range(q.ok_max_latency_cycles, 0.0, q.bad_max_latency_cycles, "quality.ok_max_latency_cycles", "(<= BAD's)");
  check_range(q.perfect_max_latency_cycles, 0.0, q.ok_max_latency_cycles, "quality.perfect_max_latency_cycles",
              "(<= OK's)");
  require(at_least(min_quality_to_start, fri::Quality::bad) && at_least(fri::Quality::perfect, min_quality_to_start),
          "min_quality_to_start", "BAD, OK or PERFECT (commanding needs >= BAD)");
  check_range(max_consecutive_misses, 1, 1000, "max_consecutive_misses", "cycles");
  check_range(max_position_deviation_rad, 1e-4, 3.2, "max_position_deviation_rad", "rad");
}

constexpr std::array<EnumName<KrcEvent>, 4> kKrcEventNames{{
    {KrcEvent::none, "none"},
    {KrcEvent::entered_command, "MON -> CMD (the remote's request)"},
    {KrcEvent::left_command, "CMD -> MON (the remote's request)"},
    {KrcEvent::stopped, "stopped: CMD -> MON, zero added torque"},
}};

const char* to_string(KrcEvent event) noexcept { return enum_name(kKrcEventNames, event, "unknown"); }

constexpr std::array<EnumName<KrcStopReason>, 6> kKrcStopReasonNames{{
    {KrcStopReason::none, "none"},
    {KrcStopReason::missed_answers, "too many consecutive missing answers"},
    {KrcStopReason::quality_unacceptable, "link quality below BAD (commanding not allowed)"},
    {KrcStopReason::flags_changed, "command flags changed in command mode"},
    {KrcStopReason::not_zero_impedance,
     "joint stiffness or damping other than 0 (krc-sim simulates K = 0, D = 0 only)"},
    {KrcStopReason::position_jump, "commanded joint position far from the measured one"},
}};

const char* to_string(KrcStopReason reason) noexcept { return enum_name(kKrcStopReasonNames, reason, "unknown"); }

KrcStateMachine::KrcStateMachine(const KrcConfig& config) : config_(config) { config_.validate(); }

void KrcStateMachine::begin_cycle(double t_s, fri::MsrData& msr) noexcept {
  ++seq_;
  Sent& s = recent_[seq_ % recent_.size()];
  s = {seq_, true, false};
  sent_t_s_ = t_s;
  answered_ = false;
  latency_s_ = 0.0;
  msr_q_ = msr.data.msr_jnt_pos;
  msr.head = {seq_, last_answer_seq_, static_cast<std::uint16_t>(fri::kMsrDatagramBytes), fri::kMsrDatagramId};
  msr.intf.timestamp_s = static_cast<float>(t_s);
  msr.intf.state = state_;
  msr.intf.quality = quality_;
  msr.intf.desired_msr_sample_time_s = static_cast<float>(config_.cycle_s);
  msr.intf.desired_cmd_sample_time_s = static_cast<float>(config_.cycle_s);
  msr.intf.stat = stat_;
}

AnswerVerdict KrcStateMachine::on_datagram(std::span<const std::uint8_t> datagram, double t_s) noexcept {
  switch (fri::decode(datagram, scratch_)) {
    case fri::FriError::ok:
      break;
    case fri::FriError::wrong_size:
      ++counters_.wrong_size;
      return AnswerVerdict::bad_datagram;
    case fri::FriError::non_finite:
      ++counters_.non_finite;
      return AnswerVerdict::bad_datagram;
    default:  // wrong datagramId or packetSize (a command has no state/quality)
      ++counters_.wrong_datagram_id;
      return AnswerVerdict::bad_datagram;
  }
  const std::uint16_t refl = scratch_.head.refl_seq_count;
  Sent& s = recent_[refl % recent_.size()];
  if (!s.used || s.seq != refl) {
    ++counters_.unexpected;
    return AnswerVerdict::unexpected;
  }
  if (s.answered) {
    ++counters_.duplicates;
    return AnswerVerdict::duplicate;
  }
  if (refl != seq_) {
    s.answered = true;  // a second late copy is a duplicate
    ++counters_.late;
    return AnswerVerdict::late;
  }
  s.answered = true;
  answered_ = true;
  latency_s_ = t_s - sent_t_s_;
  answer_ = scratch_;
  last_answer_seq_ = scratch_.head.send_seq_count;
  ++counters_.answers;
  return AnswerVerdict::accepted;
}

void KrcStateMachine::rate(bool answered, double latency_s) noexcept {
  const int n = config_.statistics_window;
  Slot& slot = window_[static_cast<std::size_t>(window_head_)];
  if (window_count_ == n) {  // the oldest leaves the window
    if (slot.answered) {
      --window_answered_;
      window_latency_sum_ -= slot.latency_s;
      window_latency_sq_sum_ -= slot.latency_s * slot.latency_s;
    }
  } else {
    ++window_count_;
  }
  slot = {answered, latency_s};
  if (answered) {
    ++window_answered_;
    window_latency_sum_ += latency_s;
    window_latency_sq_sum_ += latency_s * latency_s;
  }
  window_head_ = (window_head_ + 1) % n;

  // Over the whole window from the start: datagrams not sent yet count as unanswered, so a link is rated
  // PERFECT only after a full window of answers (and one miss early on cannot drop it below BAD).
  const double rate = static_cast<double>(window_answered_) / n;
  stat_.answer_rate = static_cast<float>(rate);
  stat_.miss_rate = static_cast<float>(1.0 - rate);
  if (window_answered_ > 0) {
    const double mean = window_latency_sum_ / window_answered_;
    const double var = std::max(0.0, window_latency_sq_sum_ / window_answered_ - mean * mean);
    stat_.latency_s = static_cast<float>(mean);
    stat_.jitter_s = static_cast<float>(std::sqrt(var));
  } else {
    stat_.latency_s = 0.0f;
    stat_.jitter_s = 0.0f;
  }
  if (!answered) ++stat_.miss_counter;
}

fri::Quality KrcStateMachine::quality_from_statistics() const noexcept {
  if (window_answered_ == 0) return fri::Quality::unacceptable;
  const double rate = static_cast<double>(window_answered_) / config_.statistics_window;
  const double latency_cycles = window_latency_sum_ / window_answered_ / config_.cycle_s;
  const KrcQualityThresholds& q = config_.quality;
  if (rate >= q.perfect_min_answer_rate && latency_cycles <= q.perfect_max_latency_cycles) return fri::Quality::perfect;
  if (rate >= q.ok_min_answer_rate && latency_cycles <= q.ok_max_latency_cycles) return fri::Quality::ok;
  if (rate >= q.bad_min_answer_rate && latency_cycles <= q.bad_max_latency_cycles) return fri::Quality::bad;
  return fri::Quality::unacceptable;
}

const char* KrcStateMachine::impedance_problem(const fri::CmdData& cmd) const noexcept {
  if (cmd.cmd.cmd_flags != fri::kJointImpedanceFlags)
    return "cmdFlags are not JNTPOS|JNTTRQ|JNTSTIFF|JNTDAMP (krc-sim runs joint impedance with K = 0, D = 0)";
  for (std::size_t j = 0; j < fri::kJoints; ++j)
    if (cmd.cmd.jnt_stiffness[j] != 0.0f || cmd.cmd.jnt_damping[j] != 0.0f)
      return "joint stiffness or damping other than 0 (krc-sim simulates K = 0, D = 0 only)";
  return nullptr;
}

void KrcStateMachine::stop(KrcStopReason reason) noexcept {
  state_ = fri::State::monitor;
  restart_blocked_ = true;
  consecutive_misses_ = 0;
  result_.tau_add_Nm.setZero();
  result_.event = KrcEvent::stopped;
  result_.stop_reason = reason;
  ++counters_.stops;
}

const KrcCycleResult& KrcStateMachine::end_cycle() noexcept {
  ++counters_.cycles;
  rate(answered_, latency_s_);
  quality_ = quality_from_statistics();
  if (!answered_) ++counters_.missing;

  result_.answered = answered_;
  result_.held = false;
  result_.event = KrcEvent::none;
  result_.stop_reason = KrcStopReason::none;
  result_.latency_s = latency_s_;
  const std::int32_t request = answer_.krl.int_data[fri::kKrlRequestIndex];

  if (state_ == fri::State::command) {
    if (!at_least(quality_, fri::Quality::bad)) {
      stop(KrcStopReason::quality_unacceptable);
    } else if (answered_) {
      if (request != fri::kKrlRequestCommand) {  // friStop() in the KRL program
        state_ = fri::State::monitor;
        result_.tau_add_Nm.setZero();
        result_.event = KrcEvent::left_command;
        ++counters_.left_command;
      } else if (answer_.cmd.cmd_flags != command_flags_) {
        stop(KrcStopReason::flags_changed);
      } else if (impedance_problem(answer_) != nullptr) {
        stop(KrcStopReason::not_zero_impedance);
      } else {
        bool jump = false;
        for (std::size_t j = 0; j < fri::kJoints; ++j)
          jump = jump || !(std::abs(answer_.cmd.jnt_pos[j] - msr_q_[j]) <= config_.max_position_deviation_rad);
        if (jump) {
          stop(KrcStopReason::position_jump);
        } else {
          for (int j = 0; j < kNumJoints; ++j)
            result_.tau_add_Nm[j] = static_cast<double>(answer_.cmd.add_jnt_trq[static_cast<std::size_t>(j)]);
          consecutive_misses_ = 0;
          ++counters_.torque_cycles;
        }
      }
    } else if (++consecutive_misses_ >= config_.max_consecutive_misses) {
      stop(KrcStopReason::missed_answers);
    } else {
      result_.held = true;  // tau_add_Nm keeps the last command
      ++counters_.held_cycles;
    }
  } else {
    result_.tau_add_Nm.setZero();
    if (answered_) {
      if (request != fri::kKrlRequestCommand) {
        restart_blocked_ = false;
      } else if (!restart_blocked_ && at_least(quality_, config_.min_quality_to_start)) {
        if (const char* problem = impedance_problem(answer_); problem != nullptr) {
          if (last_refusal_ != problem) ++counters_.start_refused;  // counted once per reason in a row
          last_refusal_ = problem;
        } else {
          state_ = fri::State::command;  // friStart(): the next measurement says CMD
          command_flags_ = answer_.cmd.cmd_flags;
          consecutive_misses_ = 0;
          last_refusal_ = "";
          result_.event = KrcEvent::entered_command;
          ++counters_.entered_command;
        }
      }
    }
  }
  result_.state = state_;
  result_.quality = quality_;
  return result_;
}

}  // namespace hfpc::io
