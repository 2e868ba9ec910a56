// SPDX-License-Identifier: Apache-2.0
#pragma once
// The calibration procedure without a simulator or robot (report section 4.3): the report's set of 60 still
// poses, a D-optimal choice of a few poses, gravity in {s} from q, and an accumulator that averages the raw
// readings of each pose and identifies the payload. The caller (e.g. `hfpc calibrate`) moves the robot to each pose,
// waits until it is still, feeds samples, and writes the result (io/calibration_file.hpp). Configuration-time code.
#include <string>
#include <vector>

#include "model/arm_description.hpp"
#include "model/kinematics.hpp"
#include "sensing/identification.hpp"

namespace hfpc::sensing {

inline constexpr int kDefaultCalibrationPoseCount = 60;  // report section 4.3.1
inline constexpr int kDefaultOptimalPoseCount = 8;

/// Which still poses a calibration run visits.
enum class CalibrationPoseSet {
  optimal,   ///< d_optimal_calibration_poses(): a few poses chosen for information
  report60,  ///< default_calibration_poses(): the report's 60-pose set (a prefix of it for fewer poses)
};
/// Parse "optimal" | "report60"; throws std::invalid_argument naming the allowed values.
CalibrationPoseSet calibration_pose_set_from_string(const std::string& name);
const char* to_string(CalibrationPoseSet set);

/// The frames calibration_pose_candidates() keeps clear; an empty elbow frame is the body of joint 4.
struct CalibrationCandidateFrames {
  std::string sensor = model::kDefaultSensorFrame;
  std::string contact = model::kDefaultContactFrame;
  std::string elbow;
};

/// Built-in pose set: 60 joint configurations from a low-discrepancy (Roberts R_4) sequence over the elbow and
/// the three wrist joints (a3, a4, a5, a6 in [-1, 1], [-2.6, 2.6], [-1.6, 1.6], [-2.6, 2.6] rad; a1 = a2 = e1 = 0:
/// upper arm vertical). Every pose is inside the joint limits with >= 0.37 rad margin, the hand stays above
/// z_b = 0.55 m away from the upper arm, and the sensor axis spans tilts up to 149 deg from vertical.
std::vector<JointVector> default_calibration_poses();

/// Candidates for the optimal choice: the arm's grid (model::ArmDescription::calibration, an arm file's
/// calibration.centre_rad, step_rad, steps; the LWR4+'s: a3 +-1.2 rad step 0.3, a4 +-2.4 step 0.6, a5 +-1.8 step
/// 0.3, a6 +-2.4 step 0.6 with a1 = a2 = e1 = 0, the upper arm vertical), kept where every joint is >= 0.25 rad
/// inside its limits, the hand (S, E and the point 0.31 m along z_s) is above z_b = 0.35 m and 0.15 m clear of the
/// upper arm (the base to the elbow frame).
std::vector<JointVector> calibration_pose_candidates(const model::RobotModel& model,
                                                     const model::CalibrationPoseGrid& grid,
                                                     const CalibrationCandidateFrames& frames = {});

/// Information matrix H(g_s)^T H(g_s) of one still pose; H_n^T H_n is the sum over the poses (report 4.3).
using PayloadInformation = Eigen::Matrix<double, kNumPayloadParameters, kNumPayloadParameters>;
PayloadInformation pose_information(const Vector3& gravity_s);
/// log det of a positive definite information matrix (LDLT).
double information_log_det(const PayloadInformation& information);

/// log det(H_n^T H_n + ridge I) of the stacked regressor of the poses' gravity directions in {s} (report 4.3).
/// The ridge keeps rank-deficient sets comparable: 1e-6 against entries of order |g|^2 n.
double calibration_information_log_det(const model::RobotModel& model, const std::vector<JointVector>& poses_rad,
                                       const std::string& sensor_frame = model::kDefaultSensorFrame,
                                       double ridge = 1e-6);

/// D-optimal design: starts from `first_rad` and adds, `count - 1` times, the candidate (not yet chosen) that
/// maximises log det(H_n^T H_n + 1e-6 I) of all poses so far (greedy), then exchanges chosen poses (never the
/// first) for candidates while that raises log det (Fedorov's exchange). Deterministic; returns `count` poses with
/// `first_rad` first. Throws std::invalid_argument when count < 1 or there are fewer candidates than needed.
std::vector<JointVector> d_optimal_calibration_poses(const model::RobotModel& model, const JointVector& first_rad,
                                                     int count, const std::vector<JointVector>& candidates_rad,
                                                     const std::string& sensor_frame = model::kDefaultSensorFrame);

/// The pose set of a calibration run: `count` optimal poses from the grid's home pose over
/// calibration_pose_candidates(model, grid), or the first `count` of default_calibration_poses().
std::vector<JointVector> calibration_poses(const model::RobotModel& model, const model::CalibrationPoseGrid& grid,
                                           CalibrationPoseSet set, int count);

/// Joint configurations outside [min + margin, max - margin]: returns the index of the first one, or -1.
int first_pose_outside_limits(const model::RobotModel& model, const std::vector<JointVector>& poses, double margin_rad);

/// Gravity in the sensor frame at q: g_s = R_b_s(q)^T g_b.
Vector3 gravity_in_frame(const model::RobotModel& model, model::RobotData& data, model::FrameId frame,
                         const JointVector& q_rad);

class CalibrationAccumulator {
 public:
  explicit CalibrationAccumulator(const model::RobotModel& model,
                                  const std::string& sensor_frame = model::kDefaultSensorFrame);

  /// Start a still pose at joint configuration q (gravity in {s} from forward kinematics).
  void begin_pose(const JointVector& q_rad);
  /// Start a still pose with gravity in {s} given directly (e.g. from a real robot's log).
  void begin_pose_with_gravity(const Vector3& gravity_s);
  /// One raw reading of the current pose.
  void add_sample(const Wrench& ft_raw_s);
  /// One raw reading with the joint configuration it was taken at: the pose's gravity becomes the mean of g_s(q)
  /// over its samples (an arm still creeping against friction does not bias it). Allocation-free. Use either
  /// this or add_sample(ft) within one pose.
  void add_sample(const Wrench& ft_raw_s, const JointVector& q_rad);
  /// Close the current pose: stores the mean reading. Throws std::logic_error without begin_pose or samples, or
  /// when only some samples of the pose came with q.
  void end_pose();
  /// A pose whose reading is already averaged.
  void add_pose(const Vector3& gravity_s, const Wrench& mean_ft_raw_s);

  const std::vector<PoseSample>& poses() const { return poses_; }
  /// Room for n poses, so that end_pose() does not allocate during a run.
  void reserve(std::size_t n) { poses_.reserve(n); }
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
  Vector3 gravity_sum_s_ = Vector3::Zero();
  int gravity_count_ = 0;
};

}  // namespace hfpc::sensing
