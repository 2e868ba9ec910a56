// SPDX-License-Identifier: Apache-2.0
#pragma once
// One scenario's phase machine (report section 1.2 and 6): it runs the task's steps in order (task_step.hpp,
// docs/task.md): the approach with the joint-space controller to a pre-contact pose above the object, contact with
// the hybrid controller and a small force reference until the compensated F/T signal shows contact, the task
// (force set points, drags: quintic x/y motions while regulating F_z), release, the grasp, retreat, and moves and
// hand steps between. Transitions are automatic (contact detection, trajectory completion, timeouts) and each
// phase change is recorded with its time and reason. A safe stop can be requested at any cycle.
//
// update() allocates nothing: every plan it makes is a polynomial re-plan; the IK of the approach goal is solved
// in start(). Forces are magnitudes pressed onto the surface (positive = pushing down).
#include <limits>
#include <string>
#include <vector>

#include "control/approach_controller.hpp"
#include "control/filters.hpp"
#include "control/hybrid_controller.hpp"
#include "model/kinematics.hpp"
#include "model/table_frame.hpp"
#include "sensing/compensation.hpp"
#include "task/approach_path.hpp"
#include "task/phase.hpp"
#include "task/task_step.hpp"

namespace hfpc::task {

/// hybrid: the report's structure (eq. 8 outer loop, eq. 18 inner loop, Khatib null space) with integral action
/// on the force error from contact on (docs/control.md). report: the report's controller exactly, eq. 8 with its
/// gains (report_force_gain / report_force_damping), no integral, no -F term on x/y. position: the baseline the
/// report argues against, every DoF of the same operational-space controller position-controlled and stiff, z driven
/// to where the force would be right if the world were as believed.
enum class ControlMode { hybrid, report, position };

/// "hybrid" / "report" / "position".
const char* to_string(ControlMode mode);
/// Throws std::invalid_argument on anything but the three names.
ControlMode control_mode_from_string(const std::string& name);

/// The grasp after a drag (report section 6.4, figure 13): with the force released, lift the palm off, move it
/// under position control over the part that sticks out past the edge, close the hand, lift, hold, put the object
/// back and open. The hand's motor is commanded through RobotCommand::hand_closure.
struct GraspConfig {
  bool enabled = false;
  /// Where E goes for the grasp, in {ws}: over the overhang, z the height of the palm surface there.
  Vector3 palm_point_ws_m = Vector3(-0.30, -0.033, 0.004);
  double heading_rad = 1.5707963267948966;  ///< ZYZ psi of the palm-down attitude at the grasp
  double clearance_m = 0.04;                ///< lift-off height after the release, and above the grasp point
  double liftoff_duration_s = 1.0;
  double move_duration_s = 3.0;     ///< to above the grasp point, turning to heading_rad
  double descend_duration_s = 1.5;  ///< down to the grasp point
  /// A guarded descent: it stops where the pressing force reaches this (task.contact.detect_N's cycles), so that a
  /// stiff hand pad is not pressed into the object by the whole position error of the grasp height.
  double descend_force_limit_N = 4.5;
  double closure = 1.0;  ///< motor reference while holding (0 open .. 1 closed)
  double close_s = 2.0;  ///< closing (the hand's rate limit: about 1 s) and settling
  double lift_height_m = 0.10;
  double lift_duration_s = 2.0;
  double hold_s = 3.0;
  /// Putting the object back: down under position control to kPlaceStartHeight_m above the grasp point, then a
  /// guarded move down at this mean speed until the compensated force shows the table (task.contact.detect_N for
  /// task.contact_detect_s), at most kPlaceOvertravel_m below the grasp point.
  double place_speed_m_s = 0.01;
  static constexpr double kPlaceStartHeight_m = 0.015;
  static constexpr double kPlaceOvertravel_m = 0.03;
  /// Opening on the table before the retreat: the closure reference ramps linearly from the measured closure to 0
  /// over this time, z force-controlled at the release force (x, y, attitude held where the table was felt).
  double open_s = 4.0;
  void validate() const;
};

/// Stages of Phase::grasp, in order (TaskStatus::grasp_stage).
enum class GraspStage : std::uint8_t { none, liftoff, move, descend, close, lift, hold, lower, place, open };
const char* to_string(GraspStage stage);

struct ContactTaskConfig {
  ControlMode mode = ControlMode::hybrid;

  /// The steps, run in order (task_step.hpp; validate_steps() gives the rules).
  std::vector<TaskStep> steps;
  /// A contact step's detection: the force above detect_N in contact_detect_cycles() consecutive cycles.
  double contact_detect_s = 0.015;
  double safe_stop_hold_s = 0.3;  ///< hold (position control, damping) before the safe-stop retreat
  GraspConfig grasp{};            ///< the grasp step's (enabled: the steps hold one)
  /// Set by configure() from the steps, for the grasp's place and open stages: the last contact step's detect_N
  /// and ramp_s, the last release step's force_N.
  double contact_detect_N = 0.5;
  double contact_force_ramp_s = 0.3;
  double release_force_N = 0.3;

  double baseline_hand_stiffness_N_m = 1500.0;  ///< position mode: stiffness the controller believes
  double baseline_press_duration_s = 2.0;       ///< position mode: quintic from hover to the pressing depth
  control::HybridGains baseline_gains{};        ///< position mode: gains of all six DoFs
  double report_force_gain = 2.5;               ///< report mode: K_f of eq. 8 (1/kg), report 6.2-6.4
  double report_force_damping = 45.0;           ///< report mode: B_f of eq. 8 (1/s)

  /// Joint rate estimates for compensation (report 6.1.2; control/filters.hpp).
  double velocity_smoothing_time_constant_s = control::kVelocitySmoothingTimeConstant_s;
  /// The report's 8 Hz low-pass in software (docs/control.md, "Two F/T paths"): > 0 filters the F/T reading at the
  /// control rate (1 / control_period_s) before compensation, and the disturbance observer is given the unfiltered
  /// contact wrench. 0: the reading arrives filtered by the sensor box and both use it.
  double ft_filter_cutoff_Hz = 0.0;
  /// The software filter's input: true takes the mean of the cycle's F/T records (RobotMeasurement::ft_cycle_mean_s,
  /// the latest where it is not finite), false the latest record. The observer always gets the latest.
  bool ft_filter_cycle_mean = false;
  double control_period_s = 0.003;  ///< the sample rate of that filter
  control::HybridControllerConfig hybrid{};
  control::ApproachControllerConfig approach{};
  /// Points of the hand in E besides E itself (the open fingers, the hand body) whose height the approach's path
  /// check watches (approach_path.hpp); the app fills them from the hand model. Empty: E alone.
  std::vector<HandPoint> approach_hand_points_ee;

  /// ceil(contact_detect_s / control_period_s) (a relative 1e-9 below an integer counts as it), at least 1: 5 at 3 ms.
  int contact_detect_cycles() const;

  /// Throws std::invalid_argument naming the field and its range.
  void validate() const;
};

/// The pose of E at a move step, palm down (ZYZ (heading, pi/2, 0)), as [r; ZYZ] in {ws}.
Vector6 move_pose_ws(const TaskStep& move);
/// The pre-contact pose of E, the first move's (the approach's goal), as [r; ZYZ] in {ws}, and as a pose in {b}
/// (table frame at config.hybrid.p_ws_b_m).
Vector6 pre_contact_pose_ws(const ContactTaskConfig& config);
Pose pre_contact_pose_b(const ContactTaskConfig& config);

/// A metric window: one force set point held (press) or the drag motion.
struct ForceSegment {
  double setpoint_N = 0.0;
  double t0_s = 0.0;
  double t1_s = 0.0;
};

/// What the task did this cycle, for logs and metrics.
struct TaskStatus {
  Phase phase = Phase::approach;
  Vector6 x_ws = Vector6::Zero();                ///< palm E in {ws}: position and ZYZ
  Vector6 x_ref_ws = Vector6::Zero();            ///< its reference (from the active controller)
  Wrench contact_wrench_ee_ws = Wrench::Zero();  ///< compensated, environment on hand, at E in {ws}
  double pressing_force_N = 0.0;                 ///< compensated force pressed down on the surface
  double pressing_force_ref_N = std::numeric_limits<double>::quiet_NaN();  ///< NaN where force is not controlled
  JointVector qd_estimate_rad_s = JointVector::Zero();
  bool in_window = false;  ///< inside a metric window
  /// Height of the surface the palm touched minus the believed one (task.contact_point_ws_m z), from E at
  /// contact detection; 0 before it (and under position control). The supervisor's believed table follows it.
  double surface_height_error_m = 0.0;
  bool torque_saturated = false;
  control::ControlReason control_reason = control::ControlReason::ok;
  GraspStage grasp_stage = GraspStage::none;
  double hand_closure_cmd = 0.0;  ///< what the task sends to the hand's motor
};

/// The F/T reading the software filter takes (docs/control.md, "Two F/T paths"): the mean of the cycle's records
/// when asked for and finite, the latest record otherwise.
inline const Wrench& software_filter_input(const RobotMeasurement& measurement, bool cycle_mean) {
  return cycle_mean && measurement.ft_cycle_mean_s.allFinite() ? measurement.ft_cycle_mean_s : measurement.ft_raw_s;
}

class ContactTask {
 public:
  /// Configuration time: validates, configures the controllers and the compensator. The model outlives the task.
  void configure(const model::RobotModel& model, const ContactTaskConfig& config,
                 const sensing::PayloadParameters& payload);
  /// Configuration time: solves the IK of the pre-contact pose from the measured q and starts the approach, its
  /// torque output starting from tau_previous_Nm, the command the robot applies now (no torque jump).
  control::Outcome start(double t_s, const RobotMeasurement& measurement,
                         const JointVector& tau_previous_Nm = JointVector::Zero());
  const RobotCommand& update(double t_s, double dt_s, const RobotMeasurement& measurement);
  /// Hold the current pose, relieve the contact force and retreat (supervisor, SIGINT). reason: static string.
  void request_safe_stop(double t_s, const char* reason);

  Phase phase() const { return phase_; }
  /// Done, or the safe stop has finished its retreat.
  bool finished() const { return finished_; }
  bool safe_stopped() const { return safe_stop_reason_ != nullptr; }
  const char* safe_stop_reason() const { return safe_stop_reason_; }
  const TaskStatus& status() const { return status_; }
  const std::vector<PhaseEvent>& events() const { return events_; }
  const std::vector<ForceSegment>& segments() const { return segments_; }
  /// The present step's place in ContactTaskConfig::steps, and when it began.
  std::size_t step_index() const { return step_index_; }
  double step_start_s() const { return step_start_s_; }
  const control::HybridController& hybrid() const { return hybrid_; }
  const control::ApproachController& approach() const { return approach_; }
  /// The approach as start() planned it: straight, or through a waypoint above the pre-contact pose.
  const ApproachPlan& approach_plan() const { return approach_plan_; }
  const sensing::WrenchCompensator& compensator() const { return *compensator_; }

 private:
  /// hybrid and report modes force-control z from contact on; position mode never does.
  bool force_controlled() const { return config_.mode != ControlMode::position; }
  const TaskStep& step() const { return config_.steps[step_index_]; }
  void enter(double t_s, Phase to, const char* reason);
  /// The step after the present one (done after the last), entered with the reason the present one ended.
  void next_step(double t_s, const char* reason);
  void begin_step(double t_s, const char* reason);
  /// This cycle's exit rule of the present step (contact_task_steps.cpp).
  void update_step(double t_s, double pressing_N, const RobotMeasurement& measurement);
  void update_safe_stop(double t_s);
  void begin_contact(double t_s, const char* reason);
  void update_contact(double t_s, double pressing_N);
  void begin_move(double t_s, const char* reason);
  void begin_force_step(double t_s, const char* reason);
  void update_press(double t_s);
  void update_drag(double t_s);
  void begin_retreat(double t_s, const char* reason);
  void begin_grasp(double t_s);
  void update_grasp(double t_s);
  void update_descend(double t_s, double pressing_N);
  /// Counts the consecutive cycles with pressing_N >= threshold_N; true once they span task.contact_detect_s.
  bool pressing_held(double pressing_N, double threshold_N);
  /// The next grasp stage from now, with its pose target (position control of every DoF) over duration_s.
  void grasp_stage(double t_s, GraspStage stage, const Vector6& goal_ws, double duration_s);
  /// Stage place: the guarded move down; then open once the table is felt.
  void begin_place(double t_s);
  void update_place(double t_s, double pressing_N, double hand_closure);
  /// The hand motor's reference: the grasp's closure from close to place, then the opening ramp, else open.
  double hand_closure_reference(double t_s) const;
  /// Re-plan to pressing `force_N` over ramp_s: the force reference (hybrid) or the pressing depth (position).
  void press(double t_s, double force_N, double ramp_s);
  void close_segment(double t_s);
  void fill_status(const RobotMeasurement& measurement);
  /// Palm E at joint configuration q as [r; ZYZ] in {ws}.
  Vector6 palm_state_ws(const JointVector& q);

  const model::RobotModel* model_ = nullptr;
  ContactTaskConfig config_;
  model::TableFrame table_;
  model::FrameId palm_id_ = 0;
  std::unique_ptr<model::RobotData> data_;
  std::unique_ptr<sensing::WrenchCompensator> compensator_;
  control::ExponentialRateEstimator<kNumJoints> rates_;
  control::ButterworthLowPass2<6> ft_filter_;
  bool ft_filter_started_ = false;
  Wrench contact_wrench_unfiltered_s_ = Wrench::Zero();
  control::ApproachController approach_;
  control::HybridController hybrid_;
  Vector6 hold_pose_ws_ =
      Vector6::Zero();  ///< the last move's (or retreat's) goal: a contact holds x, y, attitude there

  Phase phase_ = Phase::approach;
  double phase_start_s_ = 0.0;
  std::size_t step_index_ = 0;
  double step_start_s_ = 0.0;
  double approach_end_s_ = 0.0;
  ApproachPlan approach_plan_;
  bool approach_descent_pending_ = false;  ///< at the waypoint: the descent to the pre-contact pose is still to plan
  double approach_via_end_s_ = 0.0;
  double surface_z_ws_m_ = 0.0;               ///< the last contact step's believed surface height
  double hand_closure_ref_ = 0.0;             ///< the last hand step's closure (0 before any)
  double safe_stop_retreat_height_m_ = 0.08;  ///< the last step's, the retreat's
  double safe_stop_retreat_duration_s_ = 1.5;
  RobotMeasurement last_measurement_;
  double stage_start_s_ = 0.0;
  int stage_ = 0;
  GraspStage grasp_stage_ = GraspStage::none;
  double grasp_stage_duration_s_ = 0.0;
  Vector6 grasp_pose_ws_ = Vector6::Zero();  ///< E at the grasp point
  double open_from_closure_ = 0.0;           ///< the measured closure where the opening ramp starts
  int contact_cycles_ = 0;
  int contact_detect_cycles_ = 5;  ///< config_.contact_detect_cycles(), at configure()
  bool rates_started_ = false;
  bool finished_ = false;
  bool segment_open_ = false;
  double last_t_s_ = 0.0;
  double current_force_ref_N_ = std::numeric_limits<double>::quiet_NaN();
  const char* safe_stop_reason_ = nullptr;
  std::vector<PhaseEvent> events_;
  std::vector<ForceSegment> segments_;
  TaskStatus status_;
  RobotCommand command_;
};

}  // namespace hfpc::task
