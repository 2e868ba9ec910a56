// SPDX-License-Identifier: Apache-2.0
#pragma once
// Task phases (report section 1.2: approach -> contact -> the task, then release, the grasp of the object once it
// sticks out (report section 6.4) and retreat; a sequence's later moves and its hand steps, task_step.hpp) and the
// record of each transition: its time and a reason that is a static string (nothing is allocated when a phase
// changes).
#include <cstdint>

namespace hfpc::task {

/// move: a later move step (position control of every DoF); hand: a hand step (task_step.hpp).
enum class Phase : std::uint8_t { approach, contact, task, release, grasp, retreat, done, safe_stop, move, hand };

const char* to_string(Phase phase);

struct PhaseEvent {
  double t_s = 0.0;
  Phase from = Phase::approach;
  Phase to = Phase::approach;
  const char* reason = "";
};

}  // namespace hfpc::task
