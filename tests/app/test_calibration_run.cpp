// SPDX-License-Identifier: Apache-2.0
// The in-run F/T calibration (report section 4.3, issue 10) on the scenarios' plant, as `hfpc run` does it: from
// the scenario's start, through the calibration home, the D-optimal tour and back. Over 20 sensor seeds the
// identified hand must match the world's true hand within 1 % in mass and 2 mm in CoM, in at most 40 s of robot
// time. The report's 60-pose set is measured by the disabled test (run with --gtest_also_run_disabled_tests;
// docs/sensing.md quotes both).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "app/sim_calibration.hpp"
#include "sensing/payload.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"

namespace hfpc::app {
namespace {

constexpr int kSeeds = 20;

struct SeedResult {
  double mass_error_rel = 0.0;
  double com_error_m = 0.0;  ///< Euclidean distance to the true CoM in {s}
  double sim_time_s = 0.0;
  int late_poses = 0;
};

/// The hand the world simulates: the KRC's load data (the hand of the plant's URDF) or the scenario's mismatch
/// hand, plus the plant's payload error in mass (sim/mjcf_builder.cpp builds the true hand the same way).
sensing::PayloadParameters true_hand(const sim::SimulatedRobot& robot) {
  const model::RobotModel& krc = robot.krc_model();
  sensing::PayloadParameters hand =
      sensing::PayloadParameters::from_inertia(krc.inertia_past_frame(krc.frame_id("ft_sensor")));
  const sim::WorldConfig& world = robot.config();
  if (world.mismatch.payload_mass_kg >= 0.0) {
    hand.mass_kg = world.mismatch.payload_mass_kg;
    hand.com_m = world.mismatch.payload_com_s_m;
  }
  hand.mass_kg += world.plant.krc_payload_error_kg;
  return hand;
}

std::vector<SeedResult> calibrate_over_seeds(const std::vector<std::string>& overrides) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  std::vector<SeedResult> results;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::vector<std::string> with_seed = overrides;
    with_seed.push_back("world.seed=" + std::to_string(seed));
    Scenario scenario = load_scenario(std::string(HFPC_SOURCE_DIR) + "/scenarios/press_button.yaml", with_seed, model);
    scenario.world.urdf_path = hfpc::test::lwr_urdf_path();
    sim::SimulatedRobot robot(scenario.world);
    robot.reset(scenario.initial_q_rad);
    robot.ft_bias();  // as hfpc run: bias with the hand still and free at the start
    const SimCalibrationResult cal = calibrate_in_simulation(robot, model, planned_calibration(scenario, model), true);
    const sensing::PayloadParameters truth = true_hand(robot);
    const sensing::PayloadParameters& found = cal.identification.params;
    results.push_back({std::abs(found.mass_kg - truth.mass_kg) / truth.mass_kg, (found.com_m - truth.com_m).norm(),
                       cal.sim_time_s, cal.late_poses});
  }
  return results;
}

void print_summary(const char* design, const std::vector<SeedResult>& results) {
  double worst_mass = 0, worst_com = 0, worst_time = 0, sum_mass2 = 0, sum_com2 = 0, sum_time = 0;
  int late = 0;
  for (const SeedResult& r : results) {
    worst_mass = std::max(worst_mass, r.mass_error_rel);
    worst_com = std::max(worst_com, r.com_error_m);
    worst_time = std::max(worst_time, r.sim_time_s);
    sum_mass2 += r.mass_error_rel * r.mass_error_rel;
    sum_com2 += r.com_error_m * r.com_error_m;
    sum_time += r.sim_time_s;
    late += r.late_poses;
  }
  const double n = static_cast<double>(results.size());
  std::printf(
      "%s over %zu seeds: mass error RMS %.3f %% worst %.3f %%, CoM error RMS %.3f mm worst %.3f mm, robot time "
      "mean %.1f s worst %.1f s, %d late poses\n",
      design, results.size(), 100 * std::sqrt(sum_mass2 / n), 100 * worst_mass, 1e3 * std::sqrt(sum_com2 / n),
      1e3 * worst_com, sum_time / n, worst_time, late);
}

TEST(CalibrationRun, OptimalPosesMatchTheTrueHandWithinFortySecondsOverTwentySeeds) {
  const std::vector<SeedResult> results = calibrate_over_seeds({});
  print_summary("optimal (scenario keys)", results);
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_LT(results[i].mass_error_rel, 0.01) << "seed " << i + 1;
    EXPECT_LT(results[i].com_error_m, 0.002) << "seed " << i + 1;
    EXPECT_LE(results[i].sim_time_s, 40.0) << "seed " << i + 1;
  }
}

TEST(CalibrationRun, DISABLED_ReportSixtyPoseSetOverTwentySeeds) {
  // The design before issue 10: the report's 60 poses, moves at 0.4 of the velocity limits, a fixed 0.6 s wait
  // after each move (any speed counts as still), 100 samples per pose. Its late-pose count is meaningless.
  const std::vector<SeedResult> results = calibrate_over_seeds(
      {"calibration.pose_set=report60", "calibration.poses=60", "calibration.joint_speed_fraction=0.4",
       "calibration.samples_per_pose=100", "calibration.settle_speed_rad_s=10", "calibration.settle_hold_s=0.6",
       "calibration.settle_max_s=0.6"});
  print_summary("report60, fixed 0.6 s wait", results);
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_LT(results[i].mass_error_rel, 0.01) << "seed " << i + 1;
    EXPECT_LT(results[i].com_error_m, 0.002) << "seed " << i + 1;
  }
}

}  // namespace
}  // namespace hfpc::app
