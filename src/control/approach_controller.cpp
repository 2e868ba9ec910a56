// SPDX-License-Identifier: Apache-2.0
#include "control/approach_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "model/require.hpp"

namespace hfpc::control {

namespace {

constexpr Require require{"ApproachControllerConfig"};

/// Damped least squares on the geometric Jacobian of E, each step clamped into the joint limits (with margin).
JointVector damped_least_squares_ik(const model::RobotModel& model, model::RobotData& data, model::FrameId palm,
                                    const Pose& T_b_goal, const JointVector& q_start, const JointVector& q_lo,
                                    const JointVector& q_hi, const ApproachControllerConfig& config) {
  JointVector q = q_start.cwiseMax(q_lo).cwiseMin(q_hi);
  Jacobian J;
  constexpr double kDamping = 0.05;
  constexpr double kMaxStepRad = 0.2;
  for (int iteration = 0; iteration < 500; ++iteration) {
    model::forward_kinematics(model, data, q);
    const Pose T = model::frame_pose(model, data, palm);
    Vector6 error;
    error.head<3>() = T_b_goal.translation() - T.translation();
    const Eigen::AngleAxisd rotation_error(T_b_goal.linear() * T.linear().transpose());
    error.tail<3>() = rotation_error.angle() * rotation_error.axis();
    if (error.head<3>().norm() < 0.1 * config.ik_position_tolerance_m &&
        error.tail<3>().norm() < 0.1 * config.ik_orientation_tolerance_rad) {
      break;
    }
    model::frame_jacobian(model, data, palm, J);
    const Matrix6 JJt = J * J.transpose() + kDamping * kDamping * Matrix6::Identity();
    JointVector dq = J.transpose() * JJt.llt().solve(error);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > kMaxStepRad) dq *= kMaxStepRad / largest;
    q = (q + dq).cwiseMax(q_lo).cwiseMin(q_hi);
  }
  return q;
}

}  // namespace

void ApproachControllerConfig::validate() const {
  require(kKp, "k_p", k_p);
  require(kKd, "k_d", k_d);
  require(p_ws_b_m.allFinite(), "p_ws_b_m", "finite");
  require(std::isfinite(velocity_smoothing_time_constant_s) && velocity_smoothing_time_constant_s >= 0.0,
          "velocity_smoothing_time_constant_s", "finite and >= 0 s");
  require(max_torque_rate_Nm_per_s > 0.0, "max_torque_rate_Nm_per_s", "> 0 (Nm/s)");
  require(joint_limit_margin_rad >= 0.0 && joint_limit_margin_rad < 0.5, "joint_limit_margin_rad", "in [0, 0.5) rad");
  require(velocity_limit_fraction > 0.0 && velocity_limit_fraction <= 1.0, "velocity_limit_fraction", "in (0, 1]");
  require(ik_seeds >= 1 && ik_seeds <= 100, "ik_seeds", "in [1, 100]");
  require(ik_position_tolerance_m > 0.0, "ik_position_tolerance_m", "> 0");
  require(ik_orientation_tolerance_rad > 0.0, "ik_orientation_tolerance_rad", "> 0");
}

IkSolution solve_ik(const model::RobotModel& model, const Pose& T_b_ee_goal, const JointVector& q_seed,
                    const ApproachControllerConfig& config) {
  const model::JointLimits& limits = model.limits();
  const JointVector q_lo = limits.position_min_rad + JointVector::Constant(config.joint_limit_margin_rad);
  const JointVector q_hi = limits.position_max_rad - JointVector::Constant(config.joint_limit_margin_rad);
  model::RobotData data(model);
  const model::FrameId palm = model.frame_id(config.palm_frame);

  IkSolution best;
  best.outcome = {false, ControlReason::ik_failed, ""};
  double best_distance = std::numeric_limits<double>::infinity();
  bool any_converged = false;
  std::string outside_detail;
  for (int k = 0; k < config.ik_seeds; ++k) {
    // Seed 0: current q; then deterministic perturbations of growing size, clamped into the limits.
    JointVector q0 = q_seed;
    if (k > 0) {
      for (int i = 0; i < kNumJoints; ++i) q0(i) = q_seed(i) + 0.4 * k * std::sin(1.7 * (i + 1) * k + 0.3 * k);
    }
    const JointVector q = damped_least_squares_ik(model, data, palm, T_b_ee_goal, q0, q_lo, q_hi, config);
    model::forward_kinematics(model, data, q);
    const Pose T = model::frame_pose(model, data, palm);
    const double position_error = (T.translation() - T_b_ee_goal.translation()).norm();
    const double orientation_error = Eigen::AngleAxisd(T.linear().transpose() * T_b_ee_goal.linear()).angle();
    if (!(position_error < config.ik_position_tolerance_m && orientation_error < config.ik_orientation_tolerance_rad)) {
      continue;
    }
    any_converged = true;
    int violating = -1;
    for (int i = 0; i < kNumJoints && violating < 0; ++i) {
      if (q(i) < limits.position_min_rad(i) + config.joint_limit_margin_rad ||
          q(i) > limits.position_max_rad(i) - config.joint_limit_margin_rad) {
        violating = i;
      }
    }
    if (violating >= 0) {
      outside_detail =
          "joint " + model.joint_names()[static_cast<std::size_t>(violating)] + " at " + std::to_string(q(violating)) +
          " rad outside [" + std::to_string(limits.position_min_rad(violating) + config.joint_limit_margin_rad) + ", " +
          std::to_string(limits.position_max_rad(violating) - config.joint_limit_margin_rad) + "] (limits with margin)";
      continue;
    }
    const double distance = (q - q_seed).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best.q_rad = q;
      best.position_error_m = position_error;
      best.orientation_error_rad = orientation_error;
      best.outcome = {};
    }
  }
  if (!best.outcome.ok) {
    if (any_converged) {
      best.outcome = {false, ControlReason::ik_outside_limits,
                      "IK: every solution found violates the joint limits: " + outside_detail};
    } else {
      best.outcome = {false, ControlReason::ik_failed,
                      "IK: no solution within " + std::to_string(config.ik_position_tolerance_m) + " m / " +
                          std::to_string(config.ik_orientation_tolerance_rad) + " rad from " +
                          std::to_string(config.ik_seeds) + " seeds inside the joint limits (goal unreachable?)"};
    }
  }
  return best;
}

struct ApproachController::Model {
  explicit Model(const model::RobotModel& robot_model) : robot(&robot_model), data(robot_model) {}
  const model::RobotModel* robot;
  model::RobotData data;
  model::TableFrame table{};
};

ApproachController::ApproachController() = default;
ApproachController::~ApproachController() = default;
ApproachController::ApproachController(ApproachController&&) noexcept = default;
ApproachController& ApproachController::operator=(ApproachController&&) noexcept = default;

void ApproachController::configure(const model::RobotModel& model, const ApproachControllerConfig& config) {
  config.validate();
  model.frame_id(config.palm_frame);
  auto m = std::make_unique<Model>(model);
  m->table = model::TableFrame::from_offset(config.p_ws_b_m);
  m_ = std::move(m);
  config_ = config;
  rates_.set_time_constant(config.velocity_smoothing_time_constant_s);
  limiter_.configure(model.limits().torque_max_Nm, config.max_torque_rate_Nm_per_s);
  active_ = false;
  status_ = {};
  status_.reason = ControlReason::not_active;
}

Outcome ApproachController::activate(const RobotMeasurement& measurement, const JointVector& tau_previous_Nm) {
  if (!m_) return {false, ControlReason::not_configured, "ApproachController: activate() before configure()"};
  if (!measurement.q_msr_rad.allFinite()) {
    return {false, ControlReason::non_finite, "ApproachController: non-finite joint positions"};
  }
  rates_.reset(measurement.q_msr_rad);
  traj_.hold(measurement.q_msr_rad);
  limiter_.reset(tau_previous_Nm);
  command_.tau_add_Nm = tau_previous_Nm;
  active_ = true;
  status_.reason = ControlReason::ok;
  return {};
}

Outcome ApproachController::plan_to_joints(double t_s, const JointVector& q_goal_rad, double duration_s) {
  if (!m_) return {false, ControlReason::not_configured, "ApproachController: plan before configure()"};
  if (!(duration_s > 0.0)) throw std::invalid_argument("ApproachController: duration_s must be > 0");
  const model::JointLimits& limits = m_->robot->limits();
  for (int i = 0; i < kNumJoints; ++i) {
    if (q_goal_rad(i) < limits.position_min_rad(i) + config_.joint_limit_margin_rad ||
        q_goal_rad(i) > limits.position_max_rad(i) - config_.joint_limit_margin_rad) {
      return {false, ControlReason::ik_outside_limits,
              "ApproachController: goal of joint " + m_->robot->joint_names()[static_cast<std::size_t>(i)] + " = " +
                  std::to_string(q_goal_rad(i)) + " rad outside its limits with margin"};
    }
  }
  ReferenceSample<kNumJoints> now;
  traj_.sample(t_s, now);
  QuinticTrajectory<kNumJoints> candidate;
  candidate.plan(t_s, now.position, now.velocity, now.acceleration, q_goal_rad, duration_s);
  // Peak speed on a fine grid of the candidate (start state may be moving).
  ReferenceSample<kNumJoints> s;
  for (int k = 0; k <= 200; ++k) {
    candidate.sample(t_s + duration_s * k / 200.0, s);
    for (int i = 0; i < kNumJoints; ++i) {
      const double v_max = config_.velocity_limit_fraction * limits.velocity_max_rad_s(i);
      if (std::abs(s.velocity(i)) > v_max) {
        return {false, ControlReason::trajectory_too_fast,
                "ApproachController: joint " + m_->robot->joint_names()[static_cast<std::size_t>(i)] + " would reach " +
                    std::to_string(std::abs(s.velocity(i))) + " rad/s > " + std::to_string(v_max) + " rad/s in " +
                    std::to_string(duration_s) + " s: use a longer duration"};
      }
    }
  }
  traj_ = candidate;
  return {};
}

Outcome ApproachController::plan_to(double t_s, const Pose& T_b_ee_goal, double duration_s) {
  if (!m_) return {false, ControlReason::not_configured, "ApproachController: plan before configure()"};
  ReferenceSample<kNumJoints> now;
  traj_.sample(t_s, now);
  const IkSolution ik = solve_ik(*m_->robot, T_b_ee_goal, now.position, config_);
  if (!ik.outcome.ok) return ik.outcome;
  return plan_to_joints(t_s, ik.q_rad, duration_s);
}

Outcome ApproachController::plan_to_ws(double t_s, const Pose& T_ws_ee_goal, double duration_s) {
  if (!m_) return {false, ControlReason::not_configured, "ApproachController: plan before configure()"};
  return plan_to(t_s, m_->table.T_b_ws() * T_ws_ee_goal, duration_s);
}

void ApproachController::deactivate() {
  active_ = false;
  status_.reason = ControlReason::not_active;
  command_.tau_add_Nm.setZero();
}

const RobotCommand& ApproachController::update(double t_s, double dt_s, const RobotMeasurement& measurement) {
  if (!active_) {
    command_.tau_add_Nm.setZero();
    return command_;
  }
  const JointVector& q = measurement.q_msr_rad;
  OutputLimitFlags flags;
  if (!q.allFinite() || !(dt_s > 0.0) || !std::isfinite(t_s)) {
    status_.reason = ControlReason::non_finite;
    command_.tau_add_Nm = limiter_.apply(JointVector::Zero(), dt_s, flags);
    return command_;
  }
  rates_.update(q, dt_s);
  const JointVector& qd = rates_.velocity();
  model::RobotData& data = m_->data;
  model::forward_kinematics(*m_->robot, data, q, qd);
  const JointMatrix& B = model::compute_mass_matrix(*m_->robot, data);
  const JointVector& Cqd = model::compute_coriolis(*m_->robot, data);
  traj_.sample(t_s, ref_);
  const JointVector e = ref_.position - q;
  const JointVector e_dot = ref_.velocity - qd;
  // Report section 5: tau = C qd + B (qdd_d + K_d e_dot + K_p e), no gravity.
  JointVector tau = Cqd;
  tau.noalias() += B * (ref_.acceleration + config_.k_d * e_dot + config_.k_p * e);
  command_.tau_add_Nm = limiter_.apply(tau, dt_s, flags);
  status_.reason = tau.allFinite() ? ControlReason::ok : ControlReason::non_finite;
  status_.q_ref_rad = ref_.position;
  status_.qd_ref_rad_s = ref_.velocity;
  status_.q_error_rad = e;
  status_.torque_saturated = flags.torque_saturated;
  status_.rate_limited = flags.rate_limited;
  status_.trajectory_done = t_s >= traj_.end_time_s();
  return command_;
}

}  // namespace hfpc::control
