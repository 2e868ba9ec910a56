// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planned simulated duration of each step of a ContactTask, from its configuration alone (the same timings
// ContactTask::update() waits for; docs/task.md, "Steps and their exit rules"). Contact detection is counted
// at the contact force ramp: the palm starts above the object and touches within it on the shipped scenarios; a
// later touch is seen as the step overrunning its plan. For progress bars and ETAs.
#include <vector>

#include "task/contact_task.hpp"
#include "task/phase.hpp"

namespace hfpc::task {

struct PhasePlan {
  std::vector<double> step_duration_s;  ///< planned, per step of ContactTaskConfig::steps
  std::vector<Phase> step_phase;        ///< the phase each step runs in
  double safe_stop_hold_s = 0.0;
  double safe_stop_retreat_s = 0.0;  ///< the last step's, the retreat's

  /// Every step.
  double total_s() const;
  /// The steps that run in `phase` (press_button's four presses: task).
  double of(Phase phase) const;
  /// The simulated time still planned from in_step_s into step `step` to done: what is left of this step (0 once
  /// it has overrun) and every later step. 0 past the last step.
  double remaining_s(std::size_t step, double in_step_s) const;
  /// The same during a safe stop, in_phase_s into `phase` (safe_stop: its hold, then the retreat; retreat: its rest).
  double remaining_in_safe_stop_s(Phase phase, double in_phase_s) const;
};

PhasePlan plan_phases(const ContactTaskConfig& config);

}  // namespace hfpc::task
