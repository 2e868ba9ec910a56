// SPDX-License-Identifier: Apache-2.0
#include "io/video_writer.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

namespace hfpc::io {

std::optional<std::filesystem::path> find_executable(const std::string& name) {
  const char* path_env = std::getenv("PATH");
  if (path_env == nullptr) return std::nullopt;
  std::stringstream dirs(path_env);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
  }
  return std::nullopt;
}

std::optional<std::filesystem::path> find_ffmpeg() { return find_executable("ffmpeg"); }

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

VideoWriter::VideoWriter(std::filesystem::path path, int width, int height, int fps_numerator, int fps_denominator)
    : path_(std::move(path)), width_(width), height_(height) {
  const std::string rate = std::to_string(fps_numerator) + "/" + std::to_string(fps_denominator);
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0 || fps_numerator <= 0 || fps_denominator <= 0)
    throw std::runtime_error("io::VideoWriter: " + std::to_string(width) + "x" + std::to_string(height) + " at " +
                             rate + " fps: the size must be even and positive (yuv420p), the rate positive");
  const std::optional<std::filesystem::path> ffmpeg = find_ffmpeg();
  if (!ffmpeg) throw std::runtime_error("io::VideoWriter: ffmpeg not found on PATH (Debian package ffmpeg)");
  const std::filesystem::path dir = path_.parent_path().empty() ? std::filesystem::path(".") : path_.parent_path();
  const std::string hidden_stem = std::string(".").append(path_.filename().string());
  temp_path_ = dir / (hidden_stem + ".tmp.mp4");
  log_path_ = dir / (hidden_stem + ".ffmpeg.log");
  // A write into a pipe whose reader died must fail with EPIPE, not kill the process.
  std::signal(SIGPIPE, SIG_IGN);
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("io::VideoWriter: pipe: ") + std::strerror(errno));
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::vector<std::string> args = {"ffmpeg",    "-nostdin",  "-hide_banner",
                                         "-loglevel", "error",     "-y",
                                         "-f",        "rawvideo",  "-pix_fmt",
                                         "rgb24",     "-s",        size,
                                         "-r",        rate,        "-i",
                                         "-",         "-c:v",      "libx264",
                                         "-preset",   "veryfast",  "-pix_fmt",
                                         "yuv420p",   "-movflags", "+faststart",
                                         "-f",        "mp4",       temp_path_.string()};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // posix_spawn rather than fork: safe in a multi-threaded process.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string ffmpeg_path = ffmpeg->string();
  const int spawn_error = ::posix_spawn(&pid_, ffmpeg_path.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawn_error != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw std::runtime_error("io::VideoWriter: cannot start " + ffmpeg_path + ": " + std::strerror(spawn_error));
  }
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  pipe_fd_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) abandon();
}

void VideoWriter::write_frame(const std::uint8_t* rgb) {
  if (pipe_fd_ < 0) throw std::runtime_error("io::VideoWriter: " + path_.string() + ": already finished");
  std::size_t left = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3;
  while (left > 0) {
    const ssize_t n = ::write(pipe_fd_, rgb, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      abandon();
      throw std::runtime_error("io::VideoWriter: " + path_.string() + ": ffmpeg stopped taking frames (" + why + ")");
    }
    rgb += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (pid_ <= 0) throw std::runtime_error("io::VideoWriter: " + path_.string() + ": already finished");
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  const bool waited = ::waitpid(pid_, &status, 0) == pid_;
  pid_ = -1;
  const std::string log = read_text(log_path_);
  std::error_code ec;
  std::filesystem::remove(log_path_, ec);
  if (!waited || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !std::filesystem::exists(temp_path_)) {
    std::filesystem::remove(temp_path_, ec);
    throw std::runtime_error("io::VideoWriter: " + path_.string() + ": ffmpeg failed" +
                             (log.empty() ? std::string() : ": " + log));
  }
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) {
    std::filesystem::remove(temp_path_, ec);
    throw std::runtime_error("io::VideoWriter: " + path_.string() + ": " + ec.message());
  }
}

void VideoWriter::abandon() {
  if (pipe_fd_ >= 0) ::close(pipe_fd_);
  pipe_fd_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  pid_ = -1;
  std::error_code ec;
  std::filesystem::remove(temp_path_, ec);
  std::filesystem::remove(log_path_, ec);
}

}  // namespace hfpc::io
