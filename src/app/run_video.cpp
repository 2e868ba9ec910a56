// SPDX-License-Identifier: Apache-2.0
#include "app/run_video.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "io/config.hpp"
#include "sim/logged_state.hpp"

namespace hfpc::app {

void check_video_option(const std::filesystem::path& path, std::string_view option) {
  const std::string named = std::string(option) + " " + path.string();
  if (!io::find_ffmpeg())
    throw io::ConfigError(named +
                          ": the video needs the ffmpeg command line, not found on PATH (Debian: apt-get install "
                          "ffmpeg)");
  if (path.extension() != ".mp4") throw io::ConfigError(named + ": the file name must end in .mp4");
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (!std::filesystem::is_directory(dir))
    throw io::ConfigError(named + ": the folder " + dir.string() + " does not exist");
}

std::int64_t video_frame_count(double t_last_s, double period_s) {
  if (!(t_last_s >= 0.0)) return 0;
  return static_cast<std::int64_t>(std::floor(t_last_s / period_s + 1e-9)) + 1;
}

namespace {

/// The frame rate of period_s as a fraction ffmpeg takes: 30/1 for the nominal period, else microseconds.
std::pair<int, int> frame_rate(double period_s) {
  if (std::abs(period_s * kVideoFps - 1.0) < 1e-9) return {kVideoFps, 1};
  return {1'000'000, static_cast<int>(std::lround(period_s * 1e6))};
}

std::string newton(double value_N) {
  if (!std::isfinite(value_N)) return "-";  // e.g. no set point before the contact
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f N", value_N);
  return text;
}

}  // namespace

RunVideo::RunVideo(const sim::SimulatedRobot& robot, std::filesystem::path path, std::string title, double period_s)
    : robot_(robot),
      renderer_(robot.mj_model(), kVideoWidth_px, kVideoHeight_px),
      writer_(std::move(path), kVideoWidth_px, kVideoHeight_px, frame_rate(period_s).first,
              frame_rate(period_s).second),
      title_(std::move(title)),
      period_s_(period_s) {}

bool RunVideo::frame_due(double t_s) const { return t_s + 1e-9 >= static_cast<double>(writer_.frames()) * period_s_; }

void RunVideo::add_frame(const VideoFrameText& text) {
  // The camera follows the palm from the side the overview camera looks from (-y of the base), a little above.
  const Vector3 palm = sim::palm_position_world_m(robot_);
  const sim::LookAtCamera camera{{palm.x(), palm.y(), palm.z()}, 0.75, 35.0, -28.0};
  std::ostringstream titles, values;
  values.setf(std::ios::fixed);
  values.precision(2);
  titles << "time\nphase\nforce set point\nmeasured (F/T)";
  values << text.t_s << " s\n" << text.phase << "\n" << newton(text.force_ref_N) << "\n" << newton(text.force_meas_N);
  if (std::isfinite(text.force_true_N)) {
    titles << "\ntrue contact force";
    values << "\n" << newton(text.force_true_N);
  }
  sim::RenderOptions options;
  options.contact_forces = true;
  options.overlays = {{sim::OverlayText::Corner::top_left, titles.str(), values.str()},
                      {sim::OverlayText::Corner::top_right, title_, ""},
                      {sim::OverlayText::Corner::bottom_left, "arrows: contact forces (simulated)", ""}};
  renderer_.render(robot_.mj_data(), camera, options, image_);
  writer_.write_frame(image_.rgb.data());
}

void RunVideo::finish() { writer_.finish(); }

void film_cycles(ScenarioCycle& cycle, RunVideo& video) {
  cycle.on_record([&video](const CycleRecord& r) {
    if (!video.error().empty() || !video.frame_due(r.t_s)) return;
    try {
      video.add_frame({r.t_s, task::to_string(r.phase), r.force_ref_N, r.force_meas_N, r.force_true_N});
    } catch (const std::exception& e) {
      video.fail(e.what());
    }
  });
}

void finish_run_video(RunVideo& video, bool quiet) {
  std::string error = video.error();
  if (error.empty()) {
    try {
      video.finish();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (quiet) return;
  if (!error.empty())
    std::cerr << "hfpc: " << video.path().string() << " not written: " << error << "\n";
  else
    std::cerr << "hfpc: " << video.path().string() << ": " << video.frames() << " frames, " << kVideoWidth_px << "x"
              << kVideoHeight_px << ", " << 1.0 / video.period_s() << " per simulated second\n";
}

}  // namespace hfpc::app
