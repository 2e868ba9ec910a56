// SPDX-License-Identifier: Apache-2.0
#include "sensing/calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/enum_names.hpp"

namespace hfpc::sensing {

namespace {

constexpr std::array<EnumName<CalibrationPoseSet>, 2> kPoseSetNames{
    {{CalibrationPoseSet::optimal, "optimal"}, {CalibrationPoseSet::report60, "report60"}}};

/// Distance from point p to the segment a-b.
double distance_to_segment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

PayloadInformation pose_information(const Vector3& gravity_s) {
  const PayloadRegressor H = payload_regressor(gravity_s);
  return H.transpose() * H;
}

double information_log_det(const PayloadInformation& M) {
  const Eigen::LDLT<PayloadInformation> ldlt(M);
  double sum = 0.0;
  for (int i = 0; i < kNumPayloadParameters; ++i) sum += std::log(std::max(ldlt.vectorD()(i), 1e-300));
  return sum;
}

CalibrationPoseSet calibration_pose_set_from_string(const std::string& name) {
  return enum_from_name(kPoseSetNames, name, "sensing::CalibrationPoseSet", "pose_set");
}

const char* to_string(CalibrationPoseSet set) { return enum_name(kPoseSetNames, set, "report60"); }

std::vector<JointVector> calibration_pose_candidates(const model::RobotModel& model,
                                                     const model::CalibrationPoseGrid& grid,
                                                     const CalibrationCandidateFrames& frames) {
  constexpr double kLimitMargin_rad = 0.25, kMinHeight_b_m = 0.35, kUpperArmClearance_m = 0.15;
  constexpr double kHandLength_m = 0.31;
  const model::JointLimits& limits = model.limits();
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id(frames.sensor);
  const model::FrameId palm = model.frame_id(frames.contact);
  const model::FrameId elbow = model.frame_id(frames.elbow.empty() ? model.body_names()[3] : frames.elbow);
  std::vector<JointVector> candidates;
  // Every grid point, the last joint counting fastest: k_i = -steps_i .. steps_i.
  std::array<int, kNumJoints> k;
  for (int i = 0; i < kNumJoints; ++i) k[static_cast<std::size_t>(i)] = -grid.steps[static_cast<std::size_t>(i)];
  JointVector q;
  for (bool more = true; more;) {
    for (int i = 0; i < kNumJoints; ++i) q[i] = grid.centre_rad[i] + grid.step_rad[i] * k[static_cast<std::size_t>(i)];
    more = false;
    for (int i = kNumJoints - 1; i >= 0 && !more; --i) {
      const auto u = static_cast<std::size_t>(i);
      more = ++k[u] <= grid.steps[u];
      if (!more) k[u] = -grid.steps[u];
    }
    if ((q.array() < limits.position_min_rad.array() + kLimitMargin_rad).any() ||
        (q.array() > limits.position_max_rad.array() - kLimitMargin_rad).any())
      continue;
    model::forward_kinematics(model, data, q);
    const Pose T_b_s = model::frame_pose(model, data, sensor);
    const Vector3 elbow_b = model::frame_pose(model, data, elbow).translation();
    const Vector3 hand_points_b[] = {T_b_s.translation(), model::frame_pose(model, data, palm).translation(),
                                     T_b_s * Vector3(0.0, 0.0, kHandLength_m)};
    bool safe = true;
    for (const Vector3& p : hand_points_b)
      safe = safe && p.z() > kMinHeight_b_m && distance_to_segment(p, Vector3::Zero(), elbow_b) > kUpperArmClearance_m;
    if (safe) candidates.push_back(q);
  }
  return candidates;
}

double calibration_information_log_det(const model::RobotModel& model, const std::vector<JointVector>& poses_rad,
                                       const std::string& sensor_frame, double ridge) {
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id(sensor_frame);
  PayloadInformation M = ridge * PayloadInformation::Identity();
  for (const JointVector& q : poses_rad) M += pose_information(gravity_in_frame(model, data, sensor, q));
  return information_log_det(M);
}

std::vector<JointVector> d_optimal_calibration_poses(const model::RobotModel& model, const JointVector& first_rad,
                                                     int count, const std::vector<JointVector>& candidates_rad,
                                                     const std::string& sensor_frame) {
  if (count < 1) throw std::invalid_argument("d_optimal_calibration_poses: count must be >= 1");
  if (candidates_rad.size() + 1 < static_cast<std::size_t>(count))
    throw std::invalid_argument("d_optimal_calibration_poses: " + std::to_string(count) + " poses requested from " +
                                std::to_string(candidates_rad.size()) + " candidates");
  constexpr double kRidge = 1e-6;
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id(sensor_frame);
  std::vector<PayloadInformation> candidate_information;
  candidate_information.reserve(candidates_rad.size());
  for (const JointVector& q : candidates_rad)
    candidate_information.push_back(pose_information(gravity_in_frame(model, data, sensor, q)));
  std::vector<bool> taken(candidates_rad.size(), false);
  std::vector<JointVector> chosen{first_rad};
  std::vector<std::size_t> chosen_index{candidates_rad.size()};  // the first pose is not a candidate
  PayloadInformation M =
      kRidge * PayloadInformation::Identity() + pose_information(gravity_in_frame(model, data, sensor, first_rad));
  while (static_cast<int>(chosen.size()) < count) {
    std::size_t best = 0;
    double best_log_det = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < candidates_rad.size(); ++i) {
      if (taken[i]) continue;
      const double value = information_log_det(M + candidate_information[i]);
      if (value > best_log_det) {
        best_log_det = value;
        best = i;
      }
    }
    taken[best] = true;
    M += candidate_information[best];
    chosen.push_back(candidates_rad[best]);
    chosen_index.push_back(best);
  }
  // Fedorov exchange: swap a chosen pose (never the first) for a candidate while that raises log det.
  double current = information_log_det(M);
  for (int pass = 0; pass < 20; ++pass) {
    bool improved = false;
    for (std::size_t slot = 1; slot < chosen.size(); ++slot) {
      const PayloadInformation without = M - candidate_information[chosen_index[slot]];
      for (std::size_t i = 0; i < candidates_rad.size(); ++i) {
        if (taken[i]) continue;
        const double value = information_log_det(without + candidate_information[i]);
        if (value > current + 1e-9) {
          taken[chosen_index[slot]] = false;
          taken[i] = true;
          chosen_index[slot] = i;
          chosen[slot] = candidates_rad[i];
          M = without + candidate_information[i];
          current = value;
          improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
  return chosen;
}

std::vector<JointVector> calibration_poses(const model::RobotModel& model, const model::CalibrationPoseGrid& grid,
                                           CalibrationPoseSet set, int count) {
  if (set == CalibrationPoseSet::optimal)
    return d_optimal_calibration_poses(model, grid.home_q_rad, count, calibration_pose_candidates(model, grid));
  std::vector<JointVector> poses = default_calibration_poses();
  if (count < 1 || count > static_cast<int>(poses.size()))
    throw std::invalid_argument("calibration_poses: report60 has 1..60 poses, " + std::to_string(count) + " requested");
  poses.resize(static_cast<std::size_t>(count));
  return poses;
}

std::vector<JointVector> default_calibration_poses() {
  // Roberts' R_4 sequence: alpha_k = phi^-k with phi the real root of x^5 = x + 1.
  constexpr double kPhi4 = 1.1673039782614187;
  constexpr double kElbowRange = 1.0, kA4Range = 2.6, kA5Range = 1.6, kA6Range = 2.6;
  const double range[4] = {kElbowRange, kA4Range, kA5Range, kA6Range};
  std::vector<JointVector> poses;
  poses.reserve(kDefaultCalibrationPoseCount);
  for (int i = 0; i < kDefaultCalibrationPoseCount; ++i) {
    JointVector q = JointVector::Zero();
    double alpha = 1.0;
    for (int k = 0; k < 4; ++k) {
      alpha /= kPhi4;
      const double u = std::fmod(0.5 + alpha * (i + 1), 1.0);
      q(3 + k) = range[k] * (2.0 * u - 1.0);
    }
    poses.push_back(q);
  }
  return poses;
}

int first_pose_outside_limits(const model::RobotModel& model, const std::vector<JointVector>& poses,
                              double margin_rad) {
  const model::JointLimits& limits = model.limits();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const JointVector& q = poses[i];
    if ((q.array() < limits.position_min_rad.array() + margin_rad).any() ||
        (q.array() > limits.position_max_rad.array() - margin_rad).any()) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

Vector3 gravity_in_frame(const model::RobotModel& model, model::RobotData& data, model::FrameId frame,
                         const JointVector& q_rad) {
  model::forward_kinematics(model, data, q_rad);
  return model::frame_pose(model, data, frame).linear().transpose() * model.gravity_b();
}

CalibrationAccumulator::CalibrationAccumulator(const model::RobotModel& model, const std::string& sensor_frame)
    : model_(&model), data_(model), sensor_id_(model.frame_id(sensor_frame)) {}

void CalibrationAccumulator::begin_pose(const JointVector& q_rad) {
  begin_pose_with_gravity(gravity_in_frame(*model_, data_, sensor_id_, q_rad));
}

void CalibrationAccumulator::begin_pose_with_gravity(const Vector3& gravity_s) {
  pose_open_ = true;
  current_gravity_s_ = gravity_s;
  sum_.setZero();
  sample_count_ = 0;
  gravity_sum_s_.setZero();
  gravity_count_ = 0;
}

void CalibrationAccumulator::add_sample(const Wrench& ft_raw_s) {
  if (!pose_open_) throw std::logic_error("calibration: add_sample() before begin_pose()");
  sum_ += ft_raw_s;
  ++sample_count_;
}

void CalibrationAccumulator::add_sample(const Wrench& ft_raw_s, const JointVector& q_rad) {
  add_sample(ft_raw_s);
  gravity_sum_s_ += gravity_in_frame(*model_, data_, sensor_id_, q_rad);
  ++gravity_count_;
}

void CalibrationAccumulator::end_pose() {
  if (!pose_open_) throw std::logic_error("calibration: end_pose() before begin_pose()");
  if (sample_count_ == 0) {
    throw std::logic_error("calibration: pose " + std::to_string(poses_.size()) + " closed without samples");
  }
  if (gravity_count_ != 0 && gravity_count_ != sample_count_) {
    throw std::logic_error("calibration: pose " + std::to_string(poses_.size()) + " mixes samples with and without q");
  }
  add_pose(gravity_count_ > 0 ? Vector3(gravity_sum_s_ / gravity_count_) : current_gravity_s_, sum_ / sample_count_);
  pose_open_ = false;
}

void CalibrationAccumulator::add_pose(const Vector3& gravity_s, const Wrench& mean_ft_raw_s) {
  poses_.push_back(PoseSample{gravity_s, mean_ft_raw_s});
}

void CalibrationAccumulator::clear() {
  poses_.clear();
  pose_open_ = false;
  sample_count_ = 0;
}

IdentificationResult CalibrationAccumulator::identify(const IdentificationOptions& options) const {
  return identify_payload(poses_, options);
}

}  // namespace hfpc::sensing
