// SPDX-License-Identifier: Apache-2.0
// `hfpc fri-check` (the first-run checklist's steps 1-3, docs/fri.md) against `hfpc krc-sim` in a second process
// over loopback, one krc-sim serving the steps one after the other. Its plant has a hand 0.3 kg heavier than the
// KRC's load data, so that the arm falls when nothing but the KRC's gravity compensation holds it: in monitor mode
// the KRC's own joint impedance must hold it (krc-sim's MON hold), with zero torque in command mode it must drift,
// and the hold step's PD must hold it again. Each step ends back in MON.
//
// On a loaded machine a step can stop on the supervisor's timing checks (krc-sim late by a cycle or stalled for
// 20 ms): exit 1 with that reason, which the tests accept; the figures they judge are recorded either way.
// Bounded: krc-sim ends itself after --duration-s 40; each step runs 1.5 s.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "krc_sim_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace hfpc;

class FriCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hfpc_fri_check_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// One step against krc; its exit code, output and JSON summary.
  std::tuple<int, std::string, nlohmann::json> step(const test::KrcSimProcess& krc, const std::string& step,
                                                    const std::string& extra = "") {
    const fs::path json = dir_ / (step + ".json");
    const auto [code, text] =
        test::run_hfpc("fri-check scenarios/drag_ruler.yaml --robot " + krc.fri_url() + " --ft " + krc.ft_url() +
                           " --step " + step + " --duration-s 1.5 --quiet --out \"" + json.string() + "\"" + extra,
                       dir_ / (step + ".txt"));
    nlohmann::json j;
    if (fs::exists(json)) j = nlohmann::json::parse(test::read_text_file(json));
    return {code, text, j};
  }
  fs::path dir_;
};

bool timing_reason(const nlohmann::json& j) {
  const std::string reason = j.value("reason", "");
  return reason.find("watchdog") != std::string::npos || reason.find("stale joint") != std::string::npos;
}

TEST_F(FriCheck, MonitorHoldsTheArmZeroTorqueLetsItDriftAndTheHoldHoldsIt) {
  test::KrcSimProcess krc({"scenarios/drag_ruler.yaml", "--start-quality", "bad", "--answer-window", "0.9",
                           "--duration-s", "40", "--set", "world.plant.krc_payload_error_kg=0.3"},
                          dir_ / "krc.txt");
  ASSERT_TRUE(krc.started());

  auto [code, text, monitor] = step(krc, "monitor");
  ASSERT_FALSE(monitor.is_null()) << text;
  EXPECT_EQ(code, 0) << text;
  EXPECT_TRUE(monitor["pass"].get<bool>()) << text;
  EXPECT_EQ(monitor["command_mode_cycles"].get<int>(), 0);
  EXPECT_GT(monitor["cycles"].get<int>(), 200);
  EXPECT_GT(monitor["round_trip_us"]["median"].get<double>(), 0.0);
  EXPECT_EQ(monitor["q_start_rad"].size(), 7u);
  // The KRC's joint impedance (1000 Nm/rad) holds 0.3 kg of load-data error within a millirad or so.
  EXPECT_LT(monitor["max_deviation_rad"].get<double>(), 0.003) << text;

  std::tie(code, text, monitor) = step(krc, "zero-torque", " --max-drift-rad 0.5");
  const nlohmann::json& zero = monitor;
  ASSERT_FALSE(zero.is_null()) << text;
  EXPECT_TRUE(code == 0 || (code == 1 && timing_reason(zero))) << text;
  EXPECT_GT(zero["command_mode_cycles"].get<int>(), 0) << text;
  EXPECT_TRUE(zero["back_in_monitor"].get<bool>()) << text;
  // Nothing holds the extra 0.3 kg: the arm sags (0.4 rad in 1.5 s on this plant).
  EXPECT_GT(zero["max_deviation_rad"].get<double>(), 0.05) << text;

  std::tie(code, text, monitor) = step(krc, "hold", " --max-deviation-rad 0.05");
  const nlohmann::json& hold = monitor;
  ASSERT_FALSE(hold.is_null()) << text;
  EXPECT_TRUE(code == 0 || (code == 1 && timing_reason(hold))) << text;
  EXPECT_TRUE(hold["back_in_monitor"].get<bool>()) << text;
  EXPECT_LT(hold["max_deviation_rad"].get<double>(), 0.05) << text;
  ASSERT_TRUE(krc.stop());
  // krc-sim saw two switches to CMD and back, both on the remote's request, and no stop of its own.
  EXPECT_NE(krc.text().find("MON->CMD / CMD->MON / stops                 2 / 2 / 0"), std::string::npos) << krc.text();
}

TEST_F(FriCheck, BadInputIsExitCodeTwo) {
  auto [code, text] = test::run_hfpc("fri-check scenarios/drag_ruler.yaml --step monitor", dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("--robot"), std::string::npos) << text;
  std::tie(code, text) = test::run_hfpc(
      "fri-check scenarios/drag_ruler.yaml --robot fri://127.0.0.1:1 --ft netft://127.0.0.1 --step dance",
      dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  std::tie(code, text) = test::run_hfpc(
      "fri-check scenarios/drag_ruler.yaml --robot fri://127.0.0.1 --ft netft://127.0.0.1", dir_ / "out.txt");
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find("no port"), std::string::npos) << text;
}

}  // namespace
