// SPDX-License-Identifier: Apache-2.0
#pragma once
// What every command that drives a robot behind FRI 1.0 and a Net F/T box shares (`hfpc run --robot`, `hfpc
// calibrate --robot`, `hfpc fri-check`; docs/fri.md): the addresses on the command line, the FriRobot built from
// them, and the session around a job: real time, the link, the F/T bias, MON -> CMD, and back to MON at the end,
// whatever ended the job.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "io/fri_robot.hpp"
#include "io/realtime.hpp"

namespace hfpc::app {

struct RemoteLinkOptions {
  std::string robot_url;                 ///< fri://HOST:PORT: where this PC receives the KRC's measurements
  std::string ft_url;                    ///< netft://HOST[:PORT] of the Net F/T box (port 49152 by default)
  double ft_counts_per_N = 1'000'000.0;  ///< the box's calibration page
  double ft_counts_per_Nm = 1'000'000.0;
};

/// HOST and PORT of "SCHEME://HOST[:PORT]" (bad input: io::ConfigError naming the option).
std::pair<std::string, std::uint16_t> parse_url(const std::string& option, const std::string& url,
                                                const std::string& scheme, std::optional<std::uint16_t> default_port);

/// The FriRobot of the command line's addresses (bad input: io::ConfigError naming the option). max_cycles: the
/// round trips kept.
io::FriRobotConfig fri_robot_config(const RemoteLinkOptions& link, double control_period_s, std::size_t max_cycles);

/// The link's counters for summary.json and the commands' JSON outputs.
nlohmann::json link_counters_json(const io::FriRobot& robot);

/// How long the set-up waits for the link (the first datagrams, command mode).
inline constexpr std::chrono::milliseconds kConnectTimeout{5000};
inline constexpr std::chrono::milliseconds kModeSwitchTimeout{3000};
/// Cycles the F/T bias is given to show in the stream before anything averages it.
inline constexpr int kBiasSettleCycles = 20;

/// One job on the robot: SCHED_FIFO and mlockall where permitted (said on stderr unless quiet), the FriRobot
/// (throws io::UdpError when the port cannot be bound). The set-up steps throw std::runtime_error naming the step
/// and the link's reason. The destructor asks for MON and leaves real time if the job did not (an exception).
class RemoteSession {
 public:
  RemoteSession(const io::FriRobotConfig& config, bool quiet);
  ~RemoteSession();
  RemoteSession(const RemoteSession&) = delete;
  RemoteSession& operator=(const RemoteSession&) = delete;

  /// The first measurement and the first healthy F/T record (MON, zero torque).
  void connect();
  /// The box's software bias with the hand still and free (report 4.2).
  void bias_ft();
  /// MON -> CMD: $FRI_FRM_INT[1] = 1 until a measurement says CMD with quality >= BAD.
  void enter_command_mode();
  /// Back to MON (zero torque until the KRC confirms) and normal scheduling; true when the KRC confirmed MON.
  bool finish();

  io::FriRobot& robot() { return robot_; }
  const io::RealtimeSetup& realtime() const { return realtime_; }

 private:
  void step(bool ok, const char* what);

  io::RealtimeSetup realtime_;
  io::FriRobot robot_;
  bool quiet_;
  bool commanded_ = false;  ///< command mode was asked for
  bool finished_ = false;
};

}  // namespace hfpc::app
