// SPDX-License-Identifier: Apache-2.0
#include "control/hybrid_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/require.hpp"
#include "model/zyz.hpp"

namespace hfpc::control {

namespace {

Vector6 mask_to_vector(const DofMask& mask) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v(i) = mask[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  return v;
}

}  // namespace

struct HybridController::Model {
  explicit Model(const model::RobotModel& robot_model) : robot(&robot_model), data(robot_model) {}
  const model::RobotModel* robot;
  model::RobotData data;
  model::CycleFrames frames{};
  model::CycleTerms terms{};
  model::TableFrame table{};
};

HybridController::HybridController() = default;
HybridController::~HybridController() = default;
HybridController::HybridController(HybridController&&) noexcept = default;
HybridController& HybridController::operator=(HybridController&&) noexcept = default;

void HybridController::configure(const model::RobotModel& model, const HybridControllerConfig& config) {
  config.validate();
  auto m = std::make_unique<Model>(model);
  m->frames = {model.frame_id(config.sensor_frame), model.frame_id(config.palm_frame),
               model.frame_id(config.link4_frame.empty() ? model.body_names()[3] : config.link4_frame),
               model.frame_id(config.link5_frame.empty() ? model.body_names()[4] : config.link5_frame)};
  m->table = model::TableFrame::from_offset(config.p_ws_b_m);
  m_ = std::move(m);
  config_ = config;
  gains_ = gains_target_ = config.gains;
  force_weight_target_ = mask_to_vector(config.force_controlled);
  rates_.set_time_constant(config.velocity_smoothing_time_constant_s);
  limiter_.configure(model.limits().torque_max_Nm, config.max_torque_rate_Nm_per_s);
  observer_.set_gain(config.observer_gain_per_s);
  stiffness_.configure(config.stiffness_estimator);
  oscillation_.configure(config.oscillation_monitor);
  active_ = false;
  status_ = {};
  status_.reason = ControlReason::not_active;
}

bool HybridController::compute_terms(const JointVector& q, const JointVector& qd) {
  if (terms_source_.compute)
    terms_source_.compute(terms_source_.context, q, qd, m_->terms);
  else
    model::compute_cycle_terms(*m_->robot, m_->data, m_->frames, q, qd, m_->terms);
  const bool state_ok = compute_operational_state(m_->terms, m_->table, qd, config_.min_abs_sin_theta, op_);
  status_.abs_sin_theta = op_.abs_sin_theta;
  if (!state_ok) {
    status_.reason = ControlReason::zyz_singularity;
    return false;
  }
  const bool lambda_ok = compute_inner_loop_matrices(m_->terms.mass_matrix, m_->terms.J_s, op_.J_A_ws,
                                                     config_.min_lambda_eigenvalue, matrices_);
  status_.min_lambda_eigenvalue = matrices_.min_eig_lambda_S_inv;
  if (!lambda_ok) {
    status_.reason = ControlReason::lambda_singular;
    return false;
  }
  return true;
}

Outcome HybridController::activate(const RobotMeasurement& measurement, const Wrench& contact_wrench_s,
                                   const JointVector& tau_previous_Nm) {
  if (!m_) return {false, ControlReason::not_configured, "HybridController: activate() before configure()"};
  const JointVector& q = measurement.q_msr_rad;
  if (!q.allFinite() || !contact_wrench_s.allFinite()) {
    return {false, ControlReason::non_finite, "HybridController: non-finite joint positions or contact wrench"};
  }
  if (!compute_terms(q, JointVector::Zero())) {
    const ControlReason reason = status_.reason;
    const std::string detail =
        reason == ControlReason::zyz_singularity
            ? "|sin theta| of R_ws_ee = " + std::to_string(op_.abs_sin_theta) +
                  " below min_abs_sin_theta = " + std::to_string(config_.min_abs_sin_theta)
            : "smallest eigenvalue of J_S B^-1 J_S' = " + std::to_string(matrices_.min_eig_lambda_S_inv) +
                  " below min_lambda_eigenvalue = " + std::to_string(config_.min_lambda_eigenvalue);
    return {false, reason, std::string("HybridController: activation refused: ") + to_string(reason) + ": " + detail};
  }
  rates_.reset(q);
  pose_traj_.hold(op_.x_ws);
  pose_traj_.sample(measurement.time_s, ref_);
  // The force reference starts at the measured F (eq. 8).
  force_traj_.hold(
      dual_force_ws(m_->terms, m_->table, hand_wrench_at_s_b(m_->terms, contact_wrench_s), op_.x_ws.tail<3>()));
  force_weight_ = force_weight_target_;
  force_integral_m_s2_.setZero();
  force_integral_limit_m_s2_ = config_.force_integral_limit_m_s2;
  gains_ = gains_target_;
  l4_offset_m_ = std::isnan(config_.link4_height_offset_m)
                     ? m_->terms.T_b_l4.translation().z() - m_->terms.T_b_ee.translation().z()
                     : config_.link4_height_offset_m;
  l5_phi_des_rad_ = std::isnan(config_.link5_phi_des_rad) ? model::rotation_to_zyz(m_->terms.T_b_l5.linear())(2)
                                                          : config_.link5_phi_des_rad;
  q_posture_ref_rad_ = q;
  limiter_.reset(tau_previous_Nm);
  observer_.reset(m_->terms.mass_matrix, JointVector::Zero());
  recent_commands_Nm_.fill(tau_previous_Nm);
  recent_head_ = 0;
  stiffness_.reset();
  oscillation_.reset();
  command_.tau_add_Nm = tau_previous_Nm;
  last_t_s_ = measurement.time_s;
  active_ = true;
  status_.reason = ControlReason::ok;
  return {};
}

void HybridController::deactivate() {
  active_ = false;
  force_integral_enabled_ = false;
  force_integral_m_s2_.setZero();
  force_integral_limit_m_s2_ = config_.force_integral_limit_m_s2;
  status_.reason = ControlReason::not_active;
  command_.tau_add_Nm.setZero();
}

const RobotCommand& HybridController::hold(double dt_s, const JointVector& qd, ControlReason reason) {
  status_.reason = reason;
  JointVector tau = -config_.hold_damping_Nms_per_rad * qd;
  if (!tau.allFinite()) tau.setZero();
  OutputLimitFlags flags;
  command_.tau_add_Nm = limiter_.apply(tau, dt_s, flags);
  status_.torque_saturated = flags.torque_saturated;
  status_.rate_limited = flags.rate_limited;
  status_.a_cmd_ws.setZero();
  return command_;
}

JointVector HybridController::null_space_torque(const JointVector& q, const JointVector& qd, double& z_l4_des) {
  z_l4_des = m_->terms.T_b_ee.translation().z() + l4_offset_m_;
  if (config_.null_space == NullSpaceTask::joint_posture)
    return joint_posture_torque(q, qd, q_posture_ref_rad_, gains_.joint_posture);
  return internal_motion_torque(m_->terms, qd, z_l4_des, l5_phi_des_rad_, gains_.internal_motion,
                                config_.min_abs_sin_theta, im_);
}

void HybridController::filter_gains(double dt_s) {
  // Run-time changes: first-order filters on gains and the selection blend.
  first_order_toward(gains_.stiffness, gains_target_.stiffness, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.damping, gains_target_.damping, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.force_gain, gains_target_.force_gain, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.force_damping, gains_target_.force_damping, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.force_integral_gain, gains_target_.force_integral_gain, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.internal_motion.k_p_z, gains_target_.internal_motion.k_p_z, dt_s,
                     config_.gain_time_constant_s);
  first_order_toward(gains_.internal_motion.k_p_att, gains_target_.internal_motion.k_p_att, dt_s,
                     config_.gain_time_constant_s);
  first_order_toward(gains_.internal_motion.k_d, gains_target_.internal_motion.k_d, dt_s, config_.gain_time_constant_s);
  first_order_toward(gains_.joint_posture.K_q_Nm_per_rad, gains_target_.joint_posture.K_q_Nm_per_rad, dt_s,
                     config_.gain_time_constant_s);
  first_order_toward(gains_.joint_posture.D_q_Nms_per_rad, gains_target_.joint_posture.D_q_Nms_per_rad, dt_s,
                     config_.gain_time_constant_s);
  const double max_blend_step = config_.selection_switch_time_s > 0.0 ? dt_s / config_.selection_switch_time_s : 1.0;
  force_weight_ += (force_weight_target_ - force_weight_).cwiseMax(-max_blend_step).cwiseMin(max_blend_step);
}

Vector6 HybridController::commanded_acceleration(const Vector6& force_ws, const Vector6& force_error, double dt_s,
                                                 double& force_gain_scale) {
  // Eq. 8, every DoF with both laws, blended by the selection weight.
  Vector6 x_error = ref_.position - op_.x_ws;
  for (int i = 3; i < 6; ++i) x_error(i) = model::wrap_angle(x_error(i));
  Vector6 a_position = ref_.acceleration + gains_.damping.cwiseProduct(ref_.velocity - op_.xdot_ws) +
                       gains_.stiffness.cwiseProduct(x_error);
  for (int i = 0; i < 6; ++i) {
    if (config_.position_force_feedback[static_cast<std::size_t>(i)]) a_position(i) -= force_ws(i);
  }
  // Stiffness scheduling: K_f and K_i along z scaled by design / estimated stiffness (stiffer contacts only).
  force_gain_scale = 1.0;
  Vector6 force_damping = gains_.force_damping;
  if (config_.stiffness_scheduling && force_weight_(2) >= 1.0) {
    const double k_N_m = stiffness_.update(op_.x_ws(2), -force_ws(2));
    force_gain_scale = std::clamp(config_.design_stiffness_N_m / k_N_m, config_.min_force_gain_scale, 1.0);
    // Damping against a limit cycle: B_f raised with the oscillation monitor's level, in proportion to the gain
    // scale: where the scheduling has already lowered K_f, extra B_f costs the margin (docs/control.md).
    const double level = oscillation_.update(force_error(2), dt_s) * force_gain_scale;
    force_damping(2) += level * std::max(config_.oscillation_force_damping_per_s - force_damping(2), 0.0);
  } else {
    oscillation_.reset();
  }
  status_.force_damping_z_per_s = force_damping(2);
  Vector6 force_gain = gains_.force_gain, force_integral_gain = gains_.force_integral_gain;
  force_gain(2) *= force_gain_scale;
  force_integral_gain(2) *= force_gain_scale;
  // Integral action (docs/control.md, "Integral action"): a_I += K_i (F_des - F) dt on DoFs fully under force
  // control, frozen while the last output was saturated or rate limited, clamped to +-force_integral_limit_m_s2.
  const bool output_limited = status_.torque_saturated || status_.rate_limited;
  for (int i = 0; i < 6; ++i) {
    if (!force_integral_enabled_ || force_weight_(i) < 1.0) {
      force_integral_m_s2_(i) = 0.0;
    } else if (!output_limited) {
      const double limit = force_integral_limit_m_s2_;
      force_integral_m_s2_(i) =
          std::clamp(force_integral_m_s2_(i) + force_integral_gain(i) * force_error(i) * dt_s, -limit, limit);
    }
  }
  // Eq. 8's force law plus the integral: a = -B_f xd + K_f (F_des - F) + a_I.
  const Vector6 a_force =
      -force_damping.cwiseProduct(op_.xdot_ws) + force_gain.cwiseProduct(force_error) + force_integral_m_s2_;
  return force_weight_.cwiseProduct(a_force) + (Vector6::Ones() - force_weight_).cwiseProduct(a_position);
}

JointVector HybridController::disturbance_compensation(const JointVector& qd, const Wrench& w_S_b,
                                                       const Wrench* observer_contact_wrench_s, double dt_s,
                                                       JointVector& disturbance_Nm) {
  // Disturbance compensation: the command that acted and the sensed contact torque (environment on hand) are known.
  const Wrench w_S_observer_b = observer_contact_wrench_s != nullptr && observer_contact_wrench_s->allFinite()
                                    ? hand_wrench_at_s_b(m_->terms, *observer_contact_wrench_s)
                                    : w_S_b;
  JointVector tau_contact_Nm;
  tau_contact_Nm.noalias() = -(m_->terms.J_s.transpose() * w_S_observer_b);
  // The command that acted over the last cycle: the one sent observer_command_delay_cycles before the last.
  const std::size_t n = recent_commands_Nm_.size();
  const JointVector& tau_acting_Nm =
      recent_commands_Nm_[(recent_head_ + n - static_cast<std::size_t>(config_.observer_command_delay_cycles)) % n];
  disturbance_Nm = observer_.update(m_->terms.mass_matrix, qd, tau_acting_Nm, tau_contact_Nm, m_->terms.coriolis, dt_s);
  // Cancelled while z is force-controlled (in contact), faded with the selection blend: in free space (before the
  // touch, in the retreat) the light wrist with the observer is not robust to two cycles of delay (docs/control.md).
  JointVector compensation_Nm = JointVector::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    if (config_.compensated_joints[static_cast<std::size_t>(j)])
      compensation_Nm(j) = -force_weight_(2) *
                           std::clamp(disturbance_Nm(j), -config_.compensation_limit_Nm, config_.compensation_limit_Nm);
  }
  return compensation_Nm;
}

void HybridController::publish_status(const Vector6& a_cmd, const Vector6& force_ws, const Vector6& force_ref,
                                      const Vector6& force_error, double z_l4_des, const OutputLimitFlags& flags,
                                      const JointVector& disturbance_Nm, const JointVector& compensation_Nm,
                                      double force_gain_scale) {
  status_.reason = ControlReason::ok;
  status_.x_ws = op_.x_ws;
  status_.xdot_ws = op_.xdot_ws;
  status_.x_ref_ws = ref_.position;
  status_.xdot_ref_ws = ref_.velocity;
  status_.a_cmd_ws = a_cmd;
  status_.force_ws = force_ws;
  status_.force_ref_ws = force_ref;
  status_.force_error_ws = force_error;
  status_.force_weight = force_weight_;
  status_.force_integral_m_s2 = force_integral_m_s2_;
  status_.force_integral_enabled = force_integral_enabled_;
  status_.x_im = im_.x_im;
  status_.z_l4_des_m = z_l4_des;
  status_.torque_saturated = flags.torque_saturated;
  status_.rate_limited = flags.rate_limited;
  recent_head_ = (recent_head_ + 1) % recent_commands_Nm_.size();
  recent_commands_Nm_[recent_head_] = command_.tau_add_Nm;
  status_.disturbance_Nm = disturbance_Nm;
  status_.compensation_Nm = compensation_Nm;
  status_.contact_stiffness_N_m = stiffness_.stiffness_N_m();
  status_.force_gain_scale = force_gain_scale;
  status_.force_oscillation_rms_N = oscillation_.rms_N();
}

const RobotCommand& HybridController::update(double t_s, double dt_s, const RobotMeasurement& measurement,
                                             const Wrench& contact_wrench_s, const Wrench* observer_contact_wrench_s) {
  if (!active_) {
    command_.tau_add_Nm.setZero();
    return command_;
  }
  const JointVector& q = measurement.q_msr_rad;
  if (!q.allFinite() || !(dt_s > 0.0) || !std::isfinite(t_s))
    return hold(dt_s, rates_.velocity(), ControlReason::non_finite);
  rates_.update(q, dt_s);
  const JointVector& qd = rates_.velocity();
  if (!compute_terms(q, qd)) return hold(dt_s, qd, status_.reason);
  last_t_s_ = t_s;

  filter_gains(dt_s);

  // Contact wrench: w_S of eq. 9/18 is the hand on the environment at S, base axes (model/robot_io.hpp).
  const Wrench w_S_b = hand_wrench_at_s_b(m_->terms, contact_wrench_s);
  if (!w_S_b.allFinite()) return hold(dt_s, qd, ControlReason::non_finite);
  const Vector6 force_ws = dual_force_ws(m_->terms, m_->table, w_S_b, op_.x_ws.tail<3>());

  pose_traj_.sample(t_s, ref_);
  Vector6 force_ref, force_ref_rate;
  force_traj_.sample(t_s, force_ref, force_ref_rate);

  const Vector6 force_error = force_ref - force_ws;
  double force_gain_scale = 1.0;
  const Vector6 a_cmd = commanded_acceleration(force_ws, force_error, dt_s, force_gain_scale);

  double z_l4_des = 0.0;
  const JointVector gamma_0 = null_space_torque(q, qd, z_l4_des);
  JointVector disturbance_Nm;
  const JointVector compensation_Nm =
      disturbance_compensation(qd, w_S_b, observer_contact_wrench_s, dt_s, disturbance_Nm);
  const JointVector tau =
      inner_loop_torque(m_->terms.coriolis, m_->terms.J_s, matrices_, a_cmd, op_.J_A_dot_qd_ws, w_S_b, gamma_0) +
      compensation_Nm;
  if (!tau.allFinite()) return hold(dt_s, qd, ControlReason::non_finite);

  OutputLimitFlags flags;
  command_.tau_add_Nm = limiter_.apply(tau, dt_s, flags);
  publish_status(a_cmd, force_ws, force_ref, force_error, z_l4_des, flags, disturbance_Nm, compensation_Nm,
                 force_gain_scale);
  return command_;
}

void HybridController::set_pose_target(double t_s, const Vector6& x_goal_ws, double duration_s) {
  ReferenceSample<6> now;
  pose_traj_.sample(t_s, now);
  Vector6 goal = x_goal_ws;
  // Attitude goals along the shortest wrapped path from the current reference.
  for (int i = 3; i < 6; ++i) goal(i) = now.position(i) + model::wrap_angle(x_goal_ws(i) - now.position(i));
  pose_traj_.plan(t_s, now.position, now.velocity, now.acceleration, goal, duration_s);
}

void HybridController::set_force_target(double t_s, const Vector6& force_goal_ws, double duration_s) {
  Vector6 value, rate;
  force_traj_.sample(t_s, value, rate);
  force_traj_.plan(t_s, value, rate, force_goal_ws, duration_s);
}

void HybridController::set_pressing_force(double t_s, double pressing_force_N, double duration_s) {
  Vector6 value, rate;
  force_traj_.sample(t_s, value, rate);
  Vector6 goal = force_traj_.goal();
  goal(2) = -pressing_force_N;
  force_traj_.plan(t_s, value, rate, goal, duration_s);
}

void HybridController::set_gains(const HybridGains& gains) {
  gains.validate();
  gains_target_ = gains;
}

void HybridController::set_force_integral_limit(double limit_m_s2) {
  force_integral_limit_m_s2_ = std::isfinite(limit_m_s2) && limit_m_s2 >= 0.0 ? limit_m_s2 : 0.0;
}

void HybridController::set_force_integral(bool enabled) {
  if (enabled != force_integral_enabled_) force_integral_m_s2_.setZero();
  force_integral_enabled_ = enabled;
}

void HybridController::set_force_selection(const DofMask& force_controlled) {
  const Vector6 target = mask_to_vector(force_controlled);
  if (active_) {
    // DoFs leaving force control: the position reference of that DoF restarts at the measured state; DoFs
    // entering force control: the force reference restarts at the measured force. The blend does the rest.
    ReferenceSample<6> now;
    pose_traj_.sample(last_t_s_, now);
    Vector6 goal = pose_traj_.goal();
    Vector6 force_value, force_rate;
    force_traj_.sample(last_t_s_, force_value, force_rate);
    Vector6 force_goal = force_traj_.goal();
    for (int i = 0; i < 6; ++i) {
      if (target(i) == force_weight_target_(i)) continue;
      if (target(i) == 0.0) {
        now.position(i) = op_.x_ws(i);
        now.velocity(i) = 0.0;
        now.acceleration(i) = 0.0;
        goal(i) = op_.x_ws(i);
      } else {
        force_value(i) = status_.force_ws(i);
        force_rate(i) = 0.0;
        force_goal(i) = status_.force_ws(i);
      }
    }
    const double remaining = std::max(pose_traj_.end_time_s() - last_t_s_, 0.0);
    pose_traj_.plan(last_t_s_, now.position, now.velocity, now.acceleration, goal, remaining);
    const double remaining_force = std::max(force_traj_.end_time_s() - last_t_s_, 0.0);
    force_traj_.plan(last_t_s_, force_value, force_rate, force_goal, remaining_force);
  }
  force_weight_target_ = target;
}

}  // namespace hfpc::control
