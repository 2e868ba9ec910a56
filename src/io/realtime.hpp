// SPDX-License-Identifier: Apache-2.0
#pragma once
// The remote loop's real-time set-up (docs/fri.md, network set-up): SCHED_FIFO for the calling thread and all
// memory locked (mlockall), each where the OS permits; what was refused is said, and the run goes on.
#include <string>

namespace hfpc::io {

struct RealtimeSetup {
  bool fifo = false;    ///< SCHED_FIFO granted
  bool locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) granted
  std::string message;  ///< one line: what was granted, what was refused and why
};

/// Asks for SCHED_FIFO at `priority` (1..99) and for locked memory. Never throws for a refusal.
RealtimeSetup enter_realtime(int priority);

/// Back to SCHED_OTHER and unlocked memory (after the loop, before writing the outputs).
void leave_realtime(const RealtimeSetup& setup) noexcept;

}  // namespace hfpc::io
