// SPDX-License-Identifier: Apache-2.0
#pragma once
// The loop of `hfpc krc-sim` (app/krc_sim.hpp): the simulated KRC with FRI 1.0 and the Net F/T box on 127.0.0.1,
// one cycle at a time in real time. Internal to app.
#include <string>

#include "app/krc_sim.hpp"
#include "app/scenario.hpp"
#include "io/krc_state_machine.hpp"
#include "io/netft_rdt.hpp"
#include "sim/world_config.hpp"

namespace hfpc::app {

/// Serves `world` (its start pose the scenario's) until SIGINT or --duration-s; returns the summary table.
/// Throws io::UdpError when a port cannot be bound.
std::string serve_krc_sim(const KrcSimOptions& options, const Scenario& scenario, const sim::WorldConfig& world,
                          const io::KrcConfig& krc_config, const io::netft::CountsPerUnit& counts);

}  // namespace hfpc::app
