// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sweep's runs as child processes of this binary, and its progress over them. Internal to app.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace hfpc::app {

/// A small progress bar of its own: runs done out of N, failures, and the time left.
class SweepProgress {
 public:
  SweepProgress(int total, bool enabled);
  void update(int done, int failed);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool enabled_;
  Clock::time_point start_ = Clock::now();
};

/// Starts `hfpc ARGS...` (this binary) with stdout and stderr into log_path; its pid.
pid_t spawn_run(const std::vector<std::string>& args, const std::filesystem::path& log_path);

}  // namespace hfpc::app
