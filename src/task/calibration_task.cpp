#include "task/calibration_task.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hfpc::task {

void CalibrationTaskConfig::validate(const model::RobotModel& model) const {
  if (poses_rad.size() < 3)
    throw std::invalid_argument("calibration.poses: " + std::to_string(poses_rad.size()) +
                                " poses given, at least 3 distinct orientations are needed (report section 4.3)");
  const int outside = sensing::first_pose_outside_limits(model, poses_rad, approach.joint_limit_margin_rad);
  if (outside >= 0)
    throw std::invalid_argument("calibration.poses[" + std::to_string(outside) +
                                "]: outside the joint limits (with the approach margin)");
  if (!(min_move_duration_s > 0.0)) throw std::invalid_argument("calibration.min_move_duration_s: must be > 0 s");
  if (!(joint_speed_fraction > 0.0 && joint_speed_fraction <= 1.0))
    throw std::invalid_argument("calibration.joint_speed_fraction: must be in (0, 1]");
  if (!(settle_s >= 0.0)) throw std::invalid_argument("calibration.settle_s: must be >= 0 s");
  if (samples_per_pose < 1 || samples_per_pose > 100000)
    throw std::invalid_argument("calibration.samples_per_pose: must be in [1, 100000]");
  approach.validate();
}

void CalibrationTask::configure(const model::RobotModel& model, const CalibrationTaskConfig& config) {
  config.validate(model);
  model_ = &model;
  config_ = config;
  approach_.configure(model, config.approach);
  accumulator_ = std::make_unique<sensing::CalibrationAccumulator>(model, config.sensor_frame);
}

double joint_move_duration(const model::RobotModel& model, const CalibrationTaskConfig& config, const JointVector& from,
                           const JointVector& to) {
  // A quintic's peak speed is 1.875 |dq| / T.
  double duration = config.min_move_duration_s;
  for (int j = 0; j < kNumJoints; ++j) {
    const double speed = config.joint_speed_fraction * model.limits().velocity_max_rad_s[j];
    duration = std::max(duration, 1.875 * std::abs(to[j] - from[j]) / speed);
  }
  return duration;
}

control::Outcome CalibrationTask::start(double t_s, const RobotMeasurement& measurement,
                                        const JointVector& tau_previous_Nm) {
  if (!model_) return {false, control::ControlReason::not_configured, "CalibrationTask: start() before configure()"};
  // Nearest-neighbour tour from the start configuration (largest joint step as the distance).
  std::vector<JointVector> remaining = config_.poses_rad;
  order_.clear();
  JointVector at = measurement.q_msr_rad;
  planned_duration_s_ = 0.0;
  while (!remaining.empty()) {
    std::size_t best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < remaining.size(); ++i) {
      const double d = joint_move_duration(*model_, config_, at, remaining[i]);
      if (d < best_distance) {
        best_distance = d;
        best = i;
      }
    }
    at = remaining[best];
    order_.push_back(at);
    planned_duration_s_ +=
        best_distance + config_.settle_s + config_.samples_per_pose * 0.003;  // sampling at the default 3 ms cycle
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(best));
  }
  accumulator_->clear();
  const control::Outcome outcome = approach_.activate(measurement, tau_previous_Nm);
  if (!outcome.ok) return outcome;
  next_ = 0;
  finished_ = false;
  plan_next(t_s);
  return outcome;
}

void CalibrationTask::plan_next(double t_s) {
  const JointVector& goal = order_[next_];
  const double duration = joint_move_duration(*model_, config_, approach_.status().q_ref_rad, goal);
  approach_.plan_to_joints(t_s, goal, duration);
  stage_ = Stage::moving;
  stage_end_s_ = t_s + duration + config_.settle_s;
  samples_ = 0;
}

const RobotCommand& CalibrationTask::update(double t_s, double dt_s, const RobotMeasurement& measurement) {
  command_ = approach_.update(t_s, dt_s, measurement);
  if (finished_) return command_;
  if (stage_ == Stage::moving && t_s >= stage_end_s_) {
    accumulator_->begin_pose(measurement.q_msr_rad);
    stage_ = Stage::sampling;
  }
  if (stage_ == Stage::sampling) {
    accumulator_->add_sample(measurement.ft_raw_s);
    if (++samples_ >= config_.samples_per_pose) {
      accumulator_->end_pose();
      if (++next_ < order_.size()) {
        plan_next(t_s);
      } else {
        finished_ = true;
      }
    }
  }
  return command_;
}

}  // namespace hfpc::task
