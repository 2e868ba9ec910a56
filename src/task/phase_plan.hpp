// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planned simulated duration of each phase of a ContactTask, from its configuration alone (the same timings
// ContactTask::update() waits for; docs/task.md, "Phases and their exit rules"). Contact detection is counted
// at the contact force ramp: the palm starts hover_height_m above the object and touches within it on the
// shipped scenarios; a later touch is seen as the phase overrunning its plan. For progress bars and ETAs.
#include <array>

#include "task/contact_task.hpp"
#include "task/phase.hpp"

namespace hfpc::task {

struct PhasePlan {
  /// Planned duration of each phase, indexed by Phase (done: 0; safe_stop: its hold).
  std::array<double, 7> duration_s{};

  double of(Phase phase) const { return duration_s[static_cast<std::size_t>(phase)]; }
  /// approach + contact + task + release + retreat.
  double total_s() const;
  /// The simulated time still planned from in_phase_s into `phase` to done: what is left of this phase (0 once
  /// it has overrun) and every later phase (a safe stop: its hold, then the retreat). 0 when done.
  double remaining_s(Phase phase, double in_phase_s) const;
};

PhasePlan plan_phases(const ContactTaskConfig& config);

}  // namespace hfpc::task
