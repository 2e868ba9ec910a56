// SPDX-License-Identifier: Apache-2.0
// ContactTask's configuration: the control modes, the poses of the move steps, the checks, configure() and start().
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model/enum_names.hpp"
#include "model/require.hpp"
#include "model/zyz.hpp"
#include "task/contact_task.hpp"

namespace hfpc::task {
namespace {

constexpr Require require{"task::ContactTaskConfig"};

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

constexpr control::DofMask kNoForce = {false, false, false, false, false, false};

constexpr std::array<EnumName<ControlMode>, 3> kControlModeNames{
    {{ControlMode::hybrid, "hybrid"}, {ControlMode::report, "report"}, {ControlMode::position, "position"}}};

bool has_grasp(const std::vector<TaskStep>& steps) {
  return std::any_of(steps.begin(), steps.end(), [](const TaskStep& s) { return s.kind == StepKind::grasp; });
}

}  // namespace

const char* to_string(ControlMode mode) { return enum_name(kControlModeNames, mode, "hybrid"); }

ControlMode control_mode_from_string(const std::string& name) {
  return enum_from_name(kControlModeNames, name, "task::ControlMode", "controller");
}

Vector6 move_pose_ws(const TaskStep& move) {
  Vector6 x;
  x << move.position_ws_m, move.heading_rad, std::numbers::pi / 2.0, 0.0;
  return x;
}

Vector6 pre_contact_pose_ws(const ContactTaskConfig& config) {
  return config.steps.empty() ? Vector6::Zero().eval() : move_pose_ws(config.steps.front());
}

Pose pre_contact_pose_b(const ContactTaskConfig& config) {
  const Vector6 x_ws = pre_contact_pose_ws(config);
  Pose T_ws_ee = Pose::Identity();
  T_ws_ee.linear() = model::zyz_to_rotation(x_ws.tail<3>());
  T_ws_ee.translation() = x_ws.head<3>();
  return model::TableFrame::from_offset(config.hybrid.p_ws_b_m).T_b_ws() * T_ws_ee;
}

int ContactTaskConfig::contact_detect_cycles() const {
  return std::max(1, static_cast<int>(std::ceil(contact_detect_s / control_period_s * (1.0 - 1e-9))));
}

void ContactTaskConfig::validate() const {
  validate_steps(steps);
  require(std::isfinite(contact_detect_s) && contact_detect_s >= 0.0, "contact_detect_s", "finite and >= 0 s");
  require(non_negative(safe_stop_hold_s), "safe_stop_hold_s", ">= 0 s");
  require(grasp.enabled == has_grasp(steps), "grasp.enabled", "true exactly when the steps hold a grasp");
  if (grasp.enabled) grasp.validate();
  require(positive(baseline_hand_stiffness_N_m), "baseline_hand_stiffness_N_m", "> 0 N/m");
  require(positive(baseline_press_duration_s), "baseline_press_duration_s", "> 0 s");
  require(non_negative(report_force_gain), "report_force_gain", ">= 0 (1/kg)");
  require(non_negative(report_force_damping), "report_force_damping", ">= 0 (1/s)");
  require(std::isfinite(velocity_smoothing_time_constant_s) && velocity_smoothing_time_constant_s >= 0.0,
          "velocity_smoothing_time_constant_s", "finite and >= 0 s");
  require(control_period_s > 0.0 && control_period_s <= 0.1, "control_period_s", "in (0, 0.1] s");
  require(ft_filter_cutoff_Hz >= 0.0 && ft_filter_cutoff_Hz < 0.5 / control_period_s, "ft_filter_cutoff_Hz",
          "in [0, half the control rate) Hz");
  baseline_gains.validate();
  hybrid.validate();
  approach.validate();
  for (const HandPoint& point : approach_hand_points_ee)
    require(point.p_ee_m.allFinite() && non_negative(point.radius_m), "approach_hand_points_ee",
            "finite points, radii >= 0 m");
}

void ContactTask::configure(const model::RobotModel& model, const ContactTaskConfig& config,
                            const sensing::PayloadParameters& payload) {
  config.validate();
  model_ = &model;
  config_ = config;
  std::size_t windows = 0;
  for (const TaskStep& s : config.steps) {
    if (s.kind == StepKind::contact) {
      config_.contact_detect_N = s.detect_N;
      config_.contact_force_ramp_s = s.ramp_s;
    }
    if (s.kind == StepKind::release) config_.release_force_N = s.force_N;
    if (s.kind == StepKind::press || s.kind == StepKind::drag) ++windows;
  }
  safe_stop_retreat_height_m_ = config.steps.back().height_m;
  safe_stop_retreat_duration_s_ = config.steps.back().duration_s;
  table_ = model::TableFrame::from_offset(config.hybrid.p_ws_b_m);
  palm_id_ = model.frame_id(config.hybrid.palm_frame);
  data_ = std::make_unique<model::RobotData>(model);
  sensing::CompensationOptions compensation;
  compensation.sensor_frame = config.hybrid.sensor_frame;
  compensation.contact_frame = config.hybrid.palm_frame;
  compensator_ = std::make_unique<sensing::WrenchCompensator>(model, payload, compensation);
  rates_.set_time_constant(config.velocity_smoothing_time_constant_s);
  contact_detect_cycles_ = config.contact_detect_cycles();
  if (config.ft_filter_cutoff_Hz > 0.0) ft_filter_.configure(config.ft_filter_cutoff_Hz, 1.0 / config.control_period_s);
  ft_filter_started_ = false;
  control::HybridControllerConfig hybrid = config.hybrid;
  hybrid.force_controlled = kNoForce;  // z joins force control at contact, bumplessly
  if (config.mode == ControlMode::position) {
    hybrid.gains = config.baseline_gains;
  } else if (config.mode == ControlMode::report) {
    // The report's controller exactly: eq. 8 with its gains, no integral, no -F term on x/y, no disturbance
    // observer, no stiffness scheduling.
    hybrid.gains.force_gain = Vector6::Constant(config.report_force_gain);
    hybrid.gains.force_damping = Vector6::Constant(config.report_force_damping);
    hybrid.gains.force_integral_gain.setZero();
    hybrid.position_force_feedback = kNoForce;
    hybrid.observer_gain_per_s = 0.0;
    hybrid.stiffness_scheduling = false;
  }
  hybrid_.configure(model, hybrid);
  approach_.configure(model, config.approach);
  events_.clear();
  events_.reserve(64);
  segments_.clear();
  segments_.reserve(windows + 4);
}

control::Outcome ContactTask::start(double t_s, const RobotMeasurement& measurement,
                                    const JointVector& tau_previous_Nm) {
  if (!model_) return {false, control::ControlReason::not_configured, "ContactTask: start() before configure()"};
  step_index_ = 0;
  step_start_s_ = t_s;
  hold_pose_ws_ = pre_contact_pose_ws(config_);
  hand_closure_ref_ = 0.0;
  status_.surface_height_error_m = 0.0;
  control::Outcome outcome = approach_.activate(measurement, tau_previous_Nm);
  if (!outcome.ok) return outcome;
  const double duration_s = config_.steps.front().duration_s;
  // The IK seeded at the measured q, as ApproachController::plan_to does; a waypoint where the path dips.
  approach_plan_ = plan_approach(*model_, config_.approach, config_.approach_hand_points_ee, measurement.q_msr_rad,
                                 pre_contact_pose_b(config_), duration_s);
  if (!approach_plan_.outcome.ok) return approach_plan_.outcome;
  approach_descent_pending_ = approach_plan_.via_waypoint;
  approach_via_end_s_ = t_s + approach_plan_.via_duration_s;
  outcome = approach_plan_.via_waypoint
                ? approach_.plan_to_joints(t_s, approach_plan_.q_via_rad, approach_plan_.via_duration_s)
                : approach_.plan_to_joints(t_s, approach_plan_.q_goal_rad, duration_s);
  if (!outcome.ok) return outcome;
  approach_end_s_ = t_s + duration_s;
  last_measurement_ = measurement;
  phase_ = Phase::approach;
  phase_start_s_ = t_s;
  last_t_s_ = t_s;
  finished_ = false;
  safe_stop_reason_ = nullptr;
  grasp_stage_ = GraspStage::none;
  open_from_closure_ = 0.0;
  rates_.reset(measurement.q_msr_rad);
  rates_started_ = true;
  fill_status(measurement);
  return outcome;
}

}  // namespace hfpc::task
