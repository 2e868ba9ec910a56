// The built-in calibration pose set and the sample accumulator.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sensing/calibration.hpp"
#include "synthetic.hpp"

namespace hfpc::sensing {
namespace {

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
