// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc krc-sim`: the simulated robot side over the network. Serves a scenario's world (sim::SimulatedRobot)
// on 127.0.0.1 as a KUKA KRC with FRI 1.0 and an ATI Net F/T box would: every cycle it sends a measurement
// datagram to the remote's port and takes the answer from whoever answers (io::KrcStateMachine: quality,
// MON/CMD, hold, stop); it listens for RDT requests and streams the simulated sensor to the requester. Real-time:
// cycles paced with clock_nanosleep; stops on SIGINT or after --duration-s. docs/fri.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace hfpc::app {

struct KrcSimOptions {
  std::filesystem::path scenario_file;
  std::vector<std::string> overrides;  ///< --set KEY=VALUE
  std::optional<std::uint64_t> seed;
  std::uint16_t fri_port = 49938;         ///< where the measurements go (the remote listens there)
  std::uint16_t ft_port = 49152;          ///< where the simulated Net F/T listens for RDT requests
  double cycle_ms = 3.0;                  ///< friOpen(3); replaces world.control_period_s
  double duration_s = 0.0;                ///< 0: until SIGINT
  int max_missed = 10;                    ///< consecutive missing answers in CMD before the stop
  std::string start_quality = "perfect";  ///< MON -> CMD from this quality up: perfect | ok | bad
  double answer_window = 0.8;             ///< share of the cycle the KRC waits for the answer
  int plant_delay_cycles = 0;             ///< world.plant.command_delay_cycles inside krc-sim (0: the network's only)
  double force_counts_per_N = 1'000'000.0;
  double torque_counts_per_Nm = 1'000'000.0;
  bool hold_until_command = false;  ///< the world is not stepped before the first CMD cycle
  bool quiet = false;
};

/// Registers the `krc-sim` subcommand on app, filling options.
CLI::App* add_krc_sim_command(CLI::App& app, KrcSimOptions& options);

/// Exit codes: 0 stopped (SIGINT or --duration-s), 1 a socket could not be opened, 2 bad input.
/// Throws io::ConfigError or std::invalid_argument on bad input, io::UdpError when a port cannot be bound.
int run_krc_sim(const KrcSimOptions& options);

}  // namespace hfpc::app
