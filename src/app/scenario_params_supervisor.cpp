// SPDX-License-Identifier: Apache-2.0
// The declarations of the supervisor and success sections (scenario_params.hpp); a table, exempt from
// the function length rule.
#include "app/scenario_keys.hpp"
#include "app/scenario_params.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app::detail {

std::vector<ScenarioKey> supervisor_params() {
  using T = io::ParamType;
  return {
      // supervisor
      {io::with_bound(task::SupervisorConfig::kContactForceFactor,
                      {.path = "supervisor.contact_force_factor", .doc = "abort above max(factor x set point, floor)"}),
       HFPC_TO(supervisor.contact_force_factor)},
      {io::with_bound(task::SupervisorConfig::kContactForceFloor,
                      {.path = "supervisor.contact_force_floor_N", .doc = "that floor"}),
       HFPC_TO(supervisor.contact_force_floor_N)},
      {io::with_bound(
           task::SupervisorConfig::kTorqueLimitFraction,
           {.path = "supervisor.torque_limit_fraction", .doc = "of each joint's torque limit, on the measured torque"}),
       HFPC_TO(supervisor.torque_limit_fraction)},
      {io::with_bound(task::SupervisorConfig::kJointPositionMargin,
                      {.path = "supervisor.joint_position_margin_rad", .doc = "from each position limit"}),
       HFPC_TO(supervisor.joint_position_margin_rad)},
      {io::with_bound(task::SupervisorConfig::kVelocityLimitFraction,
                      {.path = "supervisor.velocity_limit_fraction", .doc = "of each joint's velocity limit"}),
       HFPC_TO(supervisor.velocity_limit_fraction)},
      {io::with_bound(task::SupervisorConfig::kWorkspace, {.path = "supervisor.workspace_min_ws_m",
                                                           .type = T::vector,
                                                           .doc = "palm box in {ws}, checked after the approach",
                                                           .size = 3}),
       HFPC_TO(supervisor.workspace_min_ws_m)},
      {io::with_bound(task::SupervisorConfig::kWorkspace,
                      {.path = "supervisor.workspace_max_ws_m",
                       .type = T::vector,
                       .doc = "its far corner; above workspace_min_ws_m on every axis",
                       .size = 3}),
       HFPC_TO(supervisor.workspace_max_ws_m)},
      {io::with_bound(
           task::SupervisorConfig::kFtStale,
           {.path = "supervisor.ft_stale_s",
            .doc =
                "the raw F/T reading bit-identical for this long (ceil(this / control period) cycles) is stale; also "
                "0 or >= 2 control periods (the arm file's control_period_s)"}),
       HFPC_TO(supervisor.ft_stale_s)},
      {io::with_bound(task::SupervisorConfig::kWatchdogFactor,
                      {.path = "supervisor.watchdog_factor", .doc = "a time-stamp gap above this is a missed cycle"}),
       HFPC_TO(supervisor.watchdog_factor)},
      {io::with_bound(
           task::SupervisorConfig::kFtSpikeForce,
           {.path = "supervisor.ft_spike_force_N", .doc = "single-sample F/T outliers above this jump are rejected"}),
       HFPC_TO(supervisor.ft_spike_force_N)},
      {io::with_bound(
           task::SupervisorConfig::kQGlitch,
           {.path = "supervisor.q_glitch_rad", .doc = "single-cycle encoder glitches above this are rejected"}),
       HFPC_TO(supervisor.q_glitch_rad)},
      {io::with_bound(task::SupervisorConfig::kLinkClearanceMin,
                      {.path = "supervisor.link_clearance_min_m",
                       .doc = "links, wrist and F/T sensor at least this far from the believed table"}),
       HFPC_TO(supervisor.link_clearance_min_m)},
      // success
      {{.path = "success.force_error_max_N",
        .lo = 0.0,
        .hi = 100.0,
        .lo_open = true,
        .unit = "N",
        .doc = "every force window (press: each set point's hold, drag: the drag): max |set point - measured|"},
       HFPC_TO(success.force_error_max_N)},
      {{.path = "success.force_error_rms_max_N",
        .lo = 0.0,
        .hi = 100.0,
        .lo_open = true,
        .unit = "N",
        .doc = "every force window: RMS of set point - measured"},
       HFPC_TO(success.force_error_rms_max_N)},
      {{.path = "success.overhang_min_m",
        .lo = 0.0,
        .hi = 1.0,
        .unit = "m",
        .doc = "the ruler must stick out this far past the edge",
        .optional = true},
       HFPC_TO(success.overhang_min_m)},
      {{.path = "success.displacement_min_m",
        .lo = 0.0,
        .hi = 1.0,
        .unit = "m",
        .doc = "the object must move this far on the table",
        .optional = true},
       HFPC_TO(success.displacement_min_m)},
      {{.path = "success.button_travel_min_m",
        .lo = 0.0,
        .hi = 0.1,
        .unit = "m",
        .doc = "the button head must travel this far",
        .optional = true},
       HFPC_TO(success.button_travel_min_m)},
  };
}

}  // namespace hfpc::app::detail
