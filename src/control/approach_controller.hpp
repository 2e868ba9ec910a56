// SPDX-License-Identifier: Apache-2.0
#pragma once
// Approach controller of report section 5: IK to a Cartesian goal of E (configuration time), quintic joint
// trajectory, joint-space computed torque tau = C qd + B (qdd_d + K_d e_dot + K_p e) (gravity by the robot).
// update() never allocates, locks, logs or throws.
#include <memory>
#include <string>

#include "control/filters.hpp"
#include "control/output_limits.hpp"
#include "control/status.hpp"
#include "control/trajectory.hpp"
#include "model/bound.hpp"
#include "model/hand_frames.hpp"
#include "model/kinematics.hpp"
#include "model/robot_io.hpp"
#include "model/table_frame.hpp"

namespace hfpc::control {

struct ApproachControllerConfig {
  std::string palm_frame = model::kDefaultContactFrame;
  Vector3 p_ws_b_m = Vector3(-0.7, 0.0, 0.075);
  double k_p = 700.0;  ///< 1/s^2 (the authors' public ROS package (2017))
  double k_d = 30.0;   ///< 1/s
  /// The ranges validate() accepts (and the keys controller.approach.* take).
  static constexpr Bound kKp{.lo = 0.0, .hi = 1e5, .lo_open = true, .unit = "1/s^2"};
  static constexpr Bound kKd{.lo = 0.0, .hi = 1e4, .lo_open = true, .unit = "1/s"};
  double velocity_smoothing_time_constant_s = kVelocitySmoothingTimeConstant_s;  ///< report 6.1.2 (filters.hpp)
  double max_torque_rate_Nm_per_s = 1000.0;
  double joint_limit_margin_rad = 0.05;  ///< IK solutions closer than this to a limit are rejected
  double velocity_limit_fraction = 0.8;  ///< peak planned joint speed must stay below this share of the limit
  int ik_seeds = 8;                      ///< seeds tried (the current q first)
  double ik_position_tolerance_m = 1e-5;
  double ik_orientation_tolerance_rad = 1e-4;
  void validate() const;
};

struct ApproachStatus {
  ControlReason reason = ControlReason::not_configured;
  JointVector q_ref_rad = JointVector::Zero();
  JointVector qd_ref_rad_s = JointVector::Zero();
  JointVector q_error_rad = JointVector::Zero();
  bool torque_saturated = false;
  bool rate_limited = false;
  bool trajectory_done = true;
};

/// Result of an IK solve.
struct IkSolution {
  Outcome outcome;
  JointVector q_rad = JointVector::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

/// IK of E to T_b_ee_goal by damped least squares on this library's kinematics, seeded at q_seed and then at
/// deterministic perturbations; solutions within margin of a joint limit are rejected. Configuration-time (allocates).
IkSolution solve_ik(const model::RobotModel& model, const Pose& T_b_ee_goal, const JointVector& q_seed,
                    const ApproachControllerConfig& config);

class ApproachController {
 public:
  ApproachController();
  ~ApproachController();
  ApproachController(ApproachController&&) noexcept;
  ApproachController& operator=(ApproachController&&) noexcept;

  void configure(const model::RobotModel& model, const ApproachControllerConfig& config);
  /// Hold the measured q (zero rate). The torque output starts at tau_previous_Nm (the command the robot applies
  /// now, e.g. from the controller before this one) and moves from there under the rate limit: no jump.
  Outcome activate(const RobotMeasurement& measurement, const JointVector& tau_previous_Nm = JointVector::Zero());
  /// Plan to a goal pose of E in {b} (IK, limits, quintic from the current reference). Refused goals leave the
  /// current reference unchanged. Configuration-time (allocates).
  Outcome plan_to(double t_s, const Pose& T_b_ee_goal, double duration_s);
  /// The same with the goal in {ws}.
  Outcome plan_to_ws(double t_s, const Pose& T_ws_ee_goal, double duration_s);
  /// Plan directly in joint space.
  Outcome plan_to_joints(double t_s, const JointVector& q_goal_rad, double duration_s);
  const RobotCommand& update(double t_s, double dt_s, const RobotMeasurement& measurement);
  void deactivate();
  bool active() const { return active_; }

  const ApproachStatus& status() const { return status_; }
  const JointVector& goal_rad() const { return traj_.goal(); }

 private:
  struct Model;
  std::unique_ptr<Model> m_;
  ApproachControllerConfig config_;
  bool active_ = false;
  ExponentialRateEstimator<kNumJoints> rates_;
  QuinticTrajectory<kNumJoints> traj_;
  ReferenceSample<kNumJoints> ref_;
  TorqueLimiter limiter_;
  ApproachStatus status_;
  RobotCommand command_;
};

}  // namespace hfpc::control
