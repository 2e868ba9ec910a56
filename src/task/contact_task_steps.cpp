// SPDX-License-Identifier: Apache-2.0
// ContactTask's steps: how each begins and when it ends (docs/task.md, "Steps and their exit rules").
#include <algorithm>
#include <cmath>
#include <limits>

#include "task/contact_task.hpp"

namespace hfpc::task {
namespace {

constexpr control::DofMask kForceZ = {false, false, true, false, false, false};
constexpr control::DofMask kNoForce = {false, false, false, false, false, false};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Drag stages inside its step.
enum DragStage { drag_ramp = 0, drag_settle = 1, drag_move = 2, drag_hold = 3 };

}  // namespace

void ContactTask::enter(double t_s, Phase to, const char* reason) {
  if (events_.size() < events_.capacity()) events_.push_back({t_s, phase_, to, reason});
  phase_ = to;
  phase_start_s_ = t_s;
  stage_start_s_ = t_s;
  stage_ = 0;
}

void ContactTask::next_step(double t_s, const char* reason) {
  if (step_index_ + 1 >= config_.steps.size()) {
    enter(t_s, Phase::done, reason);
    finished_ = true;
    return;
  }
  ++step_index_;
  step_start_s_ = t_s;
  begin_step(t_s, reason);
}

void ContactTask::begin_step(double t_s, const char* reason) {
  switch (step().kind) {
    case StepKind::move:
      begin_move(t_s, reason);
      break;
    case StepKind::contact:
      begin_contact(t_s, reason);
      break;
    case StepKind::press:
    case StepKind::drag:
      begin_force_step(t_s, reason);
      break;
    case StepKind::release:
      enter(t_s, Phase::release, reason);
      press(t_s, step().force_N, step().ramp_s);
      break;
    case StepKind::retreat:
      begin_retreat(t_s, reason);
      break;
    case StepKind::hand:
      // Only the hand's reference changes: the arm keeps its controller and references.
      if (phase_ != Phase::hand) enter(t_s, Phase::hand, reason);
      hand_closure_ref_ = step().closure;
      break;
    case StepKind::grasp:
      begin_grasp(t_s);
      break;
  }
}

void ContactTask::update_step(double t_s, double pressing_N, const RobotMeasurement& measurement) {
  const TaskStep& s = step();
  const double in_step = t_s - step_start_s_;
  switch (s.kind) {
    case StepKind::move:
      if (step_index_ > 0) {
        if (in_step >= s.duration_s + s.settle_s) next_step(t_s, "move done");
      } else if (approach_descent_pending_ && t_s >= approach_via_end_s_) {
        // At the waypoint: straight down to the pre-contact pose (checked in start(), so it is not refused).
        approach_descent_pending_ = false;
        approach_.plan_to_joints(t_s, approach_plan_.q_goal_rad, approach_end_s_ - t_s);
      } else if (approach_.status().trajectory_done && t_s >= approach_end_s_ + s.settle_s) {
        next_step(t_s, "approach trajectory done and settled");
      }
      break;
    case StepKind::contact:
      update_contact(t_s, pressing_N);
      break;
    case StepKind::press:
      update_press(t_s);
      break;
    case StepKind::drag:
      update_drag(t_s);
      break;
    case StepKind::release:
      if (in_step >= s.ramp_s) next_step(t_s, "contact force released");
      break;
    case StepKind::retreat:
      if (in_step >= s.duration_s) next_step(t_s, "retreat complete");
      break;
    case StepKind::hand:
      if (in_step >= s.duration_s) next_step(t_s, "hand step done");
      break;
    case StepKind::grasp:
      if (grasp_stage_ == GraspStage::descend) update_descend(t_s, pressing_N);
      if (grasp_stage_ == GraspStage::place) update_place(t_s, pressing_N, measurement.hand_closure);
      update_grasp(t_s);
      break;
  }
}

void ContactTask::update_safe_stop(double t_s) {
  const double in_phase = t_s - phase_start_s_;
  if (phase_ == Phase::safe_stop && in_phase >= config_.safe_stop_hold_s) {
    if (hybrid_.active()) {
      begin_retreat(t_s, safe_stop_reason_);
    } else {
      enter(t_s, Phase::done, "safe stop complete");
      finished_ = true;
    }
  } else if (phase_ == Phase::retreat && in_phase >= safe_stop_retreat_duration_s_) {
    enter(t_s, Phase::done, "safe stop complete");
    finished_ = true;
  }
}

void ContactTask::begin_move(double t_s, const char* reason) {
  enter(t_s, Phase::move, reason);
  current_force_ref_N_ = kNaN;
  // Position control of every DoF (bumpless from the present reference), the integral off.
  hybrid_.set_force_integral(false);
  hybrid_.set_force_selection(kNoForce);
  hold_pose_ws_ = move_pose_ws(step());
  hybrid_.set_pose_target(t_s, hold_pose_ws_, step().duration_s);
}

void ContactTask::begin_contact(double t_s, const char* reason) {
  const TaskStep& s = step();
  if (!hybrid_.active()) {
    approach_.deactivate();
    const control::Outcome outcome =
        hybrid_.activate(last_measurement_, compensator_->contact_wrench_s(), command_.tau_add_Nm);
    if (!outcome.ok) {
      // Refused (singularity): stay under the joint-space controller and stop safely.
      approach_.activate(last_measurement_, command_.tau_add_Nm);
      safe_stop_reason_ = "hybrid controller refused to activate";
      enter(t_s, Phase::safe_stop, safe_stop_reason_);
      return;
    }
  }
  hybrid_.set_pose_target(t_s, hold_pose_ws_, 0.5);
  surface_z_ws_m_ = s.surface_z_ws_m;
  contact_cycles_ = 0;
  enter(t_s, Phase::contact, reason);
  if (force_controlled()) {
    hybrid_.set_force_selection(kForceZ);
    hybrid_.set_pressing_force(t_s, s.force_N, s.ramp_s);
    hybrid_.set_force_integral(true);  // starts at zero: bumpless
    hybrid_.set_force_integral_limit(s.integral_limit_m_s2);
    current_force_ref_N_ = s.force_N;
  } else {
    // Baseline: drive z to the depth that would give the contact force on the believed surface and hand.
    Vector6 goal = hold_pose_ws_;
    goal(2) = surface_z_ws_m_ - s.force_N / config_.baseline_hand_stiffness_N_m;
    hybrid_.set_pose_target(t_s, goal, config_.baseline_press_duration_s);
  }
}

void ContactTask::update_contact(double t_s, double pressing_N) {
  const TaskStep& s = step();
  const double in_step = t_s - step_start_s_;
  const bool detected = pressing_held(pressing_N, s.detect_N);
  if (config_.mode == ControlMode::position) {
    if (in_step >= config_.baseline_press_duration_s + s.settle_s) next_step(t_s, "contact detected and settled");
  } else if (detected && stage_ == 0) {
    stage_ = 1;
    stage_start_s_ = t_s;
    status_.surface_height_error_m = status_.x_ws(2) - s.surface_z_ws_m;
    hybrid_.set_force_integral_limit(config_.hybrid.force_integral_limit_m_s2);  // the full clamp in contact
  } else if (stage_ == 1 && t_s - stage_start_s_ >= s.settle_s) {
    next_step(t_s, "contact detected and settled");
  } else if (stage_ == 0 && in_step >= s.timeout_s) {
    request_safe_stop(t_s, "no contact before the contact timeout");
  }
}

void ContactTask::press(double t_s, double force_N, double ramp_s) {
  current_force_ref_N_ = force_N;
  if (force_controlled()) {
    hybrid_.set_pressing_force(t_s, force_N, ramp_s);
  } else {
    // Baseline: the depth that would give this force on the believed surface and hand.
    Vector6 goal = hybrid_.status().x_ref_ws;
    goal(2) = surface_z_ws_m_ - force_N / config_.baseline_hand_stiffness_N_m;
    hybrid_.set_pose_target(t_s, goal, std::max(ramp_s, 0.1));
  }
}

void ContactTask::close_segment(double t_s) {
  if (segment_open_ && !segments_.empty()) segments_.back().t1_s = t_s;
  segment_open_ = false;
}

void ContactTask::begin_force_step(double t_s, const char* reason) {
  if (phase_ != Phase::task) enter(t_s, Phase::task, reason);
  stage_ = drag_ramp;
  stage_start_s_ = t_s;
  press(t_s, step().force_N, step().ramp_s);
}

void ContactTask::update_press(double t_s) {
  const TaskStep& sp = step();
  const double in_stage = t_s - stage_start_s_;
  // Metric window: from the end of the ramp + 0.5 s to the next set point change (issue 6).
  if (!segment_open_ && in_stage >= sp.ramp_s + 0.5 && segments_.size() < segments_.capacity()) {
    segments_.push_back({sp.force_N, t_s, t_s});
    segment_open_ = true;
  }
  if (segment_open_) segments_.back().t1_s = t_s;
  if (in_stage >= sp.ramp_s + sp.hold_s) {
    close_segment(t_s);
    next_step(t_s, "task complete");
  }
}

void ContactTask::update_drag(double t_s) {
  const TaskStep& s = step();
  const double in_stage = t_s - stage_start_s_;
  switch (stage_) {
    case drag_ramp:
      if (in_stage >= s.ramp_s) {
        stage_ = drag_settle;
        stage_start_s_ = t_s;
      }
      break;
    case drag_settle:
      if (in_stage >= s.settle_s) {
        Vector6 goal = hybrid_.status().x_ref_ws;
        goal(0) += s.displacement_ws_m.x();
        goal(1) += s.displacement_ws_m.y();
        hybrid_.set_pose_target(t_s, goal, s.duration_s);
        if (segments_.size() < segments_.capacity()) segments_.push_back({s.force_N, t_s, t_s});
        segment_open_ = true;
        stage_ = drag_move;
        stage_start_s_ = t_s;
      }
      break;
    case drag_move:
      if (segment_open_) segments_.back().t1_s = t_s;
      if (in_stage >= s.duration_s) {
        close_segment(t_s);
        stage_ = drag_hold;
        stage_start_s_ = t_s;
      }
      break;
    default:
      if (in_stage >= s.hold_s) next_step(t_s, "task complete");
      break;
  }
}

void ContactTask::begin_retreat(double t_s, const char* reason) {
  enter(t_s, Phase::retreat, reason);
  current_force_ref_N_ = kNaN;
  if (hybrid_.active()) {
    hybrid_.set_force_integral(false);
    hybrid_.set_force_selection(kNoForce);
    Vector6 goal = hybrid_.status().x_ws;
    goal(2) += safe_stopped() ? safe_stop_retreat_height_m_ : step().height_m;
    hold_pose_ws_ = goal;
    hybrid_.set_pose_target(t_s, goal, safe_stopped() ? safe_stop_retreat_duration_s_ : step().duration_s);
  }
}

}  // namespace hfpc::task
