// SPDX-License-Identifier: Apache-2.0
// The calibration pose sets (the report's 60 poses, the D-optimal choice) and the sample accumulator.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>

#include "sensing/calibration.hpp"
#include "synthetic.hpp"

namespace hfpc::sensing {
namespace {

/// The LWR4+'s calibration grid (arms/lwr4plus.yaml) and its home pose.
const model::CalibrationPoseGrid& lwr_grid() { return test::lwr_calibration_pose_grid(); }
const JointVector& lwr_home() { return lwr_grid().home_q_rad; }

/// Distance from point p to the segment a-b.
double distance_to_segment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

TEST(DefaultCalibrationPoses, SafeAndInsideLimits) {
  const model::RobotModel& model = test::lwr_model();
  const std::vector<JointVector> poses = default_calibration_poses();
  ASSERT_EQ(poses.size(), 60u);
  EXPECT_EQ(first_pose_outside_limits(model, poses, 0.3), -1);
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id("ft_sensor");
  const model::FrameId palm = model.frame_id("palm");
  const model::FrameId elbow = model.frame_id("link_4");
  constexpr double kHandLength_m = 0.31;  // report §4.3.1: the hand as a cylinder h = 0.31 m from S
  for (std::size_t i = 0; i < poses.size(); ++i) {
    model::forward_kinematics(model, data, poses[i]);
    const Pose T_b_s = model::frame_pose(model, data, sensor);
    const Vector3 hand_points[] = {T_b_s.translation(), model::frame_pose(model, data, palm).translation(),
                                   T_b_s * Vector3(0.0, 0.0, kHandLength_m)};
    const Vector3 elbow_b = model::frame_pose(model, data, elbow).translation();
    for (const Vector3& p : hand_points) {
      EXPECT_GT(p.z(), 0.3) << "pose " << i;
      // Upper arm: base to the elbow; the hand keeps clear of it.
      EXPECT_GT(distance_to_segment(p, Vector3::Zero(), elbow_b), 0.15) << "pose " << i;
    }
  }
}

TEST(DefaultCalibrationPoses, SpanTheOrientationsOfGravity) {
  const model::RobotModel& model = test::lwr_model();
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id("ft_sensor");
  std::vector<PoseSample> samples;
  for (const JointVector& q : default_calibration_poses()) {
    samples.push_back({gravity_in_frame(model, data, sensor, q), Wrench::Zero()});
  }
  // The sequence is low-discrepancy in joint space, not in gravity directions: a few near-duplicates remain.
  EXPECT_GE(count_distinct_directions(samples, 0.05), 55);
  // Coverage: every direction of a Fibonacci sphere grid lies within 60 deg of some gravity direction, except
  // the cap around "hand pointing up" (gravity along +z_s) that the tilt limit of 149 deg leaves out.
  constexpr int kGrid = 400;
  double worst_gap_rad = 0.0;
  for (int k = 0; k < kGrid; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / kGrid;
    const double phi = k * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Vector3 dir(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    if (dir.z() > std::cos(0.6)) continue;
    double nearest = std::numbers::pi;
    for (const PoseSample& s : samples)
      nearest = std::min(nearest, std::acos(std::clamp(dir.dot(s.gravity_s.normalized()), -1.0, 1.0)));
    worst_gap_rad = std::max(worst_gap_rad, nearest);
  }
  EXPECT_LT(worst_gap_rad, 60.0 * std::numbers::pi / 180.0);
  for (PoseSample& s : samples) s.ft_raw_s = predict_static_reading(test::report_estimate(), s.gravity_s);
  const IdentificationResult result = identify_payload(samples);
  EXPECT_LT(result.condition_number, 30.0);
}

/// log det(sum_i H(g_i)^T H(g_i) + ridge I) by the eigenvalues of the explicitly stacked regressor (a route
/// independent of calibration_information_log_det's per-pose sum and LDLT).
double stacked_log_det(const std::vector<JointVector>& poses, double ridge = 1e-6) {
  const model::RobotModel& model = test::lwr_model();
  model::RobotData data(model);
  Eigen::MatrixXd H(6 * static_cast<int>(poses.size()), kNumPayloadParameters);
  for (std::size_t i = 0; i < poses.size(); ++i)
    H.block<6, kNumPayloadParameters>(6 * static_cast<int>(i), 0) =
        payload_regressor(gravity_in_frame(model, data, model.frame_id("ft_sensor"), poses[i]));
  const Eigen::MatrixXd M = H.transpose() * H + ridge * Eigen::MatrixXd::Identity(10, 10);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().array().log().sum();
}

TEST(OptimalCalibrationPoses, CandidatesAreSafe) {
  const model::RobotModel& model = test::lwr_model();
  const std::vector<JointVector> candidates = calibration_pose_candidates(model, lwr_grid());
  ASSERT_GT(candidates.size(), 1000u);
  EXPECT_EQ(first_pose_outside_limits(model, candidates, 0.25), -1);
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id("ft_sensor");
  const model::FrameId elbow = model.frame_id("link_4");
  for (const JointVector& q : candidates) {
    EXPECT_EQ(q.head<3>().norm(), 0.0);  // upper arm vertical
    model::forward_kinematics(model, data, q);
    const Pose T_b_s = model::frame_pose(model, data, sensor);
    const Vector3 tip_b = T_b_s * Vector3(0.0, 0.0, 0.31);
    ASSERT_GT(tip_b.z(), 0.35);
    ASSERT_GT(distance_to_segment(tip_b, Vector3::Zero(), model::frame_pose(model, data, elbow).translation()), 0.15);
  }
}

TEST(OptimalCalibrationPoses, InformationLogDetMatchesTheStackedRegressor) {
  const std::vector<JointVector> poses = default_calibration_poses();
  for (std::size_t n : {1u, 2u, 5u, 60u}) {
    const std::vector<JointVector> first(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_NEAR(calibration_information_log_det(test::lwr_model(), first), stacked_log_det(first), 1e-6) << n;
  }
}

TEST(OptimalCalibrationPoses, GreedyChoiceBeatsRandomSetsAndTheReportsFirstPoses) {
  const model::RobotModel& model = test::lwr_model();
  const std::vector<JointVector> candidates = calibration_pose_candidates(model, lwr_grid());
  const JointVector home = lwr_home();
  const std::vector<JointVector> chosen =
      d_optimal_calibration_poses(model, home, kDefaultOptimalPoseCount, candidates);
  ASSERT_EQ(chosen.size(), static_cast<std::size_t>(kDefaultOptimalPoseCount));
  EXPECT_EQ(chosen.front(), home);
  for (std::size_t i = 0; i < chosen.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) EXPECT_GT((chosen[i] - chosen[k]).norm(), 0.0) << i << " " << k;
  const double chosen_log_det = stacked_log_det(chosen);
  // Better than the same number of the report's low-discrepancy poses...
  const std::vector<JointVector> report = default_calibration_poses();
  EXPECT_GT(chosen_log_det, stacked_log_det({report.begin(), report.begin() + kDefaultOptimalPoseCount}));
  // ...and than every one of 200 random sets of candidates with the home pose.
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  double best_random = -1e300;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<JointVector> set{home};
    while (set.size() < chosen.size()) set.push_back(candidates[pick(rng)]);
    best_random = std::max(best_random, stacked_log_det(set));
  }
  EXPECT_GT(chosen_log_det, best_random);
  // Identification is well conditioned with these few poses.
  model::RobotData data(model);
  std::vector<PoseSample> samples;
  for (const JointVector& q : chosen) {
    const Vector3 g_s = gravity_in_frame(model, data, model.frame_id("ft_sensor"), q);
    samples.push_back({g_s, predict_static_reading(test::report_estimate(), g_s)});
  }
  EXPECT_EQ(count_distinct_directions(samples, 0.05), kDefaultOptimalPoseCount);
  const IdentificationResult result = identify_payload(samples);
  EXPECT_LT(result.condition_number, 30.0);
  EXPECT_NEAR(result.params.mass_kg, test::report_estimate().mass_kg, 1e-9);
}

TEST(OptimalCalibrationPoses, PoseSetsAndMisuse) {
  const model::RobotModel& model = test::lwr_model();
  EXPECT_EQ(calibration_pose_set_from_string("optimal"), CalibrationPoseSet::optimal);
  EXPECT_EQ(calibration_pose_set_from_string("report60"), CalibrationPoseSet::report60);
  EXPECT_STREQ(to_string(CalibrationPoseSet::report60), "report60");
  EXPECT_THROW(calibration_pose_set_from_string("grid"), std::invalid_argument);
  const std::vector<JointVector> report12 = calibration_poses(model, lwr_grid(), CalibrationPoseSet::report60, 12);
  ASSERT_EQ(report12.size(), 12u);
  EXPECT_EQ(report12[11], default_calibration_poses()[11]);
  EXPECT_EQ(calibration_poses(model, lwr_grid(), CalibrationPoseSet::optimal, 5).size(), 5u);
  EXPECT_THROW(calibration_poses(model, lwr_grid(), CalibrationPoseSet::report60, 61), std::invalid_argument);
  EXPECT_THROW(d_optimal_calibration_poses(model, lwr_home(), 0, {}), std::invalid_argument);
  EXPECT_THROW(d_optimal_calibration_poses(model, lwr_home(), 3, {JointVector::Zero()}), std::invalid_argument);
}

TEST(CalibrationAccumulator, AveragesSamplesPerPose) {
  const model::RobotModel& model = test::lwr_model();
  CalibrationAccumulator accumulator(model);
  const JointVector q = default_calibration_poses()[0];
  accumulator.begin_pose(q);
  Wrench a, b;
  a << 1, 2, 3, 4, 5, 6;
  b << 3, 2, 1, 0, -1, -2;
  accumulator.add_sample(a);
  accumulator.add_sample(b);
  EXPECT_EQ(accumulator.samples_in_current_pose(), 2);
  accumulator.end_pose();
  ASSERT_EQ(accumulator.poses().size(), 1u);
  EXPECT_LT((accumulator.poses()[0].ft_raw_s - (a + b) / 2.0).norm(), 1e-15);
  model::RobotData data(model);
  model::forward_kinematics(model, data, q);
  const Matrix3 R_b_s = model::frame_pose(model, data, model.frame_id("ft_sensor")).linear();
  EXPECT_LT((R_b_s * accumulator.poses()[0].gravity_s - model.gravity_b()).norm(), 1e-12);
}

TEST(CalibrationAccumulator, GravityIsAveragedOverTheSamplesTakenWithQ) {
  const model::RobotModel& model = test::lwr_model();
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id("ft_sensor");
  JointVector q_a = lwr_home(), q_b = q_a;
  q_b(6) += 0.2;  // the flange turned: gravity in {s} turns about z_s
  CalibrationAccumulator accumulator(model);
  accumulator.begin_pose(q_a);
  accumulator.add_sample(Wrench::Zero(), q_a);
  accumulator.add_sample(Wrench::Zero(), q_b);
  accumulator.end_pose();
  const Vector3 expected =
      0.5 * (gravity_in_frame(model, data, sensor, q_a) + gravity_in_frame(model, data, sensor, q_b));
  EXPECT_LT((accumulator.poses()[0].gravity_s - expected).norm(), 1e-12);
  EXPECT_GT((accumulator.poses()[0].gravity_s - gravity_in_frame(model, data, sensor, q_a)).norm(), 0.1);
  accumulator.begin_pose(q_a);
  accumulator.add_sample(Wrench::Zero(), q_a);
  accumulator.add_sample(Wrench::Zero());
  EXPECT_THROW(accumulator.end_pose(), std::logic_error);
}

TEST(CalibrationAccumulator, MisuseIsReported) {
  CalibrationAccumulator accumulator(test::lwr_model());
  EXPECT_THROW(accumulator.add_sample(Wrench::Zero()), std::logic_error);
  EXPECT_THROW(accumulator.end_pose(), std::logic_error);
  accumulator.begin_pose(JointVector::Zero());
  EXPECT_THROW(accumulator.end_pose(), std::logic_error);
  EXPECT_THROW(accumulator.identify(), IdentificationError);
  EXPECT_THROW(CalibrationAccumulator(test::lwr_model(), "no_such_frame"), model::ModelError);
}

}  // namespace
}  // namespace hfpc::sensing
