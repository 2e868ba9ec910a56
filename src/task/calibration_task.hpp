// SPDX-License-Identifier: Apache-2.0
#pragma once
// The F/T calibration run of report section 4.3 as a phase machine over the joint-space approach controller:
// for each still pose, move (quintic), wait until the joints are still, average the raw readings, then identify
// the payload. The poses are visited on a short closed tour from the start configuration (nearest neighbour, then
// 2-opt on the summed move durations).
#include <vector>

#include "control/approach_controller.hpp"
#include "model/bound.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::task {

struct CalibrationTaskConfig {
  std::vector<JointVector> poses_rad = sensing::default_calibration_poses();
  std::string sensor_frame = model::kDefaultSensorFrame;
  std::string contact_frame = model::kDefaultContactFrame;
  std::string elbow_frame;  ///< kept clear of the hand by the candidate poses; empty: the body of joint 4
  /// The candidate grid of the D-optimal design and its home pose: the arm's (model::ArmDescription::calibration,
  /// an arm file's calibration.*; app::apply_arm). No default: an empty grid (every step count 0) plans nothing.
  model::CalibrationPoseGrid pose_grid;
  double min_move_duration_s = 1.0;
  double joint_speed_fraction = 0.6;  ///< quintic peak speed as a share of each joint's velocity limit
  /// Settling after each move: once the quintic has ended, sampling starts when every joint's estimated speed
  /// (exponential smoothing of the measured q, approach.velocity_smoothing_time_constant_s) has stayed below
  /// settle_speed_rad_s for settle_hold_s, covering the 8 Hz sensor filter too; after settle_max_s it samples
  /// anyway (counted in late_poses()). A large settle_speed_rad_s makes it a fixed wait of settle_hold_s.
  double settle_speed_rad_s = 0.05;
  double settle_hold_s = 0.15;
  double settle_max_s = 1.0;
  int samples_per_pose = 50;  ///< report: 101 samples averaged per pose; 50 x 3 ms spans ~1.2 periods of 8 Hz
  control::ApproachControllerConfig approach{};
  /// Throws std::invalid_argument naming the field and its range.
  void validate(const model::RobotModel& model) const;

  // The ranges validate() checks, which the scenario's calibration.* keys take (io::with_bound).
  static constexpr Bound kJointSpeedFraction{.lo = 0.05, .hi = 0.8};
  static constexpr Bound kSettleSpeed{.lo = 1e-4, .hi = 10.0, .unit = "rad/s"};
  static constexpr Bound kSettleHold{.lo = 0.0, .hi = 10.0, .unit = "s"};
  static constexpr Bound kSettleMax{.lo = 0.0, .hi = 30.0, .unit = "s"};  ///< and >= settle_hold_s
  static constexpr Bound kSamplesPerPose{.lo = 1.0, .hi = 100000.0};
};

/// Duration of a joint-space quintic from `from` to `to` whose peak speed (kQuinticPeakRateFactor |dq| / T) stays
/// within config.joint_speed_fraction of every joint's velocity limit, and at least config.min_move_duration_s.
double joint_move_duration(const model::RobotModel& model, const CalibrationTaskConfig& config, const JointVector& from,
                           const JointVector& to);

/// The poses in visiting order on a closed tour from `start_rad` back to it: nearest neighbour by
/// joint_move_duration(), then 2-opt (segment reversals) while the summed duration shrinks. Deterministic.
/// A pose within 10 mrad (every joint) of the previous one costs no move: the task samples it where the arm is.
std::vector<JointVector> order_calibration_tour(const model::RobotModel& model, const CalibrationTaskConfig& config,
                                                const JointVector& start_rad,
                                                const std::vector<JointVector>& poses_rad);

/// Summed joint_move_duration() of start -> tour[0] -> ... -> tour[n-1], plus
/// the move back to the start when `closed`.
double tour_move_duration_s(const model::RobotModel& model, const CalibrationTaskConfig& config,
                            const JointVector& start_rad, const std::vector<JointVector>& tour_rad, bool closed);

/// Weight of robot time against information in the optimal pose set: one second of closed-tour moves costs as
/// much as 0.2 in log det(H_n^T H_n), i.e. 2 % in its geometric mean over the 10 parameters.
inline constexpr double kInformationPerTourSecond = 0.2;

/// The poses of a calibration run. optimal: `count` D-optimal poses from the calibration home
/// (sensing::d_optimal_calibration_poses), then exchanged for candidates while log det(H_n^T H_n + 1e-6 I) -
/// time_weight x (closed-tour duration from home at config's move speed) rises, re-ordering the tour after each
/// exchange; the home pose stays. The information is nearly flat across good designs, so this mostly shortens the
/// moves. report60: the first `count` of the report's 60 poses. Configuration-time (allocates, ~0.5 s). Throws
/// std::invalid_argument for a count the set cannot give.
std::vector<JointVector> plan_calibration_poses(const model::RobotModel& model, const CalibrationTaskConfig& config,
                                                sensing::CalibrationPoseSet set, int count,
                                                double time_weight_per_s = kInformationPerTourSecond);

class CalibrationTask {
 public:
  void configure(const model::RobotModel& model, const CalibrationTaskConfig& config);
  /// Starts the tour; the torque output starts from tau_previous_Nm, the command the robot applies now.
  control::Outcome start(double t_s, const RobotMeasurement& measurement,
                         const JointVector& tau_previous_Nm = JointVector::Zero());
  const RobotCommand& update(double t_s, double dt_s, const RobotMeasurement& measurement);
  bool finished() const { return finished_; }
  /// Poses done so far, of poses().size().
  int poses_done() const { return static_cast<int>(accumulator_->poses().size()); }
  const std::vector<JointVector>& ordered_poses() const { return order_; }
  /// Identification of everything sampled (throws sensing::IdentificationError when it cannot identify).
  sensing::IdentificationResult identify() const { return accumulator_->identify(); }
  const sensing::CalibrationAccumulator& accumulator() const { return *accumulator_; }
  const control::ApproachController& approach() const { return approach_; }
  /// Simulated time the tour will take from the start configuration (for progress bars): moves, settling at
  /// the hold time, sampling at the 3 ms default cycle.
  double planned_duration_s() const { return planned_duration_s_; }
  /// Poses sampled after settle_max_s without the joints having come to rest.
  int late_poses() const { return late_poses_; }

 private:
  void plan_next(double t_s);

  const model::RobotModel* model_ = nullptr;
  CalibrationTaskConfig config_;
  control::ApproachController approach_;
  std::unique_ptr<sensing::CalibrationAccumulator> accumulator_;
  std::vector<JointVector> order_;
  std::size_t next_ = 0;
  enum class Stage { moving, settling, sampling } stage_ = Stage::moving;
  double move_end_s_ = 0.0;
  double still_since_s_ = 0.0;
  bool still_ = false;
  int samples_ = 0;
  int late_poses_ = 0;
  control::ExponentialRateEstimator<kNumJoints> joint_rates_;
  bool finished_ = false;
  double planned_duration_s_ = 0.0;
  RobotCommand command_;
};

}  // namespace hfpc::task
