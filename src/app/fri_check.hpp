// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc fri-check`: the first-run checklist's steps 1-3 on a robot behind FRI 1.0 (docs/fri.md), each a short job
// that ends back in monitor mode with a verdict:
//   monitor      MON only, zero torque: the link's rate, quality, round trip, the KRC's answer rate, the joints;
//   zero-torque  MON -> CMD with K = D = 0 and tau = 0 (the KRC compensates gravity only): the joints' drift;
//   hold         MON -> CMD, the joint-space PD of the approach controller holding the pose at activation (the KRC
//                compensates gravity): the worst deviation.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/fri_link.hpp"

namespace CLI {
class App;
}

namespace hfpc::app {

enum class FriCheckStep { monitor, zero_torque, hold };

struct FriCheckOptions {
  std::filesystem::path scenario_file;  ///< its arm's control_period_s, supervisor.* and task.approach gains
  std::vector<std::string> overrides;   ///< --set KEY=VALUE
  RemoteLinkOptions link;
  FriCheckStep step = FriCheckStep::monitor;
  double duration_s = 5.0;
  double max_drift_rad = 0.05;                    ///< zero-torque: fail beyond this drift of any joint (and stop there)
  double max_deviation_rad = 0.005;               ///< hold: fail beyond this deviation of any joint (and stop there)
  std::optional<std::filesystem::path> out_file;  ///< JSON summary
  bool quiet = false;
};

/// Registers `fri-check` on app, filling options (robot_url and step as strings, checked by run_fri_check).
struct FriCheckCommandLine {
  FriCheckOptions options;
  std::string robot_url, step = "monitor", out_file;
};
CLI::App* add_fri_check_command(CLI::App& app, FriCheckCommandLine& command_line);

/// Exit codes: 0 the step passed, 1 it failed (the link, the drift or deviation, a safety stop), 2 bad input, 130
/// SIGINT (back in MON first). Throws io::ConfigError on bad input, io::UdpError when the port cannot be bound.
int run_fri_check(const FriCheckCommandLine& command_line);

}  // namespace hfpc::app
