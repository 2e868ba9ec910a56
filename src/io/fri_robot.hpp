// SPDX-License-Identifier: Apache-2.0
#pragma once
// A KUKA LWR4+ behind FRI 1.0 with an ATI Net F/T box, as the control loop's RobotInterface (report section 6.1):
//
//   measure()     the latest measurement datagram (q, tau_msr, time, cycle) and the latest healthy RDT record;
//                 torque_accepted = CMD with quality >= BAD (the supervisor stops when it goes false)
//   command()     the command datagram answering that measurement, sent at once (io::FriRemote, fri::make_command)
//   step_cycle()  waits for the next measurement datagram, then takes the RDT records that arrived meanwhile
//
// Setup before the loop (not real time): connect() (the first measurement and the first F/T record), bias_ft(),
// enter_command_mode() (MON -> CMD on request, answering with zero torque); after it, leave_command_mode().
// A stalled Net F/T stream leaves the last record in every measurement, bit for bit: the supervisor's stale-F/T
// check (ft_stale_cycles) stops the task. No measurement for link_timeout: connected() turns false and the loop
// ends. Per cycle nothing allocates, locks or throws; only the constructor throws (UdpError, invalid_argument).
#include <chrono>
#include <cstdint>
#include <vector>

#include "io/fri_remote.hpp"
#include "io/netft_rdt.hpp"
#include "model/robot_interface.hpp"

namespace hfpc::io {

struct FriRobotConfig {
  FriRemoteConfig fri;
  NetFtConfig ft;
  /// The cycle the controller is designed for; the KRC's desiredMsrSampleTime must agree (connect()).
  double control_period_s = 0.003;
  /// step_cycle() waits this long for the next measurement before it counts a timeout and returns.
  std::chrono::nanoseconds measurement_timeout = std::chrono::milliseconds(20);
  /// No measurement for this long: connected() is false.
  std::chrono::nanoseconds link_timeout = std::chrono::milliseconds(200);
  /// After a measurement, when no RDT record arrived since the last one, wait this long for one (a Net F/T box
  /// streams at up to 7 kHz, so there normally is one; the wait keeps a record sent just before the measurement).
  std::chrono::nanoseconds ft_wait = std::chrono::microseconds(300);
  /// Round trips kept for the statistics (reserved at construction; more are not kept).
  std::size_t max_cycles = 100000;
};

struct FriRobotCounters {
  std::uint64_t cycles = 0;                 ///< measurements handed to the loop
  std::uint64_t measurement_timeouts = 0;   ///< step_cycle() calls that saw no new measurement
  std::uint64_t ft_stale_cycles = 0;        ///< measurements without a new RDT record since the previous one
  std::uint64_t cycles_without_torque = 0;  ///< measurements in MON or below BAD (torque not applied)
  std::uint64_t commands = 0;               ///< command() calls that sent an answer
};

class FriRobot final : public RobotInterface {
 public:
  /// Binds the FRI port and the Net F/T socket; throws UdpError or std::invalid_argument.
  explicit FriRobot(const FriRobotConfig& config);

  // Setup, before the loop (they answer every measurement with zero added torque while they wait).
  /// Waits for the first measurement and the first healthy F/T record (asking the box to stream); false on
  /// timeout, with the reason in last_error().
  bool connect(std::chrono::milliseconds timeout);
  /// Asks the box for a software bias (report 4.2: the hand still and free), then lets `settle_cycles` cycles pass.
  bool bias_ft(int settle_cycles);
  /// Requests CMD ($FRI_FRM_INT[1] = 1) and waits until a measurement says CMD with quality >= BAD.
  bool enter_command_mode(std::chrono::milliseconds timeout);
  /// Requests MON and answers with zero torque until the KRC is there (or the timeout).
  bool leave_command_mode(std::chrono::milliseconds timeout);
  const char* last_error() const noexcept { return last_error_; }

  // RobotInterface.
  RobotMeasurement measure() const override { return measurement_; }
  void command(const RobotCommand& command) override;
  void step_cycle() override;
  const JointVector& applied_command_Nm() const override { return applied_Nm_; }
  double control_period_s() const override { return config_.control_period_s; }
  bool connected() const override { return connected_; }

  const FriRemote& fri() const noexcept { return fri_; }
  const NetFtClient& ft() const noexcept { return ft_; }
  const FriRobotCounters& counters() const noexcept { return counters_; }
  /// Measurement received -> command sent, us, one per answered cycle (up to max_cycles).
  const std::vector<double>& round_trips_us() const noexcept { return round_trips_us_; }
  /// Forget the round trips so far (e.g. those of the setup).
  void clear_round_trips() noexcept { round_trips_us_.clear(); }

 private:
  using Clock = std::chrono::steady_clock;
  /// One receive: true with a new measurement (measurement_ updated).
  bool next_measurement(std::chrono::nanoseconds timeout) noexcept;
  /// Setup helper: answer the pending measurement with zero torque and wait for the next one.
  bool idle_cycle() noexcept;

  FriRobotConfig config_;
  FriRemote fri_;
  NetFtClient ft_;
  RobotMeasurement measurement_;
  JointVector applied_Nm_ = JointVector::Zero();
  Clock::time_point received_at_{};
  Clock::time_point last_measurement_at_{};
  std::uint64_t ft_records_seen_ = 0;
  bool connected_ = false;
  std::vector<double> round_trips_us_;
  FriRobotCounters counters_;
  const char* last_error_ = "";
};

}  // namespace hfpc::io
