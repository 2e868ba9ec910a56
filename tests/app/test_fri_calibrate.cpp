// SPDX-License-Identifier: Apache-2.0
// `hfpc calibrate SCENARIO --robot fri://... --ft netft://...` end to end: a short calibration tour (4 poses, 5
// samples each) against `hfpc krc-sim` in a second process over loopback, compared with the in-process
// `hfpc calibrate SCENARIO` on the same seed and plant.
//
// Why they can agree closely: krc-sim steps the same sim::SimulatedRobot (--plant-delay-cycles 1 = the scenario's
// command_delay_cycles, lost datagrams 0 in both) and holds its world still until the first CMD cycle
// (--hold-until-command), so the bias and the first command meet the state the in-process run starts from. What
// differs is the wire (q, tau and the time stamp as float32, the wrench in counts of 1 uN) and, as measured, which
// noise draws the poses average: see the tolerances below.
// Only an attempt in which the machine kept the 3 ms cycle compares (the supervisor's watchdog or stale-joint stop
// is a different plant input); up to 3 attempts, then the test is skipped, saying so.
//
// Bounded: krc-sim ends itself after --duration-s 40 (and on SIGINT once the remote is done); the remote ends with
// its tour, or within 0.2 s of krc-sim going away (the FRI link timeout). About 10 s of wall time per attempt.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/calibration_file.hpp"
#include "krc_sim_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hfpc;

const std::vector<std::string> kShortTour = {"calibration.poses=4", "calibration.samples_per_pose=5"};

std::string sets() {
  std::string s;
  for (const std::string& kv : kShortTour) s += " --set " + kv;
  return s;
}

class FriCalibrate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hfpc_fri_calibrate_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> krc_args() const {
    std::vector<std::string> args = {
        "scenarios/drag_ruler.yaml", "--plant-delay-cycles", "1", "--start-quality", "bad", "--answer-window", "0.9",
        "--hold-until-command",      "--duration-s",         "40"};
    for (const std::string& kv : kShortTour) {
      args.push_back("--set");
      args.push_back(kv);
    }
    return args;
  }
  fs::path dir_;
};

bool timing_stop(const std::string& text) {
  return text.find("watchdog") != std::string::npos || text.find("stale joint") != std::string::npos ||
         text.find("no longer takes the commanded torque") != std::string::npos;
}

TEST_F(FriCalibrate, TourOverLoopbackIdentifiesThePayloadOfTheInProcessRun) {
  auto [code, text] = test::run_hfpc(
      "calibrate scenarios/drag_ruler.yaml" + sets() + " --quiet --out \"" + (dir_ / "inproc").string() + "\"",
      dir_ / "inproc.txt");
  ASSERT_EQ(code, 0) << text;
  const io::CalibrationRecord a = io::read_calibration_yaml(dir_ / "inproc" / "calibration.yaml");

  constexpr int kAttempts = 3;
  std::string timing_faults, krc_text;
  fs::path remote;
  for (int attempt = 1; attempt <= kAttempts && remote.empty(); ++attempt) {
    const fs::path out = dir_ / ("remote" + std::to_string(attempt));
    test::KrcSimProcess krc(krc_args(), dir_ / ("krc" + std::to_string(attempt) + ".txt"));
    ASSERT_TRUE(krc.started());
    std::tie(code, text) = test::run_hfpc("calibrate scenarios/drag_ruler.yaml" + sets() + " --robot " + krc.fri_url() +
                                              " --ft " + krc.ft_url() + " --out \"" + out.string() + "\"",
                                          out.string() + ".txt");
    ASSERT_TRUE(krc.stop()) << krc.text();
    if (code == 0) {
      remote = out;
      krc_text = krc.text();
      break;
    }
    ASSERT_EQ(code, 1) << text << krc.text();
    ASSERT_TRUE(timing_stop(text)) << text << krc.text();
    // A stopped run writes nothing.
    EXPECT_FALSE(fs::exists(out / "calibration.yaml")) << text;
    timing_faults += "attempt " + std::to_string(attempt) + ": " + text.substr(text.rfind("hfpc: ")) + "\n";
  }
  if (remote.empty())
    GTEST_SKIP() << "this machine could not keep the 3 ms cycle in " << kAttempts << " attempts:\n" << timing_faults;
  if (!timing_faults.empty()) std::cout << timing_faults;

  // The KRC went MON -> CMD on the remote's request and back to MON at the end, without a stop of its own.
  EXPECT_NE(krc_text.find("MON -> CMD (the remote's request)"), std::string::npos) << krc_text;
  EXPECT_NE(krc_text.find("CMD -> MON (the remote's request)"), std::string::npos) << krc_text;
  EXPECT_EQ(krc_text.find("STOP"), std::string::npos) << krc_text;
  EXPECT_NE(text.find("KRC back in monitor mode: yes"), std::string::npos) << text;

  const io::CalibrationRecord b = io::read_calibration_yaml(remote / "calibration.yaml");
  EXPECT_NE(b.source.find("FRI"), std::string::npos) << b.source;
  EXPECT_EQ(a.poses, b.poses);
  // Tolerances: the two runs do not average the same noise draws (measured on this machine: their mass, CoM and
  // force offsets differ by 0.2-1.1 of the in-process run's own one-sigma uncertainty, about 1 g, 0.02-0.14 mm and
  // 9 mN from 4 x 5 samples of the 0.02-0.05 N sensor noise), so they are compared as two independent
  // identifications of one payload: |a - b| <= 3 sqrt(2) sigma. A transport error (a wrong scale, axis or sign, a
  // stale record) moves them by far more: the payload's 7 N weight on the wrong axis, 1e6 counts read as 1e9.
  const double k = 3.0 * std::sqrt(2.0);
  EXPECT_NEAR(a.mass_kg, b.mass_kg, k * a.mass_std_kg);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.com_m[i], b.com_m[i], k * a.com_std_m[i]) << i;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.force_offset_N[i], b.force_offset_N[i], k * a.force_offset_std_N[i]) << i;
  std::cout << "in-process vs FRI: mass " << a.mass_kg << " / " << b.mass_kg << " kg (diff "
            << std::abs(a.mass_kg - b.mass_kg) * 1e3 << " g, sigma " << a.mass_std_kg * 1e3 << " g); CoM z "
            << a.com_m.z() << " / " << b.com_m.z() << " m (diff " << std::abs(a.com_m.z() - b.com_m.z()) * 1e6
            << " um, sigma " << a.com_std_m.z() * 1e6 << " um); |dCoM| " << (a.com_m - b.com_m).norm() * 1e6 << " um\n";
}

TEST_F(FriCalibrate, FailedRunLeavesNoCalibrationFileAndBadInputIsExitTwo) {
  // An earlier calibration in the output directory is gone before the run starts: a run that fails (here: no KRC
  // answers on the port) leaves neither it nor a half-written one.
  fs::create_directories(dir_ / "out");
  {
    std::ofstream((dir_ / "out" / "calibration.yaml").string()) << "mass_kg: 1.0\n";
    std::ofstream((dir_ / "out" / "calibration.json").string()) << "{}\n";
  }
  const std::string port = std::to_string(test::free_udp_port());
  auto [code, text] = test::run_hfpc("calibrate scenarios/drag_ruler.yaml --robot fri://127.0.0.1:" + port +
                                         " --ft netft://127.0.0.1:" + std::to_string(test::free_udp_port()) +
                                         " --quiet --out \"" + (dir_ / "out").string() + "\"",
                                     dir_ / "out.txt");
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("no FRI measurement datagram arrived"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "calibration.yaml"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "calibration.json"));

  std::tie(code, text) = test::run_hfpc("calibrate --robot fri://127.0.0.1:" + port, dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("needs a scenario file"), std::string::npos) << text;
  std::tie(code, text) =
      test::run_hfpc("calibrate scenarios/drag_ruler.yaml --robot fri://127.0.0.1:" + port, dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("needs --ft"), std::string::npos) << text;
  std::tie(code, text) = test::run_hfpc("calibrate scenarios/drag_ruler.yaml --pose-count 4", dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--set calibration.poses"), std::string::npos) << text;
  std::tie(code, text) = test::run_hfpc("calibrate --ft netft://127.0.0.1", dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("needs --robot"), std::string::npos) << text;
}

}  // namespace
