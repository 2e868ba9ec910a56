// SPDX-License-Identifier: Apache-2.0
#include "app/sweep_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace hfpc::app {

SweepProgress::SweepProgress(int total, bool enabled)
    : total_(total), enabled_(enabled && ::isatty(STDERR_FILENO) != 0) {}

void SweepProgress::update(int done, int failed) {
  if (!enabled_) return;
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
  const int width = 30;
  const int filled = total_ > 0 ? width * done / total_ : width;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  char text[160];
  if (done > 0) {
    const double left_s = elapsed_s / done * (total_ - done);
    std::snprintf(text, sizeof text, "\r[%s] %d / %d runs  %d failed  %.0f s left   ", bar.c_str(), done, total_,
                  failed, left_s);
  } else {
    std::snprintf(text, sizeof text, "\r[%s] %d / %d runs   ", bar.c_str(), done, total_);
  }
  std::fputs(text, stderr);
  std::fflush(stderr);
}

void SweepProgress::finish() {
  if (enabled_) std::fputs("\n", stderr);
}

pid_t spawn_run(const std::vector<std::string>& args, const std::filesystem::path& log_path) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw std::runtime_error("sweep: cannot start a run: " + std::string(std::strerror(error)));
  return pid;
}

}  // namespace hfpc::app
