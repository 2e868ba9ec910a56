// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hybrid impedance controller (report section 2.6, eq. 8) over the operational-space inner loop of eq. 18 with the
// internal-motion null-space command of section 3.2.1. Lifecycle as ros2_control: configure / activate / update /
// deactivate. update() never allocates, locks, logs or throws.
//
// DoF order everywhere: x = [r_x, r_y, r_z, psi, theta, phi] of E in {ws} (eq. 1).
// Force feedback F (eq. 8) is the wrench of the hand on the environment in the coordinates dual to x:
// F = [f_ws; T(Phi)' tau_E,ws] (so F' xdot is power). Pressing down on the table gives F_z < 0; a force set point
// pressing `p` N down is F_z,des = -p (see model/robot_io.hpp).
#include <array>
#include <cstdint>
#include <limits>
#include <memory>

#include "control/contact_stiffness.hpp"
#include "control/disturbance_observer.hpp"
#include "control/filters.hpp"
#include "control/operational_space.hpp"
#include "control/oscillation_monitor.hpp"
#include "control/output_limits.hpp"
#include "control/status.hpp"
#include "control/trajectory.hpp"
#include "model/bound.hpp"
#include "model/hand_frames.hpp"
#include "model/robot_io.hpp"

namespace hfpc::control {

using DofMask = std::array<bool, 6>;

/// gamma_0 of eq. 18 (report 3.2.1), through Khatib's dynamically consistent projector either way.
/// elbow_height_roll: the report's link-4 height and link-5 phi (internal_motion_torque); joint_posture: the joint
/// posture at activation (joint_posture_torque).
enum class NullSpaceTask { elbow_height_roll, joint_posture };
const char* to_string(NullSpaceTask task);
/// Throws std::invalid_argument on anything but the two names.
NullSpaceTask null_space_task_from_string(const std::string& name);

/// Gains of eq. 8 (the report's ratios K/M, B/M) and of the internal motion; filtered at run time.
struct HybridGains {
  Vector6 stiffness = Vector6::Constant(450.0);     ///< K (1/s^2) of position/attitude laws
  Vector6 damping = Vector6::Constant(30.0);        ///< B (1/s)
  Vector6 force_gain = Vector6::Constant(1.0);      ///< K_f (1/kg)
  Vector6 force_damping = Vector6::Constant(30.0);  ///< B_f (1/s)
  /// K_i (1/(kg s)): integral of F_des - F added to the force law (docs/control.md, "Integral action"); 0 = eq. 8.
  Vector6 force_integral_gain = Vector6::Constant(3.0);
  InternalMotionGains internal_motion{};  ///< NullSpaceTask::elbow_height_roll
  JointPostureGains joint_posture{};      ///< NullSpaceTask::joint_posture
  void validate() const;
};

struct HybridControllerConfig {
  std::string sensor_frame = model::kDefaultSensorFrame;
  std::string palm_frame = model::kDefaultContactFrame;
  /// The null-space task's frames (report section 3.2.1, an arm file's frames.elbow_height and
  /// frames.elbow_attitude); empty: the bodies of joints 4 and 5.
  std::string link4_frame;
  std::string link5_frame;
  Vector3 p_ws_b_m = Vector3(-0.7, 0.0, 0.075);                          ///< table origin W in {b} (report §4.3.1)
  DofMask force_controlled = {false, false, true, false, false, false};  ///< default: z force-controlled
  /// -F feedback in the position laws of eq. 8 (report: x, y). Off by default: see docs/control.md.
  DofMask position_force_feedback = {false, false, false, false, false, false};
  HybridGains gains{};
  NullSpaceTask null_space = NullSpaceTask::elbow_height_roll;
  /// Link-4 height set point = z_ee (b) + offset; NaN takes the offset at activation.
  double link4_height_offset_m = std::numeric_limits<double>::quiet_NaN();
  /// Link-5 ZYZ phi set point; the report uses 0 (comfortable in its set-up); NaN holds the value at activation.
  double link5_phi_des_rad = std::numeric_limits<double>::quiet_NaN();
  double gain_time_constant_s = 0.05;  ///< first-order filter of gain changes
  /// Anti-windup: |a_I| of the force integral is clamped to this (m/s^2; times Lambda_z ~ 1.2 kg gives N).
  double force_integral_limit_m_s2 = 2.0;
  double selection_switch_time_s = 0.3;  ///< blend time of a force <-> position switch
  double velocity_smoothing_time_constant_s = kVelocitySmoothingTimeConstant_s;  ///< report 6.1.2 (filters.hpp)
  double min_abs_sin_theta = 0.1;  ///< ZYZ singularity threshold on R_ws_ee
  /// The range configure() accepts (and the key controller.min_abs_sin_theta takes).
  static constexpr Bound kMinAbsSinTheta{.lo = 0.0, .hi = 1.0, .lo_open = true, .hi_open = true};
  double min_lambda_eigenvalue = 1e-3;       ///< on the eigenvalues of J_S B^-1 J_S'
  double max_torque_rate_Nm_per_s = 1000.0;  ///< 1 Nm per ms
  double hold_damping_Nms_per_rad = 5.0;     ///< joint damping while holding after a fault
  /// Disturbance compensation (docs/control.md, "Residual friction"): the momentum observer's estimate of what
  /// neither the command nor the F/T explains is cancelled on the joints in compensated_joints, each clamped to
  /// +-compensation_limit_Nm. K_o = 0: off.
  double observer_gain_per_s = 0.0;
  std::array<bool, kNumJoints> compensated_joints = {false, false, false, false, true, true, true};
  double compensation_limit_Nm = 1.0;
  /// Cycles between a command and the cycle it acts in (FRI: the command answering measurement k acts from
  /// k + 1): the observer pairs each momentum change with the command that caused it ([0, 3]).
  int observer_command_delay_cycles = 1;
  /// Stiffness scheduling (docs/control.md): on a contact stiffer than design_stiffness_N_m the z force gains K_f,
  /// K_i are scaled by design / estimate (down to min_force_gain_scale), so that K_f k, the force loop's
  /// bandwidth, stays what the gains were designed for. The estimate runs while z is fully force-controlled.
  bool stiffness_scheduling = false;
  double design_stiffness_N_m = 600.0;
  double min_force_gain_scale = 0.05;
  ContactStiffnessConfig stiffness_estimator{};
  /// Damping against a limit cycle (docs/control.md): B_f along z moves towards oscillation_force_damping_per_s
  /// with the monitor's level times the gain scale while the fast part of the z force error oscillates (runs with
  /// stiffness_scheduling; monitor threshold 0 or oscillation_force_damping_per_s <= B_f: no change).
  double oscillation_force_damping_per_s = 0.0;
  OscillationMonitorConfig oscillation_monitor{};
  void validate() const;
};

struct HybridStatus {
  ControlReason reason = ControlReason::not_configured;
  Vector6 x_ws = Vector6::Zero();
  Vector6 xdot_ws = Vector6::Zero();
  Vector6 x_ref_ws = Vector6::Zero();
  Vector6 xdot_ref_ws = Vector6::Zero();
  Vector6 a_cmd_ws = Vector6::Zero();
  Vector6 force_ws = Vector6::Zero();             ///< F (hand on environment, dual coordinates)
  Vector6 force_ref_ws = Vector6::Zero();         ///< F_des
  Vector6 force_error_ws = Vector6::Zero();       ///< F_des - F
  Vector6 force_weight = Vector6::Zero();         ///< 1 = force law, 0 = position law, between while switching
  Vector6 force_integral_m_s2 = Vector6::Zero();  ///< a_I = K_i * integral of (F_des - F) dt, clamped
  bool force_integral_enabled = false;
  Vector6 x_im = Vector6::Zero();
  double z_l4_des_m = 0.0;
  double abs_sin_theta = 0.0;
  double min_lambda_eigenvalue =
      0.0;  ///< InnerLoopMatrices::min_eig_lambda_S_inv: exact below the threshold, a bound above
  bool torque_saturated = false;
  bool rate_limited = false;
  JointVector disturbance_Nm = JointVector::Zero();   ///< the observer's estimate
  JointVector compensation_Nm = JointVector::Zero();  ///< what was added to the command
  double contact_stiffness_N_m = 0.0;                 ///< the estimate along z (stiffness scheduling)
  double force_gain_scale = 1.0;                      ///< applied to K_f and K_i along z
  double force_oscillation_rms_N = 0.0;               ///< the monitor's RMS of the fast z force error
  double force_damping_z_per_s = 0.0;                 ///< B_f along z as applied
};

class HybridController {
 public:
  HybridController();
  ~HybridController();
  HybridController(HybridController&&) noexcept;
  HybridController& operator=(HybridController&&) noexcept;

  /// Throws std::invalid_argument / model::ModelError on a bad config or unknown frame names.
  void configure(const model::RobotModel& model, const HybridControllerConfig& config);
  /// Start from the measured state: reference = current pose at zero rate, force reference = measured F.
  /// Refuses (ok = false, reason) near a singularity.
  /// The torque output starts at tau_previous_Nm (what the robot applies now) and moves under the rate limit.
  Outcome activate(const RobotMeasurement& measurement, const Wrench& contact_wrench_s = Wrench::Zero(),
                   const JointVector& tau_previous_Nm = JointVector::Zero());
  /// One cycle: q from the measurement, contact wrench (environment on hand) at S in {s}, as filtered for the
  /// force law (report 6.1.1: 8 Hz). observer_contact_wrench_s, if given, is the same wrench unfiltered, for the
  /// disturbance observer (docs/control.md, "Two F/T paths").
  const RobotCommand& update(double t_s, double dt_s, const RobotMeasurement& measurement,
                             const Wrench& contact_wrench_s, const Wrench* observer_contact_wrench_s = nullptr);
  void deactivate();
  bool active() const { return active_; }
  /// Take the cycle terms from another route (tests/support/kdl_cycle_terms.hpp: KDL's solvers) instead of this
  /// library's recursions: the whole-cycle cross-check and the benchmark's side-by-side route. Kept across configure().
  void set_cycle_terms_source(const model::CycleTermsSource& source) { terms_source_ = source; }

  /// Re-plan the pose reference (quintic from the current reference state) to x_goal_ws = [r; ZYZ].
  void set_pose_target(double t_s, const Vector6& x_goal_ws, double duration_s);
  /// Re-plan the force reference (cubic) to F_des in dual coordinates (hand on environment).
  void set_force_target(double t_s, const Vector6& force_goal_ws, double duration_s);
  /// Convenience: press `pressing_force_N` (> 0 pushes down) along z_ws.
  void set_pressing_force(double t_s, double pressing_force_N, double duration_s);
  /// New gain targets; reached through a first-order filter.
  void set_gains(const HybridGains& gains);
  /// New force selection; blended bumplessly over selection_switch_time_s.
  void set_force_selection(const DofMask& force_controlled);
  /// Integral action of the force law on / off. Switching on starts the integral at zero (bumpless: the command does
  /// not jump); switching off clears it. It only integrates on DoFs fully under force control (weight 1) while the
  /// torque is neither saturated nor rate limited (anti-windup). The task switches it on as the hand moves in to
  /// touch, with a low clamp, and raises the clamp once contact is detected.
  void set_force_integral(bool enabled);
  /// The anti-windup clamp from now on (m/s^2; configure() and activate() start at force_integral_limit_m_s2).
  void set_force_integral_limit(double limit_m_s2);

  const HybridStatus& status() const { return status_; }
  const HybridControllerConfig& config() const { return config_; }
  /// The operational-space terms of the last cycle (for tests and logging).
  const InnerLoopMatrices& inner_loop() const { return matrices_; }
  const OperationalState& operational_state() const { return op_; }

 private:
  struct Model;
  bool compute_terms(const JointVector& q, const JointVector& qd);
  const RobotCommand& hold(double dt_s, const JointVector& qd, ControlReason reason);
  /// gamma_0 of the configured null-space task; z_l4_des: the elbow task's link-4 height set point (status).
  JointVector null_space_torque(const JointVector& q, const JointVector& qd, double& z_l4_des);
  /// The run-time gain changes and the selection blend, one cycle of their first-order filters.
  void filter_gains(double dt_s);
  /// Eq. 8 on every DoF, both laws blended by the selection weight, with the integral force action and the
  /// stiffness scheduling (its gain scale out).
  Vector6 commanded_acceleration(const Vector6& force_ws, const Vector6& force_error, double dt_s,
                                 double& force_gain_scale);
  /// The momentum observer's joint torque to cancel (its estimate out), faded in with z under force control.
  JointVector disturbance_compensation(const JointVector& qd, const Wrench& w_S_b,
                                       const Wrench* observer_contact_wrench_s, double dt_s,
                                       JointVector& disturbance_Nm);
  void publish_status(const Vector6& a_cmd, const Vector6& force_ws, const Vector6& force_ref,
                      const Vector6& force_error, double z_l4_des, const OutputLimitFlags& flags,
                      const JointVector& disturbance_Nm, const JointVector& compensation_Nm, double force_gain_scale);

  std::unique_ptr<Model> m_;
  model::CycleTermsSource terms_source_{};
  HybridControllerConfig config_;
  bool active_ = false;
  HybridGains gains_;
  HybridGains gains_target_;
  Vector6 force_weight_ = Vector6::Zero();
  Vector6 force_weight_target_ = Vector6::Zero();
  Vector6 force_integral_m_s2_ = Vector6::Zero();
  double force_integral_limit_m_s2_ = 0.0;
  bool force_integral_enabled_ = false;
  double l4_offset_m_ = 0.0;
  double l5_phi_des_rad_ = 0.0;
  JointVector q_posture_ref_rad_ = JointVector::Zero();  ///< joint_posture's q_ref: q at activation
  ExponentialRateEstimator<kNumJoints> rates_;
  QuinticTrajectory<6> pose_traj_;
  CubicTrajectory<6> force_traj_;
  ReferenceSample<6> ref_;
  OperationalState op_;
  InnerLoopMatrices matrices_;
  InternalMotionState im_;
  TorqueLimiter limiter_;
  MomentumObserver observer_;
  std::array<JointVector, 4> recent_commands_Nm_{};  ///< ring of the last commands, newest at recent_head_
  std::size_t recent_head_ = 0;
  ContactStiffnessEstimator stiffness_;
  OscillationMonitor oscillation_;
  HybridStatus status_;
  RobotCommand command_;
  double last_t_s_ = 0.0;
};

}  // namespace hfpc::control
