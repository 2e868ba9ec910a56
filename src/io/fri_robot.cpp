// SPDX-License-Identifier: Apache-2.0
#include "io/fri_robot.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "model/bound.hpp"
#include "model/require.hpp"

namespace hfpc::io {

namespace {

constexpr Require require{"io::FriRobotConfig"};

const FriRobotConfig& validated(const FriRobotConfig& c) {
  require(Bound{.lo = 1e-3, .hi = 0.1, .unit = "s (FRI's 1..100 ms)"}, "control_period_s", c.control_period_s);
  require(c.measurement_timeout.count() > 0 && c.link_timeout >= c.measurement_timeout, "measurement_timeout",
          "> 0 and <= link_timeout");
  require(c.ft_wait.count() >= 0, "ft_wait", ">= 0");
  return c;
}

}  // namespace

FriRobot::FriRobot(const FriRobotConfig& config) : config_(validated(config)), fri_(config.fri), ft_(config.ft) {
  round_trips_us_.reserve(config.max_cycles);
}

bool FriRobot::next_measurement(std::chrono::nanoseconds timeout) noexcept {
  if (!fri_.receive(timeout)) {
    ++counters_.measurement_timeouts;
    if (Clock::now() - last_measurement_at_ > config_.link_timeout) connected_ = false;
    return false;
  }
  received_at_ = Clock::now();
  last_measurement_at_ = received_at_;
  connected_ = true;
  ++counters_.cycles;
  // The records that arrived meanwhile; if none, a short wait for the one sent with this cycle.
  ft_.poll(std::chrono::nanoseconds(0));
  if (ft_.counters().records == ft_records_seen_ && config_.ft_wait.count() > 0) ft_.poll(config_.ft_wait);
  if (ft_.counters().records == ft_records_seen_) ++counters_.ft_stale_cycles;
  ft_records_seen_ = ft_.counters().records;

  const FriMeasurement& m = fri_.measurement();
  to_robot_measurement(m, measurement_);
  measurement_.ft_raw_s = ft_.latest().ft_s;  // the newest healthy record; a stalled stream repeats it
  measurement_.ft_cycle_mean_s = ft_.take_mean();
  measurement_.torque_accepted = m.torque_allowed;
  if (!m.torque_allowed) ++counters_.cycles_without_torque;
  return true;
}

void FriRobot::command(const RobotCommand& command) {
  if (!fri_.send(command)) return;  // nothing to answer (counted by FriRemote), or the send failed
  ++counters_.commands;
  if (round_trips_us_.size() < round_trips_us_.capacity())
    round_trips_us_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - received_at_).count());
  if (fri_.last_verdict() == fri::TorqueVerdict::sent)
    applied_Nm_ = command.tau_add_Nm;
  else
    applied_Nm_.setZero();
}

void FriRobot::step_cycle() {
  const auto deadline = Clock::now() + config_.measurement_timeout;
  while (!next_measurement(config_.measurement_timeout)) {
    if (!connected_ || Clock::now() >= deadline) return;
  }
}

bool FriRobot::idle_cycle() noexcept {
  fri_.send(RobotCommand{});
  applied_Nm_.setZero();
  return next_measurement(config_.measurement_timeout);
}

bool FriRobot::connect(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  last_measurement_at_ = Clock::now();
  bool have_measurement = false;
  auto next_request = Clock::now();
  while (Clock::now() < deadline) {
    if (!ft_.latest().valid && Clock::now() >= next_request) {
      ft_.start_streaming();  // UDP may lose the request: repeat it until records come
      next_request = Clock::now() + std::chrono::milliseconds(50);
    }
    if (have_measurement ? idle_cycle() : next_measurement(config_.measurement_timeout)) have_measurement = true;
    if (have_measurement && ft_.latest().valid) {
      const double krc_period_s = fri_.measurement().msr_sample_time_s;
      if (std::abs(krc_period_s - config_.control_period_s) > 1e-6) {
        last_error_ = "the KRC's FRI cycle (desiredMsrSampleTime) differs from the scenario's control period";
        return false;
      }
      return true;
    }
  }
  last_error_ = !have_measurement ? "no FRI measurement datagram arrived" : "no Net F/T record arrived";
  return false;
}

bool FriRobot::bias_ft(int settle_cycles) {
  if (!ft_.bias()) {
    last_error_ = "the Net F/T bias request could not be sent";
    return false;
  }
  for (int k = 0; k < settle_cycles; ++k)
    if (!idle_cycle() && !connected_) {
      last_error_ = "the FRI link was lost while biasing the F/T sensor";
      return false;
    }
  return true;
}

bool FriRobot::enter_command_mode(std::chrono::milliseconds timeout) {
  fri_.request_command_mode(true);
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (fri_.measurement().state == fri::State::command && fri_.measurement().torque_allowed) return true;
    if (!idle_cycle() && !connected_) break;
  }
  fri_.request_command_mode(false);
  last_error_ = connected_ ? "the KRC did not switch to command mode (is the KRL program running? link quality?)"
                           : "the FRI link was lost while waiting for command mode";
  return false;
}

bool FriRobot::leave_command_mode(std::chrono::milliseconds timeout) {
  fri_.request_command_mode(false);
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (fri_.measurement().state != fri::State::command) return true;
    if (!idle_cycle() && !connected_) break;
  }
  last_error_ = "the KRC did not go back to monitor mode";
  return false;
}

}  // namespace hfpc::io
