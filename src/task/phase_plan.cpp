// SPDX-License-Identifier: Apache-2.0
#include "task/phase_plan.hpp"

#include <algorithm>

namespace hfpc::task {

double PhasePlan::total_s() const {
  double total = 0.0;
  for (const double d : step_duration_s) total += d;
  return total;
}

double PhasePlan::of(Phase phase) const {
  double total = 0.0;
  for (std::size_t i = 0; i < step_duration_s.size(); ++i)
    if (step_phase[i] == phase) total += step_duration_s[i];
  return total;
}

double PhasePlan::remaining_s(std::size_t step, double in_step_s) const {
  if (step >= step_duration_s.size()) return 0.0;
  double rest = std::max(0.0, step_duration_s[step] - in_step_s);
  for (std::size_t i = step + 1; i < step_duration_s.size(); ++i) rest += step_duration_s[i];
  return rest;
}

double PhasePlan::remaining_in_safe_stop_s(Phase phase, double in_phase_s) const {
  if (phase == Phase::safe_stop) return std::max(0.0, safe_stop_hold_s - in_phase_s) + safe_stop_retreat_s;
  if (phase == Phase::retreat) return std::max(0.0, safe_stop_retreat_s - in_phase_s);
  return 0.0;
}

PhasePlan plan_phases(const ContactTaskConfig& c) {
  PhasePlan plan;
  double grasp_s = 0.0;
  if (c.grasp.enabled) {
    // The place stage is a guarded move at place_speed_m_s from above to below the grasp point, which ends
    // earlier where the table is felt: the plan counts it whole.
    constexpr double kPlaceTravel_m = GraspConfig::kPlaceStartHeight_m + GraspConfig::kPlaceOvertravel_m;
    const GraspConfig& g = c.grasp;
    grasp_s = g.liftoff_duration_s + g.move_duration_s + g.descend_duration_s + g.close_s + 2.0 * g.lift_duration_s +
              g.hold_s + kPlaceTravel_m / g.place_speed_m_s + g.open_s;
  }
  const bool position_mode = c.mode == ControlMode::position;
  for (std::size_t i = 0; i < c.steps.size(); ++i) {
    plan.step_duration_s.push_back(planned_duration_s(c.steps[i], position_mode, c.baseline_press_duration_s, grasp_s));
    plan.step_phase.push_back(phase_of(c.steps[i], i));
  }
  plan.safe_stop_hold_s = c.safe_stop_hold_s;
  if (!c.steps.empty()) plan.safe_stop_retreat_s = c.steps.back().duration_s;
  return plan;
}

}  // namespace hfpc::task
