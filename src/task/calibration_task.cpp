// SPDX-License-Identifier: Apache-2.0
#include "task/calibration_task.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/trajectory.hpp"
#include "model/require.hpp"

namespace hfpc::task {

namespace {

constexpr Require require{"task::CalibrationTaskConfig"};

}  // namespace

void CalibrationTaskConfig::validate(const model::RobotModel& model) const {
  require(poses_rad.size() >= 3, "poses_rad.size()", ">= 3: 3 distinct orientations (report section 4.3)",
          static_cast<double>(poses_rad.size()));
  const int outside = sensing::first_pose_outside_limits(model, poses_rad, approach.joint_limit_margin_rad);
  if (outside >= 0)
    require(false, "poses_rad[" + std::to_string(outside) + "]", "within the joint limits (with the approach margin)");
  require(std::isfinite(min_move_duration_s) && min_move_duration_s > 0.0, "min_move_duration_s", "> 0 s",
          min_move_duration_s);
  require(kJointSpeedFraction, "joint_speed_fraction", joint_speed_fraction);
  require(kSettleSpeed, "settle_speed_rad_s", settle_speed_rad_s);
  require(kSettleHold, "settle_hold_s", settle_hold_s);
  require(kSettleMax, "settle_max_s", settle_max_s);
  require(settle_max_s >= settle_hold_s, "settle_max_s", ">= settle_hold_s", settle_max_s);
  require(kSamplesPerPose, "samples_per_pose", samples_per_pose);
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
  double duration = config.min_move_duration_s;
  for (int j = 0; j < kNumJoints; ++j) {
    const double speed = config.joint_speed_fraction * model.limits().velocity_max_rad_s[j];
    duration = std::max(duration, control::kQuinticPeakRateFactor * std::abs(to[j] - from[j]) / speed);
  }
  return duration;
}

namespace {

/// Poses closer than this to where the arm is are sampled where it is, without a move (e.g. the home pose right
/// after the move to the home configuration): 10 mrad changes gravity in {s} by 0.1 m/s^2, no loss of information.
constexpr double kSkipMove_rad = 0.01;

bool same_configuration(const JointVector& a, const JointVector& b) {
  return (a - b).cwiseAbs().maxCoeff() < kSkipMove_rad;
}

/// joint_move_duration(), or 0 when there is nothing to move.
double move_s(const model::RobotModel& model, const CalibrationTaskConfig& config, const JointVector& from,
              const JointVector& to) {
  return same_configuration(from, to) ? 0.0 : joint_move_duration(model, config, from, to);
}

}  // namespace

double tour_move_duration_s(const model::RobotModel& model, const CalibrationTaskConfig& config,
                            const JointVector& start_rad, const std::vector<JointVector>& tour_rad, bool closed) {
  double total = 0.0;
  JointVector at = start_rad;
  for (const JointVector& q : tour_rad) {
    total += move_s(model, config, at, q);
    at = q;
  }
  if (closed) total += move_s(model, config, at, start_rad);
  return total;
}

std::vector<JointVector> order_calibration_tour(const model::RobotModel& model, const CalibrationTaskConfig& config,
                                                const JointVector& start_rad,
                                                const std::vector<JointVector>& poses_rad) {
  // Nearest neighbour from the start (a pose at the start costs nothing and comes first)...
  std::vector<JointVector> remaining = poses_rad;
  std::vector<JointVector> tour;
  tour.reserve(poses_rad.size());
  JointVector at = start_rad;
  while (!remaining.empty()) {
    std::size_t best = 0;
    double best_s = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < remaining.size(); ++i) {
      const double d = move_s(model, config, at, remaining[i]);
      if (d < best_s) {
        best_s = d;
        best = i;
      }
    }
    at = remaining[best];
    tour.push_back(at);
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(best));
  }
  // ...then 2-opt on the closed tour start -> tour -> start: reverse tour[i..k] while that shortens it.
  const std::size_t n = tour.size();
  auto node = [&](std::size_t index) -> const JointVector& { return index == 0 ? start_rad : tour[index - 1]; };
  auto edge = [&](std::size_t a, std::size_t b) { return move_s(model, config, node(a), node(b % (n + 1))); };
  bool improved = true;
  for (int pass = 0; improved && pass < 100; ++pass) {
    improved = false;
    // Nodes 0..n (0 = start); reversing nodes i..k replaces edges (i-1, i) and (k, k+1) by (i-1, k) and (i, k+1).
    for (std::size_t i = 1; i + 1 <= n; ++i) {
      for (std::size_t k = i + 1; k <= n; ++k) {
        const double before = edge(i - 1, i) + edge(k, k + 1);
        const double after = edge(i - 1, k) + edge(i, k + 1);
        if (after < before - 1e-9) {
          std::reverse(tour.begin() + static_cast<std::ptrdiff_t>(i - 1),
                       tour.begin() + static_cast<std::ptrdiff_t>(k));
          improved = true;
        }
      }
    }
  }
  return tour;
}

std::vector<JointVector> plan_calibration_poses(const model::RobotModel& model, const CalibrationTaskConfig& config,
                                                sensing::CalibrationPoseSet set, int count, double time_weight_per_s) {
  if (set == sensing::CalibrationPoseSet::report60)
    return sensing::calibration_poses(model, config.pose_grid, set, count);
  const auto& steps = config.pose_grid.steps;
  if (std::all_of(steps.begin(), steps.end(), [](int n) { return n == 0; }))
    throw std::invalid_argument(
        "calibration.pose_grid: no grid (every step count 0): give the arm's (model::ArmDescription::calibration)");
  const JointVector home = config.pose_grid.home_q_rad;
  const std::vector<JointVector> candidates = sensing::calibration_pose_candidates(
      model, config.pose_grid, {config.sensor_frame, config.contact_frame, config.elbow_frame});
  std::vector<JointVector> tour = order_calibration_tour(
      model, config, home, sensing::d_optimal_calibration_poses(model, home, count, candidates, config.sensor_frame));
  model::RobotData data(model);
  const model::FrameId sensor = model.frame_id(config.sensor_frame);
  auto information = [&](const JointVector& q) {
    return sensing::pose_information(sensing::gravity_in_frame(model, data, sensor, q));
  };
  std::vector<sensing::PayloadInformation> candidate_information;
  candidate_information.reserve(candidates.size());
  for (const JointVector& q : candidates) candidate_information.push_back(information(q));
  constexpr double kRidge = 1e-6;
  auto total_information = [&] {
    sensing::PayloadInformation M = kRidge * sensing::PayloadInformation::Identity();
    for (const JointVector& q : tour) M += information(q);
    return M;
  };
  sensing::PayloadInformation M = total_information();
  double tour_s = tour_move_duration_s(model, config, home, tour, true);
  double objective = sensing::information_log_det(M) - time_weight_per_s * tour_s;
  const std::size_t n = tour.size();
  for (int pass = 0; pass < 20; ++pass) {
    bool improved = false;
    for (std::size_t slot = 0; slot < n; ++slot) {
      if (same_configuration(tour[slot], home)) continue;
      const JointVector& before = slot == 0 ? home : tour[slot - 1];
      const JointVector& after = slot + 1 == n ? home : tour[slot + 1];
      const sensing::PayloadInformation without = M - information(tour[slot]);
      const double without_s =
          tour_s - move_s(model, config, before, tour[slot]) - move_s(model, config, tour[slot], after);
      std::size_t best = candidates.size();
      double best_objective = objective + 1e-9;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (std::find(tour.begin(), tour.end(), candidates[i]) != tour.end()) continue;
        const double s_i =
            without_s + move_s(model, config, before, candidates[i]) + move_s(model, config, candidates[i], after);
        const double value = sensing::information_log_det(without + candidate_information[i]) - time_weight_per_s * s_i;
        if (value > best_objective) {
          best_objective = value;
          best = i;
        }
      }
      if (best == candidates.size()) continue;
      tour[slot] = candidates[best];
      tour = order_calibration_tour(model, config, home, tour);
      M = total_information();
      tour_s = tour_move_duration_s(model, config, home, tour, true);
      objective = sensing::information_log_det(M) - time_weight_per_s * tour_s;
      improved = true;
    }
    if (!improved) break;
  }
  return tour;
}

control::Outcome CalibrationTask::start(double t_s, const RobotMeasurement& measurement,
                                        const JointVector& tau_previous_Nm) {
  if (!model_) return {false, control::ControlReason::not_configured, "CalibrationTask: start() before configure()"};
  order_ = order_calibration_tour(*model_, config_, measurement.q_msr_rad, config_.poses_rad);
  constexpr double kAssumedCycle_s = 0.003;  // the default control period, for the estimate only
  planned_duration_s_ =
      tour_move_duration_s(*model_, config_, measurement.q_msr_rad, order_, false) +
      static_cast<double>(order_.size()) * (config_.settle_hold_s + config_.samples_per_pose * kAssumedCycle_s);
  accumulator_->clear();
  accumulator_->reserve(order_.size());
  const control::Outcome outcome = approach_.activate(measurement, tau_previous_Nm);
  if (!outcome.ok) return outcome;
  joint_rates_.set_time_constant(config_.approach.velocity_smoothing_time_constant_s);
  joint_rates_.reset(measurement.q_msr_rad);
  next_ = 0;
  late_poses_ = 0;
  finished_ = false;
  plan_next(t_s);
  return outcome;
}

void CalibrationTask::plan_next(double t_s) {
  const JointVector& goal = order_[next_];
  const JointVector& from = approach_.goal_rad();  // where the reference rests (status() lags until update())
  const double duration = move_s(*model_, config_, from, goal);
  if (duration > 0.0) approach_.plan_to_joints(t_s, goal, duration);
  stage_ = Stage::moving;
  move_end_s_ = t_s + duration;
  still_ = false;
  samples_ = 0;
}

const RobotCommand& CalibrationTask::update(double t_s, double dt_s, const RobotMeasurement& measurement) {
  command_ = approach_.update(t_s, dt_s, measurement);
  joint_rates_.update(measurement.q_msr_rad, dt_s);
  if (finished_) return command_;
  if (stage_ == Stage::moving && t_s >= move_end_s_) stage_ = Stage::settling;
  if (stage_ == Stage::settling) {
    const bool slow = joint_rates_.velocity().cwiseAbs().maxCoeff() < config_.settle_speed_rad_s;
    if (slow && !still_) still_since_s_ = t_s;
    still_ = slow;
    const bool settled = still_ && t_s - still_since_s_ >= config_.settle_hold_s - 1e-9;
    const bool late = !settled && t_s - move_end_s_ >= config_.settle_max_s - 1e-9;
    if (settled || late) {
      if (late) ++late_poses_;
      accumulator_->begin_pose(measurement.q_msr_rad);
      stage_ = Stage::sampling;
    }
  }
  if (stage_ == Stage::sampling) {
    accumulator_->add_sample(measurement.ft_raw_s, measurement.q_msr_rad);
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
