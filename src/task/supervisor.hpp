// SPDX-License-Identifier: Apache-2.0
#pragma once
// The safety supervisor (issue 7): one allocation-free check per control cycle of the measurement, the task's
// status and the command about to be sent, against the safety limits (contact force, joint torque and torque
// rate, joint position margins, joint velocities, a workspace box of the palm in {ws}, the ZYZ singularity and a
// near-singular Lambda as the controller reports them) and the health of the signals (non-finite or stale joint
// and F/T data, missed or late cycles). It only judges: the caller reacts to a fault (ContactTask::
// request_safe_stop). filter_ft() and filter_q() reject single-sample F/T outliers and encoder glitches before
// the task sees the reading.
//
// Per cycle:  raw = robot.measure();  m = raw;  m.ft_raw_s = supervisor.filter_ft(raw.ft_raw_s);
//             m.q_msr_rad = supervisor.filter_q(raw.q_msr_rad);
//             cmd = task.update(t, dt, m);  verdict = supervisor.check(t, dt, raw, task.status(), cmd);
// check() sees the raw reading (so NaN and stale F/T data are reported), the task only the filtered one.
#include <cstdint>
#include <memory>

#include "control/status.hpp"
#include "model/bound.hpp"
#include "model/collision_geometry.hpp"
#include "model/kinematics.hpp"
#include "model/robot_io.hpp"
#include "model/robot_model.hpp"
#include "task/contact_task.hpp"

namespace hfpc::task {

enum class FaultCode {
  none,
  contact_force,          ///< compensated contact force above max(factor x set point, floor)
  joint_torque,           ///< measured joint torque above the fraction of the model's torque limit
  robot_saturation,       ///< the robot clipped the last command at a torque limit
  torque_rate,            ///< the commanded torque changes faster than the allowed rate
  joint_position,         ///< a joint closer to its position limit than the margin
  joint_velocity,         ///< a joint rate estimate above the fraction of the model's velocity limit
  workspace,              ///< the palm E left the workspace box in {ws}
  zyz_singularity,        ///< the controller reports the ZYZ singularity (sin theta ~ 0)
  lambda_singular,        ///< the controller reports a near-singular Lambda
  controller_non_finite,  ///< the controller reports NaN/inf in its inputs or output
  non_finite_joint,       ///< NaN/inf in q_msr or tau_msr
  non_finite_ft,          ///< NaN/inf in the raw F/T reading
  non_finite_command,     ///< NaN/inf in the command about to be sent
  stale_ft,               ///< the raw F/T reading repeated bit for bit for ft_stale_s
  stale_joint,            ///< the measurement's cycle counter or time stamp did not advance
  watchdog,               ///< a gap of more than watchdog_factor x dt between time stamps (missed or late cycle)
  link_clearance,         ///< a link, the wrist or the sensor closer to the believed table than link_clearance_min_m
  robot_not_commanding,   ///< the robot no longer applies the command (FRI: left command mode, quality below BAD)
};

const char* to_string(FaultCode code);

struct SupervisorVerdict {
  FaultCode code = FaultCode::none;
  const char* reason = "ok";  ///< static string: never freed, safe to keep
  int joint = -1;             ///< the joint concerned, or -1
  double value = 0.0;         ///< the offending value (N, Nm, Nm/s, rad, rad/s, m or s)
  double limit = 0.0;         ///< the limit it crossed, same unit
  bool ok() const { return code == FaultCode::none; }
};

struct SupervisorConfig {
  /// Contact force limit: max(contact_force_factor x set point, contact_force_floor_N); the set point is
  /// TaskStatus::pressing_force_ref_N, where it is NaN the floor alone applies. The force checked is the larger
  /// of |pressing force| and the norm of the compensated contact force.
  double contact_force_factor = 3.0;
  double contact_force_floor_N = 15.0;
  /// |tau_msr| above this fraction of the model's torque limit trips.
  double torque_limit_fraction = 0.95;
  /// The robot's torque saturation flag trips.
  bool abort_on_robot_saturation = true;
  /// |d tau_add_i / dt| above this trips; <= 0: off. Above the controllers' own rate limiter (1000 Nm/s,
  /// control/output_limits.hpp), so it trips only when a torque jump gets past the limiter.
  double torque_rate_limit_Nm_per_s = 1500.0;
  /// Joints must stay this far inside their position limits.
  double joint_position_margin_rad = 0.035;
  /// |qd estimate| above this fraction of the model's velocity limit trips.
  double velocity_limit_fraction = 0.9;
  /// Workspace box of the palm E in {ws} (the table frame), m.
  Vector3 workspace_min_ws_m = Vector3(-0.45, -0.6, -0.05);
  Vector3 workspace_max_ws_m = Vector3(0.75, 0.6, 1.0);
  /// Check the box only once the hybrid phases begin (the approach starts wherever the robot is).
  bool workspace_after_approach_only = true;
  /// Stale F/T: the raw reading bit-identical for this long, i.e. in ceil(ft_stale_s / dt) consecutive cycles
  /// (stale_ft_readings(), at least 2; 5 at 3 ms). A noisy sensor never repeats exactly; set 0 (off) for a
  /// noise-free or quantised sensor.
  double ft_stale_s = 0.015;
  /// Watchdog: a time stamp gap above watchdog_factor x dt is a missed or late cycle.
  double watchdog_factor = 1.5;
  /// filter_ft: a sample whose force (torque) differs from the last accepted one by more than this is an
  /// outlier and replaced by the last accepted sample; a second sample in a row near the outlier is accepted.
  double ft_spike_force_N = 5.0;
  double ft_spike_torque_Nm = 0.5;
  /// filter_q: a joint reading farther than this from its linear prediction 2 q[k-1] - q[k-2] is a glitch and
  /// replaced by the prediction, unless the previous sample was replaced already (then it is accepted). 5e-4 rad
  /// is an acceleration error of 55 rad/s^2 at 3 ms.
  double q_glitch_rad = 5e-4;
  /// Links 1-5, the wrist, the flange and the F/T sensor (model::LinkCapsule::measured(); the hand, the tool, is
  /// not checked) must stay this far from the believed table, computed every cycle from the measured q and the
  /// model's capsules (capsule-to-box distances); 0: off.
  double link_clearance_min_m = 0.02;
  /// The arm's capsules (an arm file's link_capsules); none by default, and then no link is checked.
  model::LinkCapsules link_capsules{};
  /// The table as the controller believes it, a box in {b} (its top at the believed height p_ws.z); the caller
  /// sets it from the world's table layout. Default: sim::TableConfig's defaults.
  model::AlignedBox table_b_m{Vector3(-0.95, -0.6, 0.035), Vector3(-0.2, 0.6, 0.075)};

  // The ranges validate() checks (and the scenario keys supervisor.* take: app/scenario_params_supervisor.cpp).
  static constexpr Bound kContactForceFactor{.lo = 1.0, .hi = 100.0, .unit = "x set point"};
  static constexpr Bound kContactForceFloor{.lo = 0.1, .hi = 200.0, .unit = "N"};
  static constexpr Bound kTorqueLimitFraction{.lo = 0.1, .hi = 1.0};
  static constexpr Bound kJointPositionMargin{.lo = 0.0, .hi = 0.5, .hi_open = true, .unit = "rad"};
  static constexpr Bound kVelocityLimitFraction{.lo = 0.05, .hi = 1.0};
  static constexpr Bound kWorkspace{.lo = -2.0, .hi = 2.0, .unit = "m"};  ///< each axis; max above min
  static constexpr Bound kFtStale{.lo = 0.0, .hi = 10.0, .unit = "s (0: off)"};
  static constexpr Bound kWatchdogFactor{.lo = 1.05, .hi = 100.0, .unit = "x control period"};
  static constexpr Bound kFtSpikeForce{.lo = 0.1, .hi = 1000.0, .unit = "N"};
  static constexpr Bound kQGlitch{.lo = 1e-6, .hi = 0.5, .unit = "rad"};
  static constexpr Bound kLinkClearanceMin{.lo = 0.0, .hi = 0.5, .unit = "m (0: off)"};

  /// Throws std::invalid_argument naming the field and its range.
  void validate() const;
};

/// The bit-identical readings in a row that are stale at control period dt_s: ceil(ft_stale_s / dt_s) (a relative
/// 1e-9 below an integer counts as it), at least 2; 0 when the check is off.
int stale_ft_readings(double ft_stale_s, double dt_s);

class Supervisor {
 public:
  /// Configuration time: validates and takes the limits from the model. The model outlives the supervisor.
  void configure(const model::RobotModel& model, const SupervisorConfig& config);
  /// Forget the history (first cycle, stale counters, spike filter, latched fault).
  void reset();
  /// One cycle's verdict. Allocation-free, never throws. The first fault is latched (first_fault()).
  SupervisorVerdict check(double t_s, double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                          const RobotCommand& command);
  /// Single-sample outlier rejection of the raw F/T reading; non-finite samples are never accepted.
  const Wrench& filter_ft(const Wrench& raw_s);
  /// Number of samples filter_ft replaced.
  std::uint64_t rejected_ft_samples() const { return rejected_ft_samples_; }
  /// Single-cycle encoder glitch rejection of q_msr (see SupervisorConfig::q_glitch_rad); a non-finite reading is
  /// replaced by the prediction too. Allocation-free.
  const JointVector& filter_q(const JointVector& q_msr_rad);
  std::uint64_t rejected_q_samples() const { return rejected_q_samples_; }

  /// The smallest clearance of the checked capsules to the believed table at the last check (m; +inf before any, or
  /// when the check is off) and the index into SupervisorConfig::link_capsules of that link (-1).
  double link_clearance_m() const { return link_clearance_m_; }
  int closest_link() const { return closest_link_; }

  bool faulted() const { return !first_fault_.ok(); }
  const SupervisorVerdict& first_fault() const { return first_fault_; }
  /// Time (t_s of check) of the first fault; NaN before.
  double first_fault_time_s() const { return first_fault_time_s_; }
  const SupervisorConfig& config() const { return config_; }

 private:
  SupervisorVerdict evaluate(double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                             const RobotCommand& command) const;
  /// The signals: the robot commanding, finite readings and command, fresh joint and F/T samples, the watchdog.
  SupervisorVerdict check_signals(double dt_s, const RobotMeasurement& raw, const RobotCommand& command) const;
  /// The joints: torque, saturation, torque rate, position margin, velocity.
  SupervisorVerdict check_joints(double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                                 const RobotCommand& command) const;
  void remember(const RobotMeasurement& raw, const RobotCommand& command);
  void update_link_clearance(const JointVector& q_rad, double table_height_error_m);

  const model::RobotModel* model_ = nullptr;
  SupervisorConfig config_;
  bool have_previous_ = false;
  std::uint64_t previous_cycle_ = 0;
  double previous_time_s_ = 0.0;
  Wrench previous_ft_ = Wrench::Zero();
  JointVector previous_tau_add_Nm_ = JointVector::Zero();
  int ft_repeat_count_ = 0;

  bool ft_started_ = false;
  bool ft_pending_outlier_ = false;
  Wrench ft_accepted_ = Wrench::Zero();
  Wrench ft_outlier_ = Wrench::Zero();
  std::uint64_t rejected_ft_samples_ = 0;

  int q_history_ = 0;  ///< accepted samples so far, up to 2
  bool q_previous_rejected_ = false;
  JointVector q_last_rad_ = JointVector::Zero(), q_before_last_rad_ = JointVector::Zero();
  std::uint64_t rejected_q_samples_ = 0;

  std::unique_ptr<model::RobotData> data_;
  std::array<model::FrameId, model::kNumLinkCapsules> capsule_frame_{};
  std::array<const char*, model::kNumLinkCapsules> clearance_reason_{};
  double link_clearance_m_ = 0.0;
  int closest_link_ = -1;

  SupervisorVerdict first_fault_;
  double first_fault_time_s_ = 0.0;
};

}  // namespace hfpc::task
