// SPDX-License-Identifier: Apache-2.0
// `hfpc view` (issue 15, item 6) through the binary: under Xvfb (xvfb-run, Debian xvfb) a short press_button runs
// live in the window, which saves a screenshot of the size it was opened at and writes the run folder; without a
// display the command is bad input (exit 2) and writes nothing. Skipped, saying why, where the binary was built
// without GLFW or xvfb-run is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/exit_codes.hpp"
#include "io/video_writer.hpp"
#include "support/text_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hfpc;

int run_shell(const std::string& command, const fs::path& output) {
  const int status = std::system((command + " > \"" + output.string() + "\" 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Width and height from a PNG's IHDR chunk (big-endian at bytes 16 and 20).
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  const auto word = [&](int at) {
    return (std::uint32_t(header[at]) << 24) | (std::uint32_t(header[at + 1]) << 16) |
           (std::uint32_t(header[at + 2]) << 8) | std::uint32_t(header[at + 3]);
  };
  if (std::string(reinterpret_cast<char*>(header) + 1, 3) != "PNG") return {0, 0};
  return {word(16), word(20)};
}

class View : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hfpc_test_view_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    if (run_shell("\"" + std::string(HFPC_BINARY) + "\" view --help", dir_ / "help.txt") != 0)
      GTEST_SKIP() << "hfpc was built without `hfpc view` (GLFW not found: Debian libglfw3-dev)";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string view_args(const std::string& out) const {
    return "\"" + std::string(HFPC_BINARY) + "\" view \"" + std::string(HFPC_SOURCE_DIR) +
           "/scenarios/press_button.yaml\" --set calibration.poses=6 --set max_duration_s=2 --out \"" +
           (dir_ / out).string() + "\"";
  }
  fs::path dir_;
};

TEST_F(View, RunsLiveUnderXvfbAndSavesAScreenshot) {
  if (!io::find_executable("xvfb-run")) GTEST_SKIP() << "xvfb-run not installed (Debian xvfb): no display to test";
  const fs::path shot = dir_ / "shot.png";
  const fs::path view_exit_code = dir_ / "view_exit_code.txt";
  // hfpc's own exit code, written inside the display: xvfb-run's may be its cleanup's (under load it has exited 5,
  // "problem while cleaning up temporary directory", after hfpc had finished normally).
  const int xvfb_run_code =
      run_shell("xvfb-run -a -s \"-screen 0 1280x800x24\" sh -c '" + view_args("out") + " --screenshot \"" +
                    shot.string() + "\" --screenshot-at-s 1.5; echo $? > \"" + view_exit_code.string() + "\"'",
                dir_ / "output.txt");
  const std::string output = hfpc::test::read_text_file(dir_ / "output.txt");
  ASSERT_TRUE(fs::exists(view_exit_code)) << "xvfb-run exited " << xvfb_run_code << " before hfpc view ended\n"
                                          << output;
  const int code = std::stoi(hfpc::test::read_text_file(view_exit_code));
  EXPECT_EQ(code, app::kExitFailed) << output;  // the 2 s time limit's safe stop
  ASSERT_TRUE(fs::exists(shot)) << output;
  const auto [width, height] = png_size(shot);
  EXPECT_EQ(width, 1280u);
  EXPECT_EQ(height, 720u);
  EXPECT_GT(fs::file_size(shot), 20000u);  // a scene, not a blank window
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary.json")) << output;
}

TEST_F(View, WithoutADisplayIsBadInputAndWritesNothing) {
  const int code = run_shell("env -u DISPLAY -u WAYLAND_DISPLAY " + view_args("out"), dir_ / "output.txt");
  const std::string output = hfpc::test::read_text_file(dir_ / "output.txt");
  EXPECT_EQ(code, app::kExitBadInput) << output;
  EXPECT_NE(output.find("no display"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace
