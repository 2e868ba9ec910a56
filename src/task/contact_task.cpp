// SPDX-License-Identifier: Apache-2.0
#include "task/contact_task.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"
#include "model/zyz.hpp"

namespace hfpc::task {
namespace {

constexpr Require require{"task::ContactTaskConfig"};

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

constexpr control::DofMask kForceZ = {false, false, true, false, false, false};
constexpr control::DofMask kNoForce = {false, false, false, false, false, false};

// Drag stages inside Phase::task.
enum DragStage { drag_ramp = 0, drag_settle = 1, drag_move = 2, drag_hold = 3 };

}  // namespace

constexpr std::array<EnumName<GraspStage>, 10> kGraspStageNames{{{GraspStage::none, "none"},
                                                                 {GraspStage::liftoff, "liftoff"},
                                                                 {GraspStage::move, "move"},
                                                                 {GraspStage::descend, "descend"},
                                                                 {GraspStage::close, "close"},
                                                                 {GraspStage::lift, "lift"},
                                                                 {GraspStage::hold, "hold"},
                                                                 {GraspStage::lower, "lower"},
                                                                 {GraspStage::place, "place"},
                                                                 {GraspStage::open, "open"}}};

const char* to_string(GraspStage stage) { return enum_name(kGraspStageNames, stage); }

void GraspConfig::validate() const {
  constexpr Require grasp_require{"task::GraspConfig"};
  grasp_require(palm_point_ws_m.allFinite(), "palm_point_ws_m", "finite");
  grasp_require(std::isfinite(heading_rad), "heading_rad", "finite");
  grasp_require(positive(clearance_m) && clearance_m <= 0.3, "clearance_m", "in (0, 0.3] m");
  grasp_require(positive(liftoff_duration_s), "liftoff_duration_s", "> 0 s");
  grasp_require(positive(move_duration_s), "move_duration_s", "> 0 s");
  grasp_require(positive(descend_duration_s), "descend_duration_s", "> 0 s");
  grasp_require(closure > 0.0 && closure <= 1.0, "closure", "in (0, 1]");
  grasp_require(positive(close_s), "close_s", "> 0 s");
  grasp_require(positive(lift_height_m) && lift_height_m <= 0.3, "lift_height_m", "in (0, 0.3] m");
  grasp_require(positive(lift_duration_s), "lift_duration_s", "> 0 s");
  grasp_require(non_negative(hold_s), "hold_s", ">= 0 s");
  grasp_require(positive(place_speed_m_s) && place_speed_m_s <= 0.1, "place_speed_m_s", "in (0, 0.1] m/s");
  grasp_require(positive(open_s), "open_s", "> 0 s");
}

constexpr std::array<EnumName<ControlMode>, 3> kControlModeNames{
    {{ControlMode::hybrid, "hybrid"}, {ControlMode::report, "report"}, {ControlMode::position, "position"}}};

const char* to_string(ControlMode mode) { return enum_name(kControlModeNames, mode, "hybrid"); }

ControlMode control_mode_from_string(const std::string& name) {
  return enum_from_name(kControlModeNames, name, "task::ControlMode", "controller");
}

Vector6 pre_contact_pose_ws(const ContactTaskConfig& config) {
  const Vector3& cp = config.contact_point_ws_m;
  Vector6 x;
  x << cp.x(), cp.y(), cp.z() + config.hover_height_m, config.hand_heading_rad, std::numbers::pi / 2.0, 0.0;
  return x;
}

Pose pre_contact_pose_b(const ContactTaskConfig& config) {
  const Vector6 x_ws = pre_contact_pose_ws(config);
  Pose T_ws_ee = Pose::Identity();
  T_ws_ee.linear() = model::zyz_to_rotation(x_ws.tail<3>());
  T_ws_ee.translation() = x_ws.head<3>();
  return model::TableFrame::from_offset(config.hybrid.p_ws_b_m).T_b_ws() * T_ws_ee;
}

void ContactTaskConfig::validate() const {
  require(contact_point_ws_m.allFinite(), "contact_point_ws_m", "finite");
  require(std::isfinite(hand_heading_rad), "hand_heading_rad", "finite");
  require(positive(hover_height_m) && hover_height_m <= 0.3, "hover_height_m", "in (0, 0.3] m");
  require(positive(approach_duration_s), "approach_duration_s", "> 0 s");
  require(non_negative(approach_settle_s), "approach_settle_s", ">= 0 s");
  require(positive(contact_force_N) && contact_force_N <= 20.0, "contact_force_N", "in (0, 20] N");
  require(non_negative(contact_force_ramp_s), "contact_force_ramp_s", ">= 0 s");
  require(non_negative(contact_integral_limit_m_s2), "contact_integral_limit_m_s2", ">= 0 m/s^2");
  require(positive(contact_detect_N) && contact_detect_N < contact_force_N, "contact_detect_N",
          "in (0, contact_force_N) N");
  require(contact_detect_cycles >= 1, "contact_detect_cycles", ">= 1");
  require(positive(contact_timeout_s), "contact_timeout_s", "> 0 s");
  require(non_negative(contact_settle_s), "contact_settle_s", ">= 0 s");
  if (kind == TaskKind::press) {
    require(!setpoints.empty(), "setpoints", "a non-empty list for a press task");
    for (std::size_t i = 0; i < setpoints.size(); ++i) {
      const std::string f = "setpoints[" + std::to_string(i) + "].";
      require(positive(setpoints[i].force_N) && setpoints[i].force_N <= 20.0, f + "force_N", "in (0, 20] N");
      require(non_negative(setpoints[i].ramp_s), f + "ramp_s", ">= 0 s");
      require(positive(setpoints[i].hold_s), f + "hold_s", "> 0 s");
    }
  } else {
    require(positive(drag_force_N) && drag_force_N <= 20.0, "drag_force_N", "in (0, 20] N");
    require(non_negative(drag_force_ramp_s), "drag_force_ramp_s", ">= 0 s");
    require(non_negative(drag_settle_s), "drag_settle_s", ">= 0 s");
    require(drag_displacement_ws_m.allFinite() && drag_displacement_ws_m.norm() <= 0.5, "drag_displacement_ws_m",
            "finite with a length <= 0.5 m");
    require(positive(drag_duration_s), "drag_duration_s", "> 0 s");
    require(non_negative(drag_hold_s), "drag_hold_s", ">= 0 s");
  }
  require(non_negative(release_force_N), "release_force_N", ">= 0 N");
  require(non_negative(release_ramp_s), "release_ramp_s", ">= 0 s");
  require(positive(retreat_height_m) && retreat_height_m <= 0.5, "retreat_height_m", "in (0, 0.5] m");
  require(positive(retreat_duration_s), "retreat_duration_s", "> 0 s");
  require(non_negative(safe_stop_hold_s), "safe_stop_hold_s", ">= 0 s");
  require(!grasp.enabled || kind == TaskKind::drag, "grasp.enabled", "false for a press task (a grasp follows a drag)");
  if (grasp.enabled) grasp.validate();
  require(positive(baseline_hand_stiffness_N_m), "baseline_hand_stiffness_N_m", "> 0 N/m");
  require(positive(baseline_press_duration_s), "baseline_press_duration_s", "> 0 s");
  require(non_negative(report_force_gain), "report_force_gain", ">= 0 (1/kg)");
  require(non_negative(report_force_damping), "report_force_damping", ">= 0 (1/s)");
  require(velocity_smoothing_alpha > 0.0 && velocity_smoothing_alpha <= 1.0, "velocity_smoothing_alpha", "in (0, 1]");
  require(control_period_s > 0.0 && control_period_s <= 0.1, "control_period_s", "in (0, 0.1] s");
  require(ft_filter_cutoff_Hz >= 0.0 && ft_filter_cutoff_Hz < 0.5 / control_period_s, "ft_filter_cutoff_Hz",
          "in [0, half the control rate) Hz");
  baseline_gains.validate();
  hybrid.validate();
  approach.validate();
}

void ContactTask::configure(const model::RobotModel& model, const ContactTaskConfig& config,
                            const sensing::PayloadParameters& payload) {
  config.validate();
  model_ = &model;
  config_ = config;
  table_ = model::TableFrame::from_offset(config.hybrid.p_ws_b_m);
  palm_id_ = model.frame_id(config.hybrid.palm_frame);
  data_ = std::make_unique<model::RobotData>(model);
  sensing::CompensationOptions compensation;
  compensation.sensor_frame = config.hybrid.sensor_frame;
  compensation.contact_frame = config.hybrid.palm_frame;
  compensator_ = std::make_unique<sensing::WrenchCompensator>(model, payload, compensation);
  rates_.set_alpha(config.velocity_smoothing_alpha);
  if (config.ft_filter_cutoff_Hz > 0.0) ft_filter_.configure(config.ft_filter_cutoff_Hz, 1.0 / config.control_period_s);
  ft_filter_started_ = false;
  control::HybridControllerConfig hybrid = config.hybrid;
  if (config.mode == ControlMode::position) {
    hybrid.force_controlled = kNoForce;
    hybrid.gains = config.baseline_gains;
  } else if (config.mode == ControlMode::report) {
    // The report's controller exactly: eq. 8 with its gains, no integral, no -F term on x/y, no disturbance
    // observer, no stiffness scheduling.
    hybrid.force_controlled = kNoForce;  // z joins force control at contact, bumplessly
    hybrid.gains.force_gain = Vector6::Constant(config.report_force_gain);
    hybrid.gains.force_damping = Vector6::Constant(config.report_force_damping);
    hybrid.gains.force_integral_gain.setZero();
    hybrid.position_force_feedback = kNoForce;
    hybrid.observer_gain_per_s = 0.0;
    hybrid.stiffness_scheduling = false;
  } else {
    hybrid.force_controlled = kNoForce;  // z joins force control at contact, bumplessly
  }
  hybrid_.configure(model, hybrid);
  approach_.configure(model, config.approach);
  events_.clear();
  events_.reserve(64);
  segments_.clear();
  segments_.reserve(config.setpoints.size() + 4);
}

control::Outcome ContactTask::start(double t_s, const RobotMeasurement& measurement,
                                    const JointVector& tau_previous_Nm) {
  if (!model_) return {false, control::ControlReason::not_configured, "ContactTask: start() before configure()"};
  hover_ws_ = pre_contact_pose_ws(config_);
  status_.surface_height_error_m = 0.0;
  control::Outcome outcome = approach_.activate(measurement, tau_previous_Nm);
  if (!outcome.ok) return outcome;
  outcome = approach_.plan_to(t_s, pre_contact_pose_b(config_), config_.approach_duration_s);
  if (!outcome.ok) return outcome;
  approach_end_s_ = t_s + config_.approach_duration_s;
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

void ContactTask::enter(double t_s, Phase to, const char* reason) {
  if (events_.size() < events_.capacity()) events_.push_back({t_s, phase_, to, reason});
  phase_ = to;
  phase_start_s_ = t_s;
  stage_start_s_ = t_s;
  stage_ = 0;
}

void ContactTask::begin_contact(double t_s, const RobotMeasurement& measurement) {
  approach_.deactivate();
  const control::Outcome outcome = hybrid_.activate(measurement, compensator_->contact_wrench_s(), command_.tau_add_Nm);
  if (!outcome.ok) {
    // Refused (singularity): stay under the joint-space controller and stop safely.
    approach_.activate(measurement, command_.tau_add_Nm);
    safe_stop_reason_ = "hybrid controller refused to activate";
    enter(t_s, Phase::safe_stop, safe_stop_reason_);
    return;
  }
  hybrid_.set_pose_target(t_s, hover_ws_, 0.5);
  contact_cycles_ = 0;
  enter(t_s, Phase::contact, "approach trajectory done and settled");
  if (force_controlled()) {
    hybrid_.set_force_selection(kForceZ);
    hybrid_.set_pressing_force(t_s, config_.contact_force_N, config_.contact_force_ramp_s);
    hybrid_.set_force_integral(true);  // starts at zero: bumpless
    hybrid_.set_force_integral_limit(config_.contact_integral_limit_m_s2);
    current_force_ref_N_ = config_.contact_force_N;
  } else {
    // Baseline: drive z to the depth that would give the contact force on the believed surface and hand.
    Vector6 goal = hover_ws_;
    goal(2) = config_.contact_point_ws_m.z() - config_.contact_force_N / config_.baseline_hand_stiffness_N_m;
    hybrid_.set_pose_target(t_s, goal, config_.baseline_press_duration_s);
  }
}

void ContactTask::press(double t_s, double force_N, double ramp_s) {
  current_force_ref_N_ = force_N;
  if (force_controlled()) {
    hybrid_.set_pressing_force(t_s, force_N, ramp_s);
  } else {
    // Baseline: the depth that would give this force on the believed surface and hand.
    Vector6 goal = hybrid_.status().x_ref_ws;
    goal(2) = config_.contact_point_ws_m.z() - force_N / config_.baseline_hand_stiffness_N_m;
    hybrid_.set_pose_target(t_s, goal, std::max(ramp_s, 0.1));
  }
}

void ContactTask::start_setpoint(double t_s, std::size_t index) {
  setpoint_index_ = index;
  stage_start_s_ = t_s;
  press(t_s, config_.setpoints[index].force_N, config_.setpoints[index].ramp_s);
}

void ContactTask::close_segment(double t_s) {
  if (segment_open_ && !segments_.empty()) segments_.back().t1_s = t_s;
  segment_open_ = false;
}

void ContactTask::begin_task(double t_s) {
  enter(t_s, Phase::task, "contact detected and settled");
  if (config_.kind == TaskKind::press) {
    start_setpoint(t_s, 0);
    return;
  }
  press(t_s, config_.drag_force_N, config_.drag_force_ramp_s);
  stage_ = drag_ramp;
}

void ContactTask::update_task(double t_s) {
  const double in_stage = t_s - stage_start_s_;
  if (config_.kind == TaskKind::press) {
    const ForceSetpoint& sp = config_.setpoints[setpoint_index_];
    // Metric window: from the end of the ramp + 0.5 s to the next set point change (issue 6).
    if (!segment_open_ && in_stage >= sp.ramp_s + 0.5 && segments_.size() < segments_.capacity()) {
      segments_.push_back({sp.force_N, t_s, t_s});
      segment_open_ = true;
    }
    if (segment_open_) segments_.back().t1_s = t_s;
    if (in_stage >= sp.ramp_s + sp.hold_s) {
      close_segment(t_s);
      if (setpoint_index_ + 1 < config_.setpoints.size()) {
        start_setpoint(t_s, setpoint_index_ + 1);
      } else {
        begin_release(t_s);
      }
    }
    return;
  }
  switch (stage_) {
    case drag_ramp:
      if (in_stage >= config_.drag_force_ramp_s) {
        stage_ = drag_settle;
        stage_start_s_ = t_s;
      }
      break;
    case drag_settle:
      if (in_stage >= config_.drag_settle_s) {
        Vector6 goal = hybrid_.status().x_ref_ws;
        goal(0) += config_.drag_displacement_ws_m.x();
        goal(1) += config_.drag_displacement_ws_m.y();
        hybrid_.set_pose_target(t_s, goal, config_.drag_duration_s);
        if (segments_.size() < segments_.capacity()) segments_.push_back({config_.drag_force_N, t_s, t_s});
        segment_open_ = true;
        stage_ = drag_move;
        stage_start_s_ = t_s;
      }
      break;
    case drag_move:
      if (segment_open_) segments_.back().t1_s = t_s;
      if (in_stage >= config_.drag_duration_s) {
        close_segment(t_s);
        stage_ = drag_hold;
        stage_start_s_ = t_s;
      }
      break;
    default:
      if (in_stage >= config_.drag_hold_s) begin_release(t_s);
      break;
  }
}

void ContactTask::begin_release(double t_s) {
  enter(t_s, Phase::release, "task complete");
  press(t_s, config_.release_force_N, config_.release_ramp_s);
}

void ContactTask::begin_retreat(double t_s) {
  enter(t_s, Phase::retreat, safe_stopped() ? safe_stop_reason_ : "contact force released");
  current_force_ref_N_ = std::numeric_limits<double>::quiet_NaN();
  if (hybrid_.active()) {
    hybrid_.set_force_integral(false);
    hybrid_.set_force_selection(kNoForce);
    Vector6 goal = hybrid_.status().x_ws;
    goal(2) += config_.retreat_height_m;
    hybrid_.set_pose_target(t_s, goal, config_.retreat_duration_s);
  }
}

void ContactTask::grasp_stage(double t_s, GraspStage stage, const Vector6& goal_ws, double duration_s) {
  grasp_stage_ = stage;
  grasp_stage_duration_s_ = duration_s;
  stage_start_s_ = t_s;
  hybrid_.set_pose_target(t_s, goal_ws, duration_s);
}

void ContactTask::begin_grasp(double t_s) {
  enter(t_s, Phase::grasp, "contact force released");
  current_force_ref_N_ = std::numeric_limits<double>::quiet_NaN();
  // Position control of every DoF from here (bumpless from the present reference).
  hybrid_.set_force_integral(false);
  hybrid_.set_force_selection(kNoForce);
  const GraspConfig& g = config_.grasp;
  grasp_pose_ws_ << g.palm_point_ws_m, g.heading_rad, std::numbers::pi / 2.0, 0.0;
  Vector6 up = hybrid_.status().x_ws;
  up(2) += g.clearance_m;
  grasp_stage(t_s, GraspStage::liftoff, up, g.liftoff_duration_s);
}

void ContactTask::begin_place(double t_s) {
  const GraspConfig& g = config_.grasp;
  // A guarded move: position control of every DoF, slowly down past the grasp height, stopped at the first touch.
  Vector6 goal = hybrid_.status().x_ref_ws;
  goal(2) = grasp_pose_ws_(2) - GraspConfig::kPlaceOvertravel_m;
  const double duration_s = (hybrid_.status().x_ref_ws(2) - goal(2)) / g.place_speed_m_s;
  grasp_stage(t_s, GraspStage::place, goal, duration_s);
  contact_cycles_ = 0;
}

void ContactTask::update_place(double t_s, double pressing_N, double hand_closure) {
  contact_cycles_ = pressing_N >= config_.contact_detect_N ? contact_cycles_ + 1 : 0;
  if (contact_cycles_ >= config_.contact_detect_cycles) {
    open_from_closure_ = std::clamp(hand_closure, 0.0, config_.grasp.closure);
    // Open under force control of z at the release force: as the grip lets go, the squeezed pad pushes the object
    // onto the table, and the hand gives way instead of pressing the pad's spring force into it.
    grasp_stage(t_s, GraspStage::open, hybrid_.status().x_ref_ws, config_.grasp.open_s);
    hybrid_.set_force_selection(kForceZ);
    hybrid_.set_pressing_force(t_s, config_.release_force_N, config_.contact_force_ramp_s);
    current_force_ref_N_ = config_.release_force_N;
  } else if (t_s - stage_start_s_ >= grasp_stage_duration_s_) {
    request_safe_stop(t_s, "no table felt while putting the object back");
  }
}

double ContactTask::hand_closure_reference(double t_s) const {
  if (phase_ != Phase::grasp) return 0.0;
  if (grasp_stage_ >= GraspStage::close && grasp_stage_ <= GraspStage::place) return config_.grasp.closure;
  if (grasp_stage_ != GraspStage::open) return 0.0;
  // From where the grip stopped the fingers down to open, linearly: the squeezed pad unloads as slowly as the
  // fingers let go, and the force-controlled z follows it up.
  const double s = std::clamp((t_s - stage_start_s_) / config_.grasp.open_s, 0.0, 1.0);
  return open_from_closure_ * (1.0 - s);
}

void ContactTask::update_grasp(double t_s) {
  const GraspConfig& g = config_.grasp;
  if (grasp_stage_ == GraspStage::place) return;
  if (t_s - stage_start_s_ < grasp_stage_duration_s_) return;
  Vector6 above = grasp_pose_ws_;
  above(2) += g.clearance_m;
  Vector6 lifted = grasp_pose_ws_;
  lifted(2) += g.lift_height_m;
  switch (grasp_stage_) {
    case GraspStage::liftoff:
      grasp_stage(t_s, GraspStage::move, above, g.move_duration_s);
      break;
    case GraspStage::move:
      grasp_stage(t_s, GraspStage::descend, grasp_pose_ws_, g.descend_duration_s);
      break;
    case GraspStage::descend:
      grasp_stage(t_s, GraspStage::close, grasp_pose_ws_, g.close_s);
      break;
    case GraspStage::close:
      grasp_stage(t_s, GraspStage::lift, lifted, g.lift_duration_s);
      break;
    case GraspStage::lift:
      grasp_stage(t_s, GraspStage::hold, lifted, g.hold_s);
      break;
    case GraspStage::hold: {
      Vector6 low = grasp_pose_ws_;
      low(2) += GraspConfig::kPlaceStartHeight_m;
      grasp_stage(t_s, GraspStage::lower, low, g.lift_duration_s);
      break;
    }
    case GraspStage::lower:
      begin_place(t_s);
      break;
    default:
      grasp_stage_ = GraspStage::none;
      begin_retreat(t_s);
      break;
  }
}

void ContactTask::request_safe_stop(double t_s, const char* reason) {
  if (safe_stopped() || finished_ || phase_ == Phase::done) return;
  safe_stop_reason_ = reason;
  current_force_ref_N_ = std::numeric_limits<double>::quiet_NaN();
  close_segment(t_s);
  if (hybrid_.active()) {
    // Hold the current pose under position control on every DoF (bumpless), then retreat.
    hybrid_.set_force_integral(false);
    hybrid_.set_force_selection(kNoForce);
    hybrid_.set_pose_target(t_s, hybrid_.status().x_ws, config_.safe_stop_hold_s + 0.05);
  } else {
    approach_.activate(last_measurement_, command_.tau_add_Nm);  // hold the measured joint positions
  }
  enter(t_s, Phase::safe_stop, reason);
}

Vector6 ContactTask::palm_state_ws(const JointVector& q) {
  model::forward_kinematics(*model_, *data_, q);
  const Pose T_ws_ee = table_.pose_in_ws(model::frame_pose(*model_, *data_, palm_id_));
  Vector6 x;
  x.head<3>() = T_ws_ee.translation();
  x.tail<3>() = model::rotation_to_zyz(T_ws_ee.linear());
  return x;
}

void ContactTask::fill_status(const RobotMeasurement& measurement) {
  status_.phase = phase_;
  status_.x_ws = palm_state_ws(measurement.q_msr_rad);
  if (hybrid_.active()) {
    status_.x_ref_ws = hybrid_.status().x_ref_ws;
    status_.torque_saturated = hybrid_.status().torque_saturated;
    status_.control_reason = hybrid_.status().reason;
  } else {
    status_.x_ref_ws = palm_state_ws(approach_.status().q_ref_rad);
    status_.torque_saturated = approach_.status().torque_saturated;
    status_.control_reason = approach_.status().reason;
  }
  status_.contact_wrench_ee_ws = compensator_->wrench_at_contact_ws(table_);
  status_.pressing_force_N = status_.contact_wrench_ee_ws(2);
  // The reference the force law tracks (the cubic ramp), where z is force-controlled; the target otherwise.
  status_.pressing_force_ref_N = hybrid_.active() && force_controlled() && !std::isnan(current_force_ref_N_)
                                     ? -hybrid_.status().force_ref_ws(2)
                                     : current_force_ref_N_;
  status_.qd_estimate_rad_s = rates_.velocity();
  status_.in_window = segment_open_;
  status_.grasp_stage = phase_ == Phase::grasp ? grasp_stage_ : GraspStage::none;
  status_.hand_closure_cmd = command_.hand_closure;
}

const RobotCommand& ContactTask::update(double t_s, double dt_s, const RobotMeasurement& measurement) {
  if (rates_started_) rates_.update(measurement.q_msr_rad, dt_s);
  Wrench reading_s = measurement.ft_raw_s;
  if (config_.ft_filter_cutoff_Hz > 0.0) {
    if (!ft_filter_started_ && reading_s.allFinite()) {
      ft_filter_.reset(reading_s);
      ft_filter_started_ = true;
    }
    reading_s = ft_filter_.update(measurement.ft_raw_s);
  }
  compensator_->compensate(measurement.q_msr_rad, rates_.velocity(), rates_.acceleration(), reading_s);
  // Compensation is the reading minus a prediction, so the unfiltered contact wrench is the filtered one plus what
  // the filter took out of the reading (nothing without the software filter).
  contact_wrench_unfiltered_s_ = compensator_->contact_wrench_s() + (measurement.ft_raw_s - reading_s);
  const double pressing_N = compensator_->wrench_at_contact_ws(table_)(2);
  const double in_phase = t_s - phase_start_s_;
  last_t_s_ = t_s;

  switch (phase_) {
    case Phase::approach:
      if (approach_.status().trajectory_done && t_s >= approach_end_s_ + config_.approach_settle_s) {
        begin_contact(t_s, measurement);
      }
      break;
    case Phase::contact: {
      const bool touching = pressing_N >= config_.contact_detect_N;
      contact_cycles_ = touching ? contact_cycles_ + 1 : 0;
      if (config_.mode == ControlMode::position) {
        if (in_phase >= config_.baseline_press_duration_s + config_.contact_settle_s) begin_task(t_s);
      } else if (contact_cycles_ >= config_.contact_detect_cycles && stage_ == 0) {
        stage_ = 1;
        stage_start_s_ = t_s;
        status_.surface_height_error_m = status_.x_ws(2) - config_.contact_point_ws_m.z();
        hybrid_.set_force_integral_limit(config_.hybrid.force_integral_limit_m_s2);  // the full clamp in contact
      } else if (stage_ == 1 && t_s - stage_start_s_ >= config_.contact_settle_s) {
        begin_task(t_s);
      } else if (stage_ == 0 && in_phase >= config_.contact_timeout_s) {
        request_safe_stop(t_s, "no contact before the contact timeout");
      }
      break;
    }
    case Phase::task:
      update_task(t_s);
      break;
    case Phase::release:
      if (in_phase >= config_.release_ramp_s) {
        if (config_.grasp.enabled && !safe_stopped())
          begin_grasp(t_s);
        else
          begin_retreat(t_s);
      }
      break;
    case Phase::grasp:
      if (grasp_stage_ == GraspStage::place) update_place(t_s, pressing_N, measurement.hand_closure);
      update_grasp(t_s);
      break;
    case Phase::retreat:
      if (in_phase >= config_.retreat_duration_s) {
        enter(t_s, Phase::done, safe_stopped() ? "safe stop complete" : "retreat complete");
        finished_ = true;
      }
      break;
    case Phase::safe_stop:
      if (in_phase >= config_.safe_stop_hold_s) {
        if (hybrid_.active()) {
          begin_retreat(t_s);
        } else {
          enter(t_s, Phase::done, "safe stop complete");
          finished_ = true;
        }
      }
      break;
    case Phase::done:
      break;
  }

  last_measurement_ = measurement;
  const RobotCommand& command =
      hybrid_.active()
          ? hybrid_.update(t_s, dt_s, measurement, compensator_->contact_wrench_s(), &contact_wrench_unfiltered_s_)
          : approach_.update(t_s, dt_s, measurement);
  command_ = command;
  command_.hand_closure = hand_closure_reference(t_s);
  fill_status(measurement);
  return command_;
}

}  // namespace hfpc::task
