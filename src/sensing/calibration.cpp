#include "sensing/calibration.hpp"

#include <cmath>
#include <stdexcept>

namespace hfpc::sensing {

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
}

void CalibrationAccumulator::add_sample(const Wrench& ft_raw_s) {
  if (!pose_open_) throw std::logic_error("calibration: add_sample() before begin_pose()");
  sum_ += ft_raw_s;
  ++sample_count_;
}

void CalibrationAccumulator::end_pose() {
  if (!pose_open_) throw std::logic_error("calibration: end_pose() before begin_pose()");
  if (sample_count_ == 0) {
    throw std::logic_error("calibration: pose " + std::to_string(poses_.size()) + " closed without samples");
  }
  add_pose(current_gravity_s_, sum_ / sample_count_);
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
