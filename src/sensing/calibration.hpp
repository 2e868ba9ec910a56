#pragma once
// The calibration procedure without a simulator or robot (report section 4.3): a default set of still poses,
// gravity in {s} from q, and an accumulator that averages the raw readings of each pose and identifies the
// payload. The caller (e.g. `hfpc calibrate`) moves the robot to each pose, waits until it is still, feeds
// samples, and writes the result (io/calibration_file.hpp). Configuration-time code.
#include <string>
#include <vector>

#include "model/kinematics.hpp"
#include "sensing/identification.hpp"

namespace hfpc::sensing {

inline constexpr int kDefaultCalibrationPoseCount = 60;  // report section 4.3.1

/// Built-in pose set: 60 joint configurations from a low-discrepancy (Roberts R_4) sequence over the elbow and
/// the three wrist joints (a3, a4, a5, a6 in [-1, 1], [-2.6, 2.6], [-1.6, 1.6], [-2.6, 2.6] rad; a1 = a2 = e1 = 0:
/// upper arm vertical). Every pose is inside the joint limits with >= 0.37 rad margin, the hand stays above
/// z_b = 0.55 m away from the upper arm, and the sensor axis spans tilts up to 149 deg from vertical.
std::vector<JointVector> default_calibration_poses();

/// Joint configurations outside [min + margin, max - margin]: returns the index of the first one, or -1.
int first_pose_outside_limits(const model::RobotModel& model, const std::vector<JointVector>& poses, double margin_rad);

/// Gravity in the sensor frame at q: g_s = R_b_s(q)^T g_b.
Vector3 gravity_in_frame(const model::RobotModel& model, model::RobotData& data, model::FrameId frame,
                         const JointVector& q_rad);

class CalibrationAccumulator {
 public:
  explicit CalibrationAccumulator(const model::RobotModel& model, const std::string& sensor_frame = "ft_sensor");

  /// Start a still pose at joint configuration q (gravity in {s} from forward kinematics).
  void begin_pose(const JointVector& q_rad);
  /// Start a still pose with gravity in {s} given directly (e.g. from a real robot's log).
  void begin_pose_with_gravity(const Vector3& gravity_s);
  /// One raw reading of the current pose.
  void add_sample(const Wrench& ft_raw_s);
  /// Close the current pose: stores the mean reading. Throws std::logic_error without begin_pose or samples.
  void end_pose();
  /// A pose whose reading is already averaged.
  void add_pose(const Vector3& gravity_s, const Wrench& mean_ft_raw_s);

  const std::vector<PoseSample>& poses() const { return poses_; }
  int samples_in_current_pose() const { return sample_count_; }
  void clear();

  IdentificationResult identify(const IdentificationOptions& options = {}) const;

 private:
  const model::RobotModel* model_;
  model::RobotData data_;
  model::FrameId sensor_id_;
  std::vector<PoseSample> poses_;
  bool pose_open_ = false;
  Vector3 current_gravity_s_ = Vector3::Zero();
  Wrench sum_ = Wrench::Zero();
  int sample_count_ = 0;
};

}  // namespace hfpc::sensing
