// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_cycle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/zyz.hpp"

namespace hfpc::app {

ScenarioCycle::ScenarioCycle(const model::RobotModel& model, task::ContactTask& task, task::Supervisor& supervisor,
                             const sim::SimulatedRobot* truth, RunLog* log, io::ProgressBar& progress,
                             std::size_t max_cycles, const task::PhasePlan& plan, int log_every_n_cycles)
    : model_(model),
      task_(task),
      supervisor_(supervisor),
      truth_(truth),
      log_(log),
      log_every_n_cycles_(static_cast<std::uint64_t>(std::max(log_every_n_cycles, 1))),
      progress_(progress),
      plan_(plan) {
  records_.reserve(max_cycles);
}

std::optional<RobotCommand> ScenarioCycle::update(const CycleContext& cycle) {
  const RobotMeasurement& raw = cycle.measurement;
  // Single-sample F/T outliers and encoder glitches are rejected before anything uses the measurement.
  measurement_ = raw;
  measurement_.ft_raw_s = supervisor_.filter_ft(raw.ft_raw_s);
  // A reading the supervisor replaced (an outlier) replaces the cycle's mean as well.
  if (measurement_.ft_raw_s != raw.ft_raw_s) measurement_.ft_cycle_mean_s = measurement_.ft_raw_s;
  measurement_.q_msr_rad = supervisor_.filter_q(raw.q_msr_rad);
  // The task runs on the robot's clock; logs and metrics count from the start of the loop.
  const double t_robot = measurement_.time_s;
  if (cycle.interrupt_requested) task_.request_safe_stop(t_robot, "interrupted (SIGINT)");
  if (cycle.time_limit_reached) task_.request_safe_stop(t_robot, "scenario time limit reached");
  RobotCommand command = task_.update(t_robot, cycle.dt_s, measurement_);
  if (!command.tau_add_Nm.allFinite()) {
    extremes_.nan_torque = true;
    command.tau_add_Nm.setZero();
  }
  const task::SupervisorVerdict verdict = supervisor_.check(t_robot, cycle.dt_s, raw, task_.status(), command);
  if (!verdict.ok() && !task_.safe_stopped()) task_.request_safe_stop(t_robot, verdict.reason);
  // The robot no longer takes the command (FRI left command mode): the task cannot stop it safely; end here.
  if (!raw.torque_accepted) return std::nullopt;
  return command;
}

void ScenarioCycle::record(const CycleContext& cycle, const RobotCommand& sent, double step_us) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  sim::GroundTruth truth;
  if (truth_ != nullptr) truth = truth_->ground_truth();
  const sim::GroundTruth* known = truth_ != nullptr ? &truth : nullptr;
  const task::TaskStatus& st = task_.status();
  const Wrench& true_ws = truth.contact_wrench_ws_at_palm;
  const Vector3 e_xyz = st.x_ref_ws.head<3>() - st.x_ws.head<3>();
  const Matrix3 R_err =
      model::zyz_to_rotation(st.x_ref_ws.tail<3>()).transpose() * model::zyz_to_rotation(st.x_ws.tail<3>());
  const double orientation_error_deg = Eigen::AngleAxisd(R_err).angle() * 180.0 / std::numbers::pi;
  records_.push_back({cycle.t_s, st.pressing_force_ref_N, st.pressing_force_N, known ? true_ws(2) : kNaN,
                      known ? true_ws.head<3>().norm() : kNaN, 1000.0 * e_xyz.head<2>().norm(), orientation_error_deg,
                      step_us, st.in_window, st.phase});

  if (known) {
    record_truth(truth);
    const bool holding_before = grasp_.hold_started;
    track_grasp(truth);
    if (grasp_.hold_started && !holding_before) hold_start_t_s_ = cycle.t_s;
    if (on_hold_ && grasp_.hold_started && cycle.t_s - hold_start_t_s_ >= 1.0) {
      on_hold_();
      on_hold_ = nullptr;
    }
  }
  RunExtremes& x = extremes_;
  x.min_supervisor_clearance_m = std::min(x.min_supervisor_clearance_m, supervisor_.link_clearance_m());
  for (int j = 0; j < kNumJoints; ++j)
    x.max_torque_ratio = std::max(x.max_torque_ratio, std::abs(sent.tau_add_Nm[j]) / model_.limits().torque_max_Nm[j]);

  if (log_ != nullptr && cycle.index % log_every_n_cycles_ == 0) write_row(cycle.t_s, sent, step_us, known, e_xyz);
  const task::Phase phase = task_.phase();
  const std::vector<task::PhaseEvent>& events = task_.events();
  const double in_phase_s = events.empty() ? cycle.t_s : measurement_.time_s - events.back().t_s;
  const double remaining_s = task_.safe_stopped()
                                 ? plan_.remaining_in_safe_stop_s(phase, in_phase_s)
                                 : plan_.remaining_s(task_.step_index(), measurement_.time_s - task_.step_start_s());
  progress_.update(cycle.t_s, cycle.t_s + remaining_s, task::to_string(phase));
  for (const std::function<void(const CycleRecord&)>& callback : on_record_) callback(records_.back());
}

void ScenarioCycle::record_truth(const sim::GroundTruth& truth) {
  const Wrench& true_ws = truth.contact_wrench_ws_at_palm;
  RunExtremes& x = extremes_;
  x.max_button_travel_m = std::max(x.max_button_travel_m, truth.button_travel_m);
  x.max_true_force_N = std::max(x.max_true_force_N, true_ws.head<3>().norm());
  if (truth.min_link_clearance_m < x.min_link_clearance_m) {
    x.min_link_clearance_m = truth.min_link_clearance_m;
    x.closest_link = truth.closest_link;
  }
  for (std::size_t k = 0; k < x.min_clearance_by_link_m.size(); ++k)
    x.min_clearance_by_link_m[k] = std::min(x.min_clearance_by_link_m[k], truth.link_clearance_m[k]);
  if (truth.link_contact_count > 0) ++x.link_contact_cycles;
}

void ScenarioCycle::track_grasp(const sim::GroundTruth& truth) {
  using task::GraspStage;
  // How far the object may fall below the palm while lifted before it counts as dropped.
  constexpr double kDropHeight_m = 0.02;
  GraspTrack& g = grasp_;
  const task::TaskStatus& st = task_.status();
  const Vector3 p_obj = truth.T_ws_object.translation();
  g.last_z_m = p_obj.z();
  const GraspStage stage = st.grasp_stage;
  if (stage == GraspStage::none) return;
  g.motor_effort_max_Nm = std::max(g.motor_effort_max_Nm, std::abs(measurement_.hand_motor_torque_Nm));
  if (stage == GraspStage::close && !g.attempted) {
    g.attempted = true;
    g.rest_z_m = p_obj.z();
  }
  const Vector3 p_ee = st.x_ws.head<3>();
  const bool lifted = stage == GraspStage::lift || stage == GraspStage::hold || stage == GraspStage::lower ||
                      stage == GraspStage::place;
  if (lifted && !g.lift_started) {
    g.lift_started = true;
    g.lift_start_drop_m = p_ee.z() - p_obj.z();
  }
  if (lifted) {
    g.dropped = g.dropped || (p_ee.z() - p_obj.z()) - g.lift_start_drop_m >= kDropHeight_m;
    if (stage == GraspStage::lift || stage == GraspStage::hold) g.lift_m = std::max(g.lift_m, p_obj.z() - g.rest_z_m);
  }
  if (stage == GraspStage::hold) {
    const Vector3 p_obj_ee = model::zyz_to_rotation(st.x_ws.tail<3>()).transpose() * (p_obj - p_ee);
    if (!g.hold_started) {
      g.hold_started = true;
      g.hold_start_p_ee_m = p_obj_ee;
    }
    g.hold_slip_m = std::max(g.hold_slip_m, (p_obj_ee - g.hold_start_p_ee_m).norm());
    g.closure = measurement_.hand_closure;
  }
}

void ScenarioCycle::write_row(double t_s, const RobotCommand& sent, double step_us, const sim::GroundTruth* truth,
                              const Vector3& e_xyz) {
  using C = RunLogColumn;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const task::TaskStatus& st = task_.status();
  const double force_ref = st.pressing_force_ref_N;
  log_->set<C::t>(t_s);
  log_->set_text<C::phase>(task::to_string(st.phase));
  log_->set<C::q>(measurement_.q_msr_rad);
  log_->set<C::qd_est>(st.qd_estimate_rad_s);
  log_->set<C::tau_cmd>(sent.tau_add_Nm);
  log_->set<C::pose_ws>(st.x_ws);
  log_->set<C::ref_pose_ws>(st.x_ref_ws);
  log_->set<C::ft_ws>(st.contact_wrench_ee_ws);
  log_->set<C::force_ref>(force_ref);
  log_->set<C::force_meas>(st.pressing_force_N);
  log_->set<C::force_err>(force_ref - st.pressing_force_N);
  log_->set<C::ex>(1000.0 * e_xyz.x());
  log_->set<C::ey>(1000.0 * e_xyz.y());
  if (truth != nullptr) {  // without ground truth the log has no such columns
    const Wrench& true_ws = truth->contact_wrench_ws_at_palm;
    log_->set<C::true_ws>(true_ws);
    log_->set<C::force_true>(true_ws(2));
    log_->set<C::force_true_err>(force_ref - true_ws(2));
    const Vector3 p_obj = truth->T_ws_object.translation();
    log_->set<C::obj_x_ws>(p_obj.x());
    log_->set<C::obj_y_ws>(p_obj.y());
    log_->set<C::obj_z_ws>(p_obj.z());
    log_->set<C::obj_yaw>(std::atan2(truth->T_ws_object.linear()(1, 0), truth->T_ws_object.linear()(0, 0)));
    log_->set<C::button_travel>(truth->button_travel_m);
    log_->set<C::pad_compression>(truth->pad_compression_m);
    log_->set<C::link_clearance>(truth->min_link_clearance_m);
    log_->set<C::link_contacts>(truth->link_contact_count);
  }
  log_->set<C::in_window>(st.in_window ? 1.0 : 0.0);
  log_->set<C::torque_saturated>(measurement_.torque_saturated ? 1.0 : 0.0);
  log_->set<C::control_step>(step_us);
  const double supervisor_clearance_m = supervisor_.link_clearance_m();
  log_->set<C::sup_link_clearance>(std::isfinite(supervisor_clearance_m) ? supervisor_clearance_m : kNaN);
  const control::HybridStatus& hybrid = task_.hybrid().status();
  log_->set<C::contact_stiffness_est>(hybrid.contact_stiffness_N_m);
  log_->set<C::force_gain_scale>(hybrid.force_gain_scale);
  log_->set<C::force_oscillation_rms>(hybrid.force_oscillation_rms_N);
  log_->set<C::force_damping_z>(hybrid.force_damping_z_per_s);
  log_->set<C::tau_dob>(hybrid.compensation_Nm);
  log_->end_row();
}

}  // namespace hfpc::app
