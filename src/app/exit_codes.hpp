// SPDX-License-Identifier: Apache-2.0
#pragma once
// The exit codes of every hfpc command (README, "Exit codes"): one contract, tested per case in
// tests/app/test_exit_codes.cpp.
#include <atomic>
#include <stdexcept>

namespace hfpc::app {

enum ExitCode : int {
  kExitSuccess = 0,       ///< the task (or command) succeeded
  kExitFailed = 1,        ///< the task ran and failed its success criteria, or stopped safely, or a run failed
  kExitBadInput = 2,      ///< bad input of any kind (command line included); nothing written
  kExitInterrupted = 130  ///< SIGINT (128 + 2), after a safe stop with the log kept
};

/// Set by hfpc's SIGINT handler: a running task stops safely and writes its outputs; a calibration tour ends.
extern std::atomic<bool> g_interrupt_requested;

/// Thrown where an interrupt ends a job that has nothing to stop safely (e.g. the calibration tour before a task:
/// the hand hangs free); the command then exits kExitInterrupted.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hfpc::app
