// SPDX-License-Identifier: Apache-2.0
#pragma once
// The video of a run (`hfpc run --video`, `hfpc replay --video`, issue 15): 1280x720 frames of the simulated world
// from a camera that follows the palm, the contact forces as arrows (MuJoCo's, the true ones) and the pressing
// force against its set point in an overlay, piped into the ffmpeg command line (io::VideoWriter). Frames are
// taken on the simulated clock (30 per simulated second), so rendering never changes what the loop computes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "app/scenario_cycle.hpp"
#include "io/video_writer.hpp"
#include "sim/offscreen_renderer.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::app {

inline constexpr int kVideoWidth_px = 1280;
inline constexpr int kVideoHeight_px = 720;
inline constexpr int kVideoFps = 30;

/// Bad input for a video option, before anything is written (io::ConfigError naming the option: exit 2): ffmpeg
/// not on PATH, a name that does not end in .mp4, a folder that does not exist.
void check_video_option(const std::filesystem::path& path, std::string_view option = "--video");

/// What a frame's overlay says besides the scene; force_true_N NaN leaves the true force out.
struct VideoFrameText {
  double t_s = 0.0;
  std::string_view phase;
  double force_ref_N = 0.0;
  double force_meas_N = 0.0;
  double force_true_N = 0.0;
};

/// Frames of a video whose records end at t_last_s, one for each k with k * period_s <= t_last_s.
std::int64_t video_frame_count(double t_last_s, double period_s);

class RunVideo {
 public:
  /// Starts ffmpeg and the offscreen renderer of robot's world (std::runtime_error when either cannot start).
  /// period_s: simulated time between frames (1/30 s; a decimated log's row period when longer); the file plays
  /// at 1/period_s frames per second, real time.
  RunVideo(const sim::SimulatedRobot& robot, std::filesystem::path path, std::string title,
           double period_s = 1.0 / kVideoFps);
  /// Frame k is due at the first record at or after k * period_s.
  bool frame_due(double t_s) const;
  /// Renders the world's present state as the next frame.
  void add_frame(const VideoFrameText& text);
  /// Closes the file (std::runtime_error with ffmpeg's message when it failed).
  void finish();
  std::int64_t frames() const { return writer_.frames(); }
  double period_s() const { return period_s_; }
  const std::filesystem::path& path() const { return writer_.path(); }
  /// Why filming stopped (film_cycles), empty while it goes on.
  const std::string& error() const { return error_; }
  void fail(std::string why) { error_ = std::move(why); }

 private:
  const sim::SimulatedRobot& robot_;
  sim::OffscreenRenderer renderer_;
  io::VideoWriter writer_;
  sim::RgbImage image_;
  std::string title_;
  double period_s_;
  std::string error_;
};

/// Films the cycles of `cycle` (ScenarioCycle::on_record): a frame whenever one is due on the simulated clock. A
/// frame that cannot be made stops the filming, not the run (RunVideo::error()).
void film_cycles(ScenarioCycle& cycle, RunVideo& video);

/// Closes the video and says what it holds, or why it was not written, unless quiet; the run's exit code does
/// not depend on it.
void finish_run_video(RunVideo& video, bool quiet);

}  // namespace hfpc::app
