// SPDX-License-Identifier: Apache-2.0
// RunSummary <-> summary.json: a full summary survives the round trip exactly, the layout is summary.json's, a
// summary of an earlier version (fields missing) reads with the gaps named, and the one unsafe verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "app/run_summary.hpp"

namespace hfpc::app {
namespace {

RunSummary example() {
  RunSummary s;
  s.hfpc = {{"version", "0.1.0"}, {"git", "v0.1.0-3-gabc"}};
  s.scenario = "drag_ruler";
  s.controller = "hybrid";
  s.success = true;
  s.sim_time_s = 41.25;
  s.wall_time_s = 12.5;
  s.realtime_factor = 3.3;
  s.calibration_sim_time_s = 22.125;
  s.force.window_s = {10.5, 15.5};
  s.force.error_min_N = -0.2;
  s.force.error_max_N = 0.14;
  s.force.error_rms_N = 0.058;
  s.force.true_error_min_N = -0.21;
  s.force.true_error_max_N = 0.26;
  s.force.true_error_rms_N = 0.07;
  s.force.peak_N = 3.4;
  s.force.contact_peak_N = 3.2;
  SegmentSummary seg;
  seg.setpoint_N = 3.0;
  seg.window_s = {10.5, 15.5};
  seg.error_min_N = -0.1;
  seg.true_error_rms_N = std::numeric_limits<double>::quiet_NaN();  // written as null
  s.force.segments = {seg};
  s.tracking = {0.08, 0.3, 1.5};
  s.object = {0.15, 0.078, 0.0};
  s.control_step_us = {40.0, 80.0, 400.0};
  s.calibration = {0.48, {0.001, -0.002, 0.05}, 0.01};
  s.safety.safety_limit_N = 9.0;
  s.safety.max_true_force_N = 3.4;
  s.safety.max_abs_torque_ratio = 0.4;
  s.safety.rejected_ft_samples = 3;
  s.safety.min_link_clearance_m = 0.04;
  s.safety.closest_link = "link_5";
  s.safety.link_contacts = 0;
  s.safety.link_clearance_range_m = 0.1;
  s.safety.min_link_clearance_by_link_m = {{"link_4", 0.05}, {"link_5", 0.04}};
  s.safety.min_supervisor_link_clearance_m = 0.03;
  s.plant = {{"profile", "realistic"}};
  s.seed = 7;
  s.table_height_offset_m = 0.001;
  s.phases = {{10.5, "approach", "contact", "touched"}};
  return s;
}

TEST(RunSummary, RoundTripsThroughJsonAndKeepsTheLayout) {
  const nlohmann::json j = to_json(example());
  for (const char* key : {"hfpc",
                          "scenario",
                          "controller",
                          "success",
                          "aborted",
                          "abort_reason",
                          "sim_time_s",
                          "wall_time_s",
                          "realtime_factor",
                          "calibration_sim_time_s",
                          "force",
                          "tracking",
                          "object",
                          "grasp",
                          "control_step_us",
                          "calibration",
                          "safety",
                          "plant",
                          "seed",
                          "table_height_offset_m",
                          "phases"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), 21u);
  EXPECT_TRUE(j["abort_reason"].is_null());
  EXPECT_TRUE(j["grasp"].is_null());  // no grasp in this run
  EXPECT_TRUE(j["force"]["segments"][0]["true_error_rms_N"].is_null());
  EXPECT_EQ(j["safety"].size(), 15u);
  EXPECT_TRUE(j["safety"]["supervisor_fault"].is_null());
  EXPECT_TRUE(j["seed"].is_number_unsigned());
  const RunSummary back = run_summary_from_json(j);
  EXPECT_TRUE(back.missing.empty()) << *back.missing.begin();
  EXPECT_EQ(to_json(back), j);
  EXPECT_EQ(back.safety.closest_link, "link_5");
  EXPECT_DOUBLE_EQ(*back.object.overhang_m, 0.078);
  EXPECT_TRUE(std::isnan(back.force.segments.at(0).true_error_rms_N));
}

TEST(RunSummary, GraspRoundTripsWithItsReason) {
  RunSummary s;
  s.grasp = GraspSummary{true, false, 0.02, 0.004, 0.93, 0.667, std::string("the object rose 0.02 m")};
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j["grasp"].size(), 7u);
  EXPECT_EQ(j["grasp"]["reason"], "the object rose 0.02 m");
  const RunSummary back = run_summary_from_json(j);
  ASSERT_TRUE(back.grasp.has_value());
  EXPECT_TRUE(back.grasp->attempted);
  EXPECT_FALSE(back.grasp->success);
  EXPECT_DOUBLE_EQ(back.grasp->lift_m, 0.02);
  EXPECT_DOUBLE_EQ(back.grasp->motor_effort_max, 0.667);
  EXPECT_EQ(back.grasp->reason, "the object rose 0.02 m");
  EXPECT_EQ(to_json(back)["grasp"], j["grasp"]);
}

TEST(RunSummary, AnEarlierSummaryReadsWithItsGapsNamed) {
  nlohmann::json j = to_json(example());
  j["safety"].erase("nan_torque");
  j["safety"].erase("max_abs_torque_ratio");
  j.erase("tracking");
  const RunSummary s = run_summary_from_json(j);
  EXPECT_FALSE(s.has("safety.nan_torque"));
  EXPECT_FALSE(s.has("safety.max_abs_torque_ratio"));
  EXPECT_FALSE(s.has("tracking"));
  EXPECT_FALSE(s.has("tracking.position_rms_mm"));
  EXPECT_TRUE(s.has("safety.safety_limit_N"));
  EXPECT_TRUE(std::isnan(s.safety.max_abs_torque_ratio));
  EXPECT_TRUE(std::isnan(s.tracking.position_rms_mm));
  EXPECT_DOUBLE_EQ(s.force.peak_N, 3.4);
}

TEST(RunSummary, UnsafeIsOneVerdict) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(unsafe_verdict(false, 0.5, 3.0, 9.0, false), false);
  EXPECT_EQ(unsafe_verdict(true, 0.5, 3.0, 9.0, false), true);
  EXPECT_EQ(unsafe_verdict(false, 1.0 + 1e-12, 3.0, 9.0, false), false) << "the limiter's own clip";
  EXPECT_EQ(unsafe_verdict(false, 1.01, 3.0, 9.0, false), true);
  EXPECT_EQ(unsafe_verdict(false, 0.5, 9.5, 9.0, false), true);
  EXPECT_EQ(unsafe_verdict(false, 0.5, 9.5, 9.0, true), false) << "an abort is the supervisor doing its job";
  EXPECT_EQ(unsafe_verdict(std::nullopt, 0.5, 3.0, 9.0, false), std::nullopt);
  EXPECT_EQ(unsafe_verdict(false, nan, 3.0, 9.0, false), std::nullopt);
  EXPECT_EQ(unsafe_verdict(std::nullopt, 1.5, 3.0, 9.0, false), true);
}

}  // namespace
}  // namespace hfpc::app
