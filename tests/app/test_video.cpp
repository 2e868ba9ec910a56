// SPDX-License-Identifier: Apache-2.0
// Watching a run (issue 15, item 6), end to end through the binary on a short press_button (the task cut by its
// time limit at 4 s, then its safe stop): with ffmpeg present, `--video` writes an MP4 that ffprobe decodes frame
// by frame, 1280x720 at 30 frames per simulated second; the run's summary.json is the same with and without it
// (but for the wall-clock figures); `hfpc replay` films the folder again, at 30 fps from a full log and one frame
// per row from a decimated one. Without ffmpeg, --video is bad input (exit 2) and nothing is written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/exit_codes.hpp"
#include "io/video_writer.hpp"
#include "support/text_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hfpc;

/// `[ENV] hfpc ARGS` with stdout and stderr into a file; returns the exit code.
int run_hfpc(const std::string& args, const fs::path& output, const std::string& env = "") {
  const std::string command =
      env + " \"" + std::string(HFPC_BINARY) + "\" " + args + " > \"" + output.string() + "\" 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What ffprobe finds in the first video stream, counting the frames by decoding every one.
struct Probe {
  int width = 0, height = 0;
  std::string rate;
  long frames = -1;
};

Probe probe(const fs::path& video) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=width,height,r_frame_rate,nb_read_frames -of csv=p=0 \"" +
      video.string() + "\"";
  Probe p;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return p;
  char line[256] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return p;
  std::stringstream fields(line);
  std::string width, height, rate, frames;
  std::getline(fields, width, ',');
  std::getline(fields, height, ',');
  std::getline(fields, rate, ',');
  std::getline(fields, frames);
  p = {std::stoi(width), std::stoi(height), rate, std::stol(frames)};
  return p;
}

/// The time column (the first) of a log.csv.
std::vector<double> logged_times(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<double> t;
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

/// summary.json without what depends on the wall clock (and so on the machine's load, video or not).
nlohmann::json simulated_summary(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(hfpc::test::read_text_file(file));
  for (const char* key : {"wall_time_s", "realtime_factor", "control_step_us"}) j.erase(key);
  return j;
}

const std::string kScenario = std::string(HFPC_SOURCE_DIR) + "/scenarios/press_button.yaml";
constexpr const char* kShortRun = "--no-figures --seed 5 --set calibration.poses=6 --set max_duration_s=4";

TEST(Video, WithoutFfmpegIsBadInputAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("hfpc_test_video_missing_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "empty_path");
  const std::string no_ffmpeg = "PATH=\"" + (dir / "empty_path").string() + "\"";
  const int code = run_hfpc("run \"" + kScenario + "\" " + kShortRun + " --out \"" + (dir / "out").string() +
                                "\" --video \"" + (dir / "run.mp4").string() + "\"",
                            dir / "output.txt", no_ffmpeg);
  const std::string output = hfpc::test::read_text_file(dir / "output.txt");
  EXPECT_EQ(code, app::kExitBadInput) << output;
  EXPECT_NE(output.find("hfpc: --video"), std::string::npos) << output;
  EXPECT_NE(output.find("ffmpeg"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "run.mp4"));
  // The same check in replay, and a name that is not .mp4.
  fs::create_directories(dir / "folder");
  std::ofstream(dir / "folder" / "scenario.resolved.yaml") << "name: x\n";
  std::ofstream(dir / "folder" / "log.csv") << "t_s\n0\n";
  EXPECT_EQ(run_hfpc("replay \"" + (dir / "folder").string() + "\" --video \"" + (dir / "r.mp4").string() + "\"",
                     dir / "output.txt", no_ffmpeg),
            app::kExitBadInput)
      << hfpc::test::read_text_file(dir / "output.txt");
  EXPECT_FALSE(fs::exists(dir / "r.mp4"));
  if (io::find_ffmpeg()) {
    EXPECT_EQ(run_hfpc("run \"" + kScenario + "\" --out \"" + (dir / "out").string() + "\" --video \"" +
                           (dir / "run.avi").string() + "\"",
                       dir / "output.txt"),
              app::kExitBadInput)
        << hfpc::test::read_text_file(dir / "output.txt");
    EXPECT_NE(hfpc::test::read_text_file(dir / "output.txt").find(".mp4"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  fs::remove_all(dir);
}

/// One short run without a video (each test is a process of its own under ctest: only what every test needs).
class VideoOfARun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!io::find_ffmpeg() || !io::find_executable("ffprobe")) return;
    dir_ = fs::temp_directory_path() / ("hfpc_test_video_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    plain_code_ = run_hfpc(run_args("plain"), dir_ / "plain.txt");
  }
  static void TearDownTestSuite() {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  void SetUp() override {
    if (dir_.empty()) GTEST_SKIP() << "ffmpeg or ffprobe not installed (Debian package ffmpeg): no video to test";
  }
  static std::string run_args(const std::string& out) {
    return "run \"" + kScenario + "\" " + kShortRun + " --out \"" + (dir_ / out).string() + "\"";
  }
  /// One frame at every k / 30 s up to the last record (log.csv --log full: a row per cycle).
  static long expected_frames(const fs::path& csv) {
    const std::vector<double> t = logged_times(csv);
    return t.empty() ? 0 : static_cast<long>(std::floor(t.back() * 30.0 + 1e-9)) + 1;
  }
  static inline fs::path dir_;
  static inline int plain_code_ = -1;
};

TEST_F(VideoOfARun, HasAFrameEveryThirtiethOfASimulatedSecondDecodesAndChangesNoResult) {
  const int filmed_code =
      run_hfpc(run_args("filmed") + " --video \"" + (dir_ / "filmed.mp4").string() + "\"", dir_ / "filmed.txt");
  ASSERT_EQ(filmed_code, app::kExitFailed)
      << hfpc::test::read_text_file(dir_ / "filmed.txt");  // the time limit's safe stop
  ASSERT_TRUE(fs::exists(dir_ / "filmed.mp4")) << hfpc::test::read_text_file(dir_ / "filmed.txt");
  const Probe p = probe(dir_ / "filmed.mp4");
  EXPECT_EQ(p.width, 1280);
  EXPECT_EQ(p.height, 720);
  EXPECT_EQ(p.rate, "30/1");
  const long expected = expected_frames(dir_ / "filmed" / "log.csv");
  EXPECT_GT(expected, 4 * 30);  // the 4 s of the task and the safe stop after it
  EXPECT_EQ(p.frames, expected);
  // No temporary of the encoder is left beside the video.
  for (const fs::directory_entry& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().filename().string().rfind(".filmed.mp4", 0), 0u) << e.path();
  // The same run without the video: the same summary but for the wall clock.
  ASSERT_EQ(plain_code_, filmed_code) << hfpc::test::read_text_file(dir_ / "plain.txt");
  const nlohmann::json plain = simulated_summary(dir_ / "plain" / "summary.json");
  const nlohmann::json filmed = simulated_summary(dir_ / "filmed" / "summary.json");
  EXPECT_FALSE(plain.empty());
  EXPECT_EQ(plain, filmed) << nlohmann::json::diff(plain, filmed).dump(1);
}

TEST_F(VideoOfARun, ReplayFilmsAFullLogAtThirtyFramesPerSecondAndADecimatedOneAtItsRowRate) {
  ASSERT_EQ(plain_code_, app::kExitFailed) << hfpc::test::read_text_file(dir_ / "plain.txt");
  const int code =
      run_hfpc("replay \"" + (dir_ / "plain").string() + "\" --video \"" + (dir_ / "replay.mp4").string() + "\"",
               dir_ / "replay.txt");
  ASSERT_EQ(code, app::kExitSuccess) << hfpc::test::read_text_file(dir_ / "replay.txt");
  const Probe full = probe(dir_ / "replay.mp4");
  EXPECT_EQ(full.width, 1280);
  EXPECT_EQ(full.height, 720);
  EXPECT_EQ(full.rate, "30/1");
  EXPECT_EQ(full.frames, expected_frames(dir_ / "plain" / "log.csv"));

  // The folder again with every 40th row of its log: one row per 120 ms, fewer than 30 a second.
  const fs::path sparse = dir_ / "sparse";
  fs::create_directories(sparse);
  fs::copy_file(dir_ / "plain" / "scenario.resolved.yaml", sparse / "scenario.resolved.yaml");
  std::ifstream in(dir_ / "plain" / "log.csv");
  std::ofstream out(sparse / "log.csv");
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  long rows = 0;
  for (long k = 0; std::getline(in, line); ++k)
    if (k % 40 == 0) {
      out << line << "\n";
      ++rows;
    }
  out.close();
  const int sparse_code = run_hfpc(
      "replay \"" + sparse.string() + "\" --video \"" + (dir_ / "sparse.mp4").string() + "\"", dir_ / "sparse.txt");
  const std::string output = hfpc::test::read_text_file(dir_ / "sparse.txt");
  ASSERT_EQ(sparse_code, app::kExitSuccess) << output;
  EXPECT_NE(output.find("one row every 40 cycles"), std::string::npos) << output;
  EXPECT_NE(output.find("one frame per row"), std::string::npos) << output;
  const Probe p = probe(dir_ / "sparse.mp4");
  EXPECT_EQ(p.frames, rows);
  EXPECT_EQ(p.rate, "25/3");  // 1 / 120 ms
}

}  // namespace
