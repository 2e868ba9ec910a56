// SPDX-License-Identifier: Apache-2.0
#include "app/krc_sim.hpp"
#include "app/arm_file.hpp"

#include "app/krc_sim_server.hpp"

#include <time.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "app/cli_checks.hpp"
#include "app/data_dir.hpp"
#include "app/run_scenario.hpp"
#include "app/scenario.hpp"
#include "io/config.hpp"
#include "io/console.hpp"
#include "io/fri_protocol.hpp"
#include "io/krc_state_machine.hpp"
#include "io/netft_rdt.hpp"
#include "io/statistics.hpp"
#include "io/udp_socket.hpp"
#include "model/enum_names.hpp"
#include "model/kinematics.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {

namespace {

// --start-quality's names: the qualities at which commanding is allowed (FRI: from BAD up).
constexpr std::array<EnumName<io::fri::Quality>, 3> kStartQualityNames{{
    {io::fri::Quality::perfect, "perfect"},
    {io::fri::Quality::ok, "ok"},
    {io::fri::Quality::bad, "bad"},
}};

io::fri::Quality quality_from_string(const std::string& name) {
  for (const EnumName<io::fri::Quality>& quality : kStartQualityNames)
    if (name == quality.name) return quality.value;
  throw io::ConfigError("--start-quality: '" + name + "' is not one of " + enum_names(kStartQualityNames));
}

std::vector<std::string> start_quality_names() {
  std::vector<std::string> names;
  for (const EnumName<io::fri::Quality>& quality : kStartQualityNames) names.emplace_back(quality.name);
  return names;
}

}  // namespace

CLI::App* add_krc_sim_command(CLI::App& app, KrcSimOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "krc-sim",
      "Serve a scenario's simulated robot over the network on 127.0.0.1, as a KUKA KRC with FRI 1.0 and an ATI "
      "Net F/T box would: every cycle a measurement datagram (916 bytes) goes to --fri-port and the answer "
      "(376 bytes) is taken from whoever answers; RDT requests on --ft-port start a stream of the simulated "
      "sensor to the requester. The KRC side starts in monitor mode (MON), switches to command mode (CMD) when the "
      "answers carry $FRI_FRM_INT[1] = 1 and the link quality is good enough, holds the last command on a missing "
      "answer and stops after --max-missed in a row; in MON its own joint impedance (1000 Nm/rad, damping 0.7) holds "
      "the "
      "pose at which MON began. The command delay and lost datagrams "
      "come from the network: world.plant.command_delay_cycles (unless --plant-delay-cycles) and "
      "lost_datagram_probability are set to 0. "
      "Runs in real time until Ctrl-C or --duration-s. docs/fri.md");
  cmd->add_option("scenario", o.scenario_file, "Scenario file (scenarios/*.yaml): its world and start pose")
      ->required();
  cmd->add_option("--fri-port", o.fri_port, "UDP port on 127.0.0.1 the measurements are sent to (the remote's)")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--ft-port", o.ft_port, "UDP port on 127.0.0.1 the simulated Net F/T listens on for RDT requests")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--cycle-ms", o.cycle_ms,
                  "FRI cycle time, ms (friOpen): a whole multiple of world.physics_timestep_s; replaces "
                  "the arm file's control_period_s")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--duration-s", o.duration_s, "Stop after this many seconds of wall time (0: until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--max-missed", o.max_missed,
                  "In CMD: consecutive missing answers (each holding the last command) before the KRC stops")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--start-quality", o.start_quality,
                  "Lowest link quality at which a CMD request is granted: perfect (as the public KRL examples), ok, "
                  "bad")
      ->capture_default_str()
      ->check(CLI::IsMember(start_quality_names()));
  cmd->add_option("--answer-window", o.answer_window,
                  "Share of the cycle the KRC waits for the answer before stepping the robot")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 0.95));
  cmd->add_option("--plant-delay-cycles", o.plant_delay_cycles,
                  "Command delay the simulated plant adds on top of the network, cycles (world.plant."
                  "command_delay_cycles; 0: an answer in time acts from the next physics cycle, 1: as `hfpc run`)")
      ->capture_default_str()
      ->check(CLI::Range(0, 5));
  cmd->add_option("--counts-per-N", o.force_counts_per_N, "Net F/T force scale of the streamed records, counts/N")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  cmd->add_option("--counts-per-Nm", o.torque_counts_per_Nm, "Net F/T torque scale, counts/Nm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e10));
  cmd->add_option("--set", o.overrides, "Override a scenario key (repeatable), as for `hfpc run`");
  cmd->add_option("--seed", o.seed, "Random seed of the simulated sensor and plant (overrides world.seed)")
      ->check(seed_range());
  cmd->add_flag("--hold-until-command", o.hold_until_command,
                "Do not step the world before the first CMD cycle (the arm stands still at its start pose: for a "
                "comparison with the in-process run); by default the KRC's joint impedance holds it in MON");
  cmd->add_flag("--quiet", o.quiet, "Only errors; no events and no summary");
  return cmd;
}

int run_krc_sim(const KrcSimOptions& o) {
  // Everything is checked before a socket is opened.
  if (!(o.cycle_ms >= 1.0 && o.cycle_ms <= 100.0))
    throw io::ConfigError("--cycle-ms: " + std::to_string(o.cycle_ms) + " is out of range: allowed [1, 100] ms");
  if (!(o.duration_s >= 0.0 && std::isfinite(o.duration_s)))
    throw io::ConfigError("--duration-s: must be a finite number >= 0");
  if (!(o.answer_window >= 0.1 && o.answer_window <= 0.95))
    throw io::ConfigError("--answer-window: allowed [0.1, 0.95] of the cycle");
  const model::RobotModel model = load_scenario_arm(o.scenario_file, o.overrides).model;
  Scenario scenario = load_scenario(o.scenario_file, o.overrides, model);
  sim::WorldConfig world = scenario.world;
  if (o.seed) world.seed = *o.seed;
  const double cycle_s = o.cycle_ms * 1e-3;
  const double steps = cycle_s / world.physics_timestep_s;
  if (std::abs(steps - std::round(steps)) > 1e-6)
    throw io::ConfigError("--cycle-ms: " + std::to_string(o.cycle_ms) +
                          " ms is not a whole multiple of world.physics_timestep_s (" +
                          std::to_string(world.physics_timestep_s * 1e3) + " ms)");
  world.control_period_s = cycle_s;
  if (o.plant_delay_cycles < 0 || o.plant_delay_cycles > sim::PlantConfig::kMaxCommandDelayCycles)
    throw io::ConfigError("--plant-delay-cycles: allowed [0, 5]");
  world.plant.command_delay_cycles = o.plant_delay_cycles;  // 0: the delay is the network's
  world.plant.lost_datagram_probability = 0.0;

  io::KrcConfig krc_config;
  krc_config.cycle_s = cycle_s;
  krc_config.max_consecutive_misses = o.max_missed;
  krc_config.min_quality_to_start = quality_from_string(o.start_quality);
  krc_config.validate();
  io::netft::CountsPerUnit counts{o.force_counts_per_N, o.torque_counts_per_Nm};
  counts.validate();

  const std::string summary = serve_krc_sim(o, scenario, world, krc_config, counts);
  if (!o.quiet) std::cout << summary;
  return 0;
}

}  // namespace hfpc::app
