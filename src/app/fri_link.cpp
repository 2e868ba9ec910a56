// SPDX-License-Identifier: Apache-2.0
#include "app/fri_link.hpp"

#include <iostream>
#include <stdexcept>

#include "io/config.hpp"
#include "io/udp_socket.hpp"

namespace hfpc::app {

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

io::FriRobotConfig fri_robot_config(const RemoteLinkOptions& link, double control_period_s, std::size_t max_cycles) {
  if (link.ft_url.empty())
    throw io::ConfigError("--robot " + link.robot_url + " needs --ft netft://HOST[:PORT] (the F/T sensor)");
  const auto [fri_host, fri_port] = parse_url("--robot", link.robot_url, "fri", std::nullopt);
  const auto [ft_host, ft_port] = parse_url("--ft", link.ft_url, "netft", io::netft::kRdtPort);
  io::FriRobotConfig config;
  config.fri.bind_address = fri_host;
  config.fri.port = fri_port;
  config.ft.sensor_address = ft_host;
  config.ft.sensor_port = ft_port;
  config.ft.bind_address = fri_host == "127.0.0.1" ? "127.0.0.1" : "0.0.0.0";
  config.ft.counts = {link.ft_counts_per_N, link.ft_counts_per_Nm};
  try {
    config.ft.counts.validate();
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError(std::string("--ft-counts-per-N / --ft-counts-per-Nm: ") + e.what());
  }
  config.control_period_s = control_period_s;
  config.max_cycles = max_cycles;
  return config;
}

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

RemoteSession::RemoteSession(const io::FriRobotConfig& config, bool quiet)
    : realtime_(io::enter_realtime(80)), robot_(config), quiet_(quiet) {
  if (!quiet_) {
    std::cerr << "hfpc: real time: " << realtime_.message << "\n"
              << "hfpc: waiting for FRI measurements on " << config.fri.bind_address << ":" << robot_.fri().local_port()
              << " and Net F/T records from " << config.ft.sensor_address << ":" << config.ft.sensor_port << "\n";
  }
}

RemoteSession::~RemoteSession() {
  if (!finished_) finish();
}

void RemoteSession::step(bool ok, const char* what) {
  if (ok) return;
  finish();
  throw std::runtime_error(std::string("fri: ") + what + ": " + robot_.last_error());
}

void RemoteSession::connect() { step(robot_.connect(kConnectTimeout), "connect"); }

void RemoteSession::bias_ft() { step(robot_.bias_ft(kBiasSettleCycles), "F/T bias"); }

void RemoteSession::enter_command_mode() {
  commanded_ = true;
  step(robot_.enter_command_mode(kModeSwitchTimeout), "command mode");
  if (!quiet_) std::cerr << "hfpc: KRC in command mode\n";
}

bool RemoteSession::finish() {
  const bool in_monitor = robot_.connected() && robot_.leave_command_mode(kModeSwitchTimeout);
  if (!finished_) io::leave_realtime(realtime_);
  finished_ = true;
  if (!quiet_ && commanded_ && !in_monitor) std::cerr << "hfpc: the KRC did not confirm monitor mode at the end\n";
  return in_monitor;
}

}  // namespace hfpc::app
