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
  s.scenario_file = "/data/scenarios/drag_ruler.yaml";
  s.overrides = {"world.table.friction=0.3", "calibration.poses=6"};
  s.controller = "hybrid";
  s.calibration_file = "/data/calibration.yaml";
  s.plant_profile = "realistic";
  s.log = "decimate:10";
  s.success = true;
  s.success_criteria = {{"force window (3 N): max |error| [N]", 0.2, 0.6, "<=", true},
                        {"overhang [m]", 0.078, 0.05, ">=", true}};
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
                          "scenario_file",
                          "overrides",
                          "controller",
                          "calibration_file",
                          "plant_profile",
                          "log",
                          "success",
                          "success_criteria",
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
                          "phases",
                          "ground_truth"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), 28u);
  EXPECT_EQ(j["success_criteria"][1]["criterion"], "overhang [m]");
  EXPECT_EQ(j["success_criteria"][1]["relation"], ">=");
  EXPECT_TRUE(j["ground_truth"].get<bool>());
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
  EXPECT_EQ(back.overrides, example().overrides);
  ASSERT_EQ(back.success_criteria.size(), 2u);
  EXPECT_TRUE(back.success_criteria[0].met);
  EXPECT_DOUBLE_EQ(back.success_criteria[0].limit, 0.6);
}

TEST(RunSummary, WithoutGroundTruthTheTrueFiguresAreAbsentNotZero) {
  RunSummary s = example();
  s.ground_truth = false;
  s.success_needs_ground_truth = true;
  s.plant = nullptr;
  RemoteSummary remote;
  remote.robot = "fri://127.0.0.1:49938";
  remote.ft = "netft://127.0.0.1:49152";
  remote.round_trip_us = {34.0, 87.0, 1175.0};
  remote.round_trips = 1987;
  remote.realtime_priority = true;
  remote.counters = {{"fri", {{"wrong_size", 0}}}};
  s.remote = remote;
  const nlohmann::json j = to_json(s);
  EXPECT_FALSE(j["ground_truth"].get<bool>());
  EXPECT_TRUE(j["success"].is_null());           // the scenario's criterion needs the object's true pose
  EXPECT_TRUE(j["safety"]["unsafe"].is_null());  // not shown safe without the true force
  for (const char* key : {"object", "plant"}) EXPECT_FALSE(j.contains(key)) << key;
  for (const char* key : {"true_error_min_N", "true_error_max_N", "true_error_rms_N", "peak_N", "contact_peak_N"}) {
    EXPECT_FALSE(j["force"].contains(key)) << key;
    EXPECT_FALSE(j["force"]["segments"][0].contains(key)) << key;
  }
  for (const char* key : {"max_true_force_N", "min_link_clearance_m", "closest_link", "link_contacts",
                          "link_clearance_range_m", "min_link_clearance_by_link_m"})
    EXPECT_FALSE(j["safety"].contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["force"]["error_rms_N"].get<double>(), 0.058);  // what the robot measures stays
  EXPECT_DOUBLE_EQ(j["safety"]["min_supervisor_link_clearance_m"].get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(j["remote"]["round_trip_us"]["p99"].get<double>(), 87.0);
  const RunSummary back = run_summary_from_json(j);
  EXPECT_FALSE(back.ground_truth);
  ASSERT_TRUE(back.remote.has_value());
  EXPECT_EQ(back.remote->robot, remote.robot);
  EXPECT_DOUBLE_EQ(back.remote->round_trip_us.max, 1175.0);
  EXPECT_EQ(back.remote->round_trips, 1987u);
  EXPECT_TRUE(back.remote->realtime_priority);
  EXPECT_FALSE(back.remote->memory_locked);
  EXPECT_TRUE(std::isnan(back.force.true_error_rms_N));  // read as unknown
  EXPECT_TRUE(back.missing.count("object.displacement_m") == 1);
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
