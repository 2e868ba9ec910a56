#pragma once
// The F/T calibration run of report section 4.3 as a phase machine over the joint-space approach controller:
// for each still pose, move (quintic), wait until still, average the raw readings, then identify the payload.
// Poses are visited in nearest-neighbour order from the start configuration to keep the moves short.
#include <vector>

#include "control/approach_controller.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::task {

struct CalibrationTaskConfig {
  std::vector<JointVector> poses_rad = sensing::default_calibration_poses();
  std::string sensor_frame = "ft_sensor";
  double min_move_duration_s = 1.0;
  double joint_speed_fraction = 0.4;  ///< quintic peak speed as a share of each joint's velocity limit
  double settle_s = 0.6;              ///< still time before sampling (8 Hz sensor filter, arm settling)
  int samples_per_pose = 100;         ///< report: 101 samples averaged per pose
  control::ApproachControllerConfig approach{};
  /// Throws std::invalid_argument naming the field and its range.
  void validate(const model::RobotModel& model) const;
};

/// Duration of a joint-space quintic from `from` to `to` whose peak speed (1.875 |dq| / T) stays within
/// config.joint_speed_fraction of every joint's velocity limit, and at least config.min_move_duration_s.
double joint_move_duration(const model::RobotModel& model, const CalibrationTaskConfig& config, const JointVector& from,
                           const JointVector& to);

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
  /// Simulated time the whole run will take from the start configuration (for progress bars).
  double planned_duration_s() const { return planned_duration_s_; }

 private:
  void plan_next(double t_s);

  const model::RobotModel* model_ = nullptr;
  CalibrationTaskConfig config_;
  control::ApproachController approach_;
  std::unique_ptr<sensing::CalibrationAccumulator> accumulator_;
  std::vector<JointVector> order_;
  std::size_t next_ = 0;
  enum class Stage { moving, sampling } stage_ = Stage::moving;
  double stage_end_s_ = 0.0;
  int samples_ = 0;
  bool finished_ = false;
  double planned_duration_s_ = 0.0;
  RobotCommand command_;
};

}  // namespace hfpc::task
