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

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

constexpr control::DofMask kForceZ = {false, false, true, false, false, false};
constexpr control::DofMask kNoForce = {false, false, false, false, false, false};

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
  grasp_require(positive(descend_force_limit_N) && descend_force_limit_N <= 50.0, "descend_force_limit_N",
                "in (0, 50] N");
  grasp_require(closure > 0.0 && closure <= 1.0, "closure", "in (0, 1]");
  grasp_require(positive(close_s), "close_s", "> 0 s");
  grasp_require(positive(lift_height_m) && lift_height_m <= 0.3, "lift_height_m", "in (0, 0.3] m");
  grasp_require(positive(lift_duration_s), "lift_duration_s", "> 0 s");
  grasp_require(non_negative(hold_s), "hold_s", ">= 0 s");
  grasp_require(positive(place_speed_m_s) && place_speed_m_s <= 0.1, "place_speed_m_s", "in (0, 0.1] m/s");
  grasp_require(positive(open_s), "open_s", "> 0 s");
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

bool ContactTask::pressing_held(double pressing_N, double threshold_N) {
  contact_cycles_ = pressing_N >= threshold_N ? contact_cycles_ + 1 : 0;
  return contact_cycles_ >= contact_detect_cycles_;
}

void ContactTask::update_place(double t_s, double pressing_N, double hand_closure) {
  if (pressing_held(pressing_N, config_.contact_detect_N)) {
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

void ContactTask::update_descend(double t_s, double pressing_N) {
  // The palm presses the object as hard as the grasp allows: hold the reference here and close.
  if (pressing_held(pressing_N, config_.grasp.descend_force_limit_N))
    grasp_stage(t_s, GraspStage::close, hybrid_.status().x_ref_ws, config_.grasp.close_s);
}

double ContactTask::hand_closure_reference(double t_s) const {
  if (phase_ != Phase::grasp) return hand_closure_ref_;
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
      contact_cycles_ = 0;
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
      next_step(t_s, "contact force released");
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
    reading_s = ft_filter_.update(software_filter_input(measurement, config_.ft_filter_cycle_mean));
  }
  compensator_->compensate(measurement.q_msr_rad, rates_.velocity(), rates_.acceleration(), reading_s);
  // Compensation is the reading minus a prediction, so the unfiltered contact wrench is the filtered one plus what
  // the filter took out of the reading (nothing without the software filter).
  contact_wrench_unfiltered_s_ = compensator_->contact_wrench_s() + (measurement.ft_raw_s - reading_s);
  const double pressing_N = compensator_->wrench_at_contact_ws(table_)(2);
  last_t_s_ = t_s;
  last_measurement_ = measurement;
  if (safe_stopped())
    update_safe_stop(t_s);
  else if (phase_ != Phase::done)
    update_step(t_s, pressing_N, measurement);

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
