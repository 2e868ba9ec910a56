// SPDX-License-Identifier: Apache-2.0
#pragma once
// An MP4 (H.264, yuv420p) from raw RGB frames piped into the ffmpeg command line (Debian package ffmpeg), an
// optional dependency: find_ffmpeg() says whether it is there before anything is rendered. The file appears
// atomically at finish(); a writer destroyed before that, or an encoder that fails, leaves nothing behind.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <sys/types.h>

namespace hfpc::io {

/// The first executable `name` on $PATH.
std::optional<std::filesystem::path> find_executable(const std::string& name);
/// find_executable("ffmpeg").
std::optional<std::filesystem::path> find_ffmpeg();

class VideoWriter {
 public:
  /// Starts ffmpeg writing width x height RGB frames at fps_numerator / fps_denominator frames per second to a
  /// hidden file beside `path`. Throws std::runtime_error when ffmpeg is missing or cannot be started, or the size
  /// is not even and positive.
  VideoWriter(std::filesystem::path path, int width, int height, int fps_numerator, int fps_denominator = 1);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// One frame, width * height * 3 bytes, top row first. Throws std::runtime_error when ffmpeg has gone.
  void write_frame(const std::uint8_t* rgb);
  /// Closes the pipe, waits for ffmpeg and renames the file into place. Throws std::runtime_error with ffmpeg's
  /// message when it failed.
  void finish();

  std::int64_t frames() const { return frames_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void abandon();
  std::filesystem::path path_;
  std::filesystem::path temp_path_;
  std::filesystem::path log_path_;
  int width_, height_;
  std::int64_t frames_ = 0;
  int pipe_fd_ = -1;
  pid_t pid_ = -1;
};

}  // namespace hfpc::io
