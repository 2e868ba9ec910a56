// SPDX-License-Identifier: Apache-2.0
#include "task/phase_plan.hpp"

#include <algorithm>

namespace hfpc::task {

double PhasePlan::total_s() const {
  return of(Phase::approach) + of(Phase::contact) + of(Phase::task) + of(Phase::release) + of(Phase::grasp) +
         of(Phase::retreat);
}

double PhasePlan::remaining_s(Phase phase, double in_phase_s) const {
  const double rest_of_phase = std::max(0.0, of(phase) - in_phase_s);
  switch (phase) {
    case Phase::approach:
      return rest_of_phase + of(Phase::contact) + of(Phase::task) + of(Phase::release) + of(Phase::grasp) +
             of(Phase::retreat);
    case Phase::contact:
      return rest_of_phase + of(Phase::task) + of(Phase::release) + of(Phase::grasp) + of(Phase::retreat);
    case Phase::task:
      return rest_of_phase + of(Phase::release) + of(Phase::grasp) + of(Phase::retreat);
    case Phase::release:
      return rest_of_phase + of(Phase::grasp) + of(Phase::retreat);
    case Phase::grasp:
    case Phase::safe_stop:
      return rest_of_phase + of(Phase::retreat);
    case Phase::retreat:
      return rest_of_phase;
    case Phase::done:
      return 0.0;
  }
  return 0.0;
}

PhasePlan plan_phases(const ContactTaskConfig& c) {
  PhasePlan plan;
  const auto set = [&](Phase phase, double duration_s) {
    plan.duration_s[static_cast<std::size_t>(phase)] = duration_s;
  };
  set(Phase::approach, c.approach_duration_s + c.approach_settle_s);
  // Position mode presses along a quintic; the force-controlled modes wait for contact, then settle.
  set(Phase::contact,
      (c.mode == ControlMode::position ? c.baseline_press_duration_s : c.contact_force_ramp_s) + c.contact_settle_s);
  double task_s = 0.0;
  if (c.kind == TaskKind::press) {
    for (const ForceSetpoint& sp : c.setpoints) task_s += sp.ramp_s + sp.hold_s;
  } else {
    task_s = c.drag_force_ramp_s + c.drag_settle_s + c.drag_duration_s + c.drag_hold_s;
  }
  set(Phase::task, task_s);
  set(Phase::release, c.release_ramp_s);
  if (c.grasp.enabled) {
    // The place stage is a guarded move at place_speed_m_s from above to below the grasp point, which ends
    // earlier where the table is felt: the plan counts it whole.
    constexpr double kPlaceTravel_m = GraspConfig::kPlaceStartHeight_m + GraspConfig::kPlaceOvertravel_m;
    const GraspConfig& g = c.grasp;
    set(Phase::grasp, g.liftoff_duration_s + g.move_duration_s + g.descend_duration_s + g.close_s +
                          2.0 * g.lift_duration_s + g.hold_s + kPlaceTravel_m / g.place_speed_m_s + g.open_s);
  }
  set(Phase::retreat, c.retreat_duration_s);
  set(Phase::safe_stop, c.safe_stop_hold_s);
  return plan;
}

}  // namespace hfpc::task
