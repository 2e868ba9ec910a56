// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc replay RUN_DIR --video FILE.mp4`: a finished run re-rendered from its folder (issue 15): the world of its
// scenario.resolved.yaml put, frame by frame, into the state log.csv recorded (joint positions, the object's
// pose, the button and the pad; sim::show_logged_state), filmed as `hfpc run --video` films a run.
#include <filesystem>

namespace CLI {
class App;
}

namespace hfpc::app {

struct ReplayOptions {
  std::filesystem::path run_dir;
  std::filesystem::path video;
  bool quiet = false;
};

CLI::App* add_replay_command(CLI::App& app, ReplayOptions& options);

/// 0 when the video was written; bad input (no such run folder, no log, a log without joint positions, ffmpeg
/// missing) throws io::ConfigError before anything is written (exit 2).
int run_replay(const ReplayOptions& options);

}  // namespace hfpc::app
