// SPDX-License-Identifier: Apache-2.0
#pragma once
// For the end-to-end tests against `hfpc krc-sim`: hfpc as a child process, krc-sim in a second process that
// stops by itself (--duration-s) or on SIGINT, and free loopback ports.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "io/udp_socket.hpp"

namespace hfpc::test {

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Runs hfpc with args, its output into the file out; returns the exit code and the output.
inline std::pair<int, std::string> run_hfpc(const std::string& args, const std::filesystem::path& out) {
  const int status =
      std::system((std::string("\"") + HFPC_BINARY + "\" " + args + " > \"" + out.string() + "\" 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text_file(out)};
}

inline std::uint16_t free_udp_port() {
  io::UdpSocket probe("127.0.0.1", 0);  // closed again right away
  return probe.local_port();
}

/// `hfpc krc-sim SCENARIO` in a second process, its output into a file.
class KrcSimProcess {
 public:
  /// args after "krc-sim"; --fri-port and --ft-port are added (free ports, fri_port() and ft_port()).
  KrcSimProcess(std::vector<std::string> args, std::filesystem::path out)
      : fri_port_(free_udp_port()), ft_port_(free_udp_port()), out_(std::move(out)) {
    std::vector<std::string> all = {
        HFPC_BINARY, "krc-sim", "--fri-port", std::to_string(fri_port_), "--ft-port", std::to_string(ft_port_)};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    started_ = posix_spawn(&pid_, HFPC_BINARY, &actions, nullptr, argv.data(), environ) == 0;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~KrcSimProcess() {
    if (started_ && !stopped_) stop();
  }
  KrcSimProcess(const KrcSimProcess&) = delete;
  KrcSimProcess& operator=(const KrcSimProcess&) = delete;

  bool started() const { return started_; }
  std::uint16_t fri_port() const { return fri_port_; }
  std::uint16_t ft_port() const { return ft_port_; }
  std::string fri_url() const { return "fri://127.0.0.1:" + std::to_string(fri_port_); }
  std::string ft_url() const { return "netft://127.0.0.1:" + std::to_string(ft_port_); }

  /// SIGINT, then up to 10 s for it to end (SIGKILL after). True when it ended by itself; its output in text().
  bool stop() {
    using Clock = std::chrono::steady_clock;
    stopped_ = true;
    kill(pid_, SIGINT);
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    pid_t done = 0;
    while ((done = waitpid(pid_, &status, WNOHANG)) == 0 && Clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (done == 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    text_ = read_text_file(out_);
    return done == pid_;
  }
  const std::string& text() const { return text_; }

 private:
  std::uint16_t fri_port_, ft_port_;
  std::filesystem::path out_;
  pid_t pid_ = 0;
  bool started_ = false, stopped_ = false;
  std::string text_;
};

}  // namespace hfpc::test
