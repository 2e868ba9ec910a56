// SPDX-License-Identifier: Apache-2.0
// A run's success (app/run_success.hpp) and the --log modes: each criterion against hand-made summaries, so that
// every way to fail is seen failing, and the log mode's text round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "app/run_log.hpp"
#include "app/run_success.hpp"
#include "io/config.hpp"

namespace hfpc::app {
namespace {

SegmentSummary segment(double setpoint_N, double error_min_N, double error_max_N, double error_rms_N) {
  SegmentSummary s;
  s.setpoint_N = setpoint_N;
  s.error_min_N = error_min_N;
  s.error_max_N = error_max_N;
  s.error_rms_N = error_rms_N;
  return s;
}

SuccessCriteria press_criteria() {
  SuccessCriteria c;
  c.force_error_max_N = 0.3;
  c.force_error_rms_max_N = 0.12;
  c.button_travel_min_m = 0.001;
  return c;
}

RunSummary pressed() {
  RunSummary s;
  s.force.segments = {segment(2.5, -0.05, 0.04, 0.02), segment(1.5, -0.29, 0.1, 0.06)};
  s.object.button_travel_max_m = 0.004;
  return s;
}

const CriterionSummary* find(const SuccessVerdict& v, const std::string& name) {
  for (const CriterionSummary& c : v.criteria)
    if (c.name == name) return &c;
  return nullptr;
}

TEST(RunSuccess, EveryCriterionMetIsASuccess) {
  const SuccessVerdict v = judge_success(press_criteria(), pressed(), true);
  EXPECT_TRUE(v.success());
  // Completion, the window count, two criteria per segment, the travel.
  EXPECT_EQ(v.criteria.size(), 2u + 4u + 1u);
  const CriterionSummary* second = find(v, "force segment 2 (1.5 N): max |error| [N]");
  ASSERT_NE(second, nullptr);
  EXPECT_DOUBLE_EQ(second->value, 0.29);  // max(|-0.29|, |0.1|)
  EXPECT_DOUBLE_EQ(second->limit, 0.3);
  EXPECT_EQ(second->relation, "<=");
}

TEST(RunSuccess, OneSegmentOffItsSetPointFailsTheRun) {
  RunSummary s = pressed();
  s.force.segments[1].error_max_N = 0.31;  // the position baseline's way to fail: the travel is still fine
  const SuccessVerdict v = judge_success(press_criteria(), s, true);
  EXPECT_FALSE(v.success());
  EXPECT_FALSE(find(v, "force segment 2 (1.5 N): max |error| [N]")->met);
  EXPECT_TRUE(find(v, "button travel [m]")->met);
  s = pressed();
  s.force.segments[0].error_rms_N = 0.13;
  EXPECT_FALSE(judge_success(press_criteria(), s, true).success());
  s = pressed();
  s.force.segments[0].error_min_N = std::nan("");  // a figure that could not be computed never passes
  EXPECT_FALSE(judge_success(press_criteria(), s, true).success());
}

TEST(RunSuccess, ASafeStopNoWindowOrAShortObjectFails) {
  EXPECT_FALSE(judge_success(press_criteria(), pressed(), false).success());
  RunSummary aborted = pressed();
  aborted.aborted = true;
  EXPECT_FALSE(judge_success(press_criteria(), aborted, true).success());
  RunSummary no_window = pressed();
  no_window.force.segments.clear();
  const SuccessVerdict v = judge_success(press_criteria(), no_window, true);
  EXPECT_FALSE(v.success());
  EXPECT_FALSE(find(v, "force windows")->met);
  RunSummary short_travel = pressed();
  short_travel.object.button_travel_max_m = 0.0005;
  EXPECT_FALSE(judge_success(press_criteria(), short_travel, true).success());
}

TEST(RunSuccess, ADragIsJudgedOnItsWindowAndTheObject) {
  SuccessCriteria c;
  c.force_error_max_N = 0.6;
  c.force_error_rms_max_N = 0.15;
  c.overhang_min_m = 0.05;
  RunSummary s;
  s.force.segments = {segment(3.0, -0.2, 0.14, 0.06)};
  s.object.overhang_m = 0.06;
  SuccessVerdict v = judge_success(c, s, true);
  EXPECT_TRUE(v.success());
  EXPECT_NE(find(v, "force window (3 N): max |error| [N]"), nullptr);
  s.object.overhang_m.reset();  // no ruler: the overhang is unknown, never met
  EXPECT_FALSE(judge_success(c, s, true).success());
  s.object.overhang_m = 0.06;
  s.force.segments[0].error_min_N = -4.0;  // the position baseline on a drag
  EXPECT_FALSE(judge_success(c, s, true).success());
}

TEST(RunLogMode, ParsesAndPrintsTheThreeModes) {
  EXPECT_EQ(parse_run_log_mode("full").every_n_cycles, 1);
  EXPECT_EQ(parse_run_log_mode("none").every_n_cycles, 0);
  EXPECT_FALSE(parse_run_log_mode("none").enabled());
  EXPECT_EQ(parse_run_log_mode("decimate:10").every_n_cycles, 10);
  for (const char* text : {"full", "none", "decimate:10", "decimate:2"})
    EXPECT_EQ(parse_run_log_mode(text).text(), text);
  EXPECT_EQ(parse_run_log_mode("decimate:1").text(), "full");
  for (const char* bad : {"", "decimate:", "decimate:0", "decimate:-3", "decimate:2x", "decimate:1000001", "all"})
    EXPECT_THROW(parse_run_log_mode(bad), io::ConfigError) << bad;
}

}  // namespace
}  // namespace hfpc::app
