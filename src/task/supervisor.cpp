// SPDX-License-Identifier: Apache-2.0
#include "task/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::task {
namespace {

constexpr Require require{"task::SupervisorConfig"};
constexpr std::array<EnumName<FaultCode>, 19> kFaultCodeNames{{
    {FaultCode::none, "ok"},
    {FaultCode::contact_force, "contact force above the safety limit"},
    {FaultCode::joint_torque, "joint torque near its limit"},
    {FaultCode::robot_saturation, "the robot clipped the command at a joint torque limit"},
    {FaultCode::torque_rate, "joint torque command changes too fast"},
    {FaultCode::joint_position, "joint position inside the limit margin"},
    {FaultCode::joint_velocity, "joint velocity above the limit"},
    {FaultCode::workspace, "palm outside the workspace box"},
    {FaultCode::zyz_singularity, "ZYZ singularity of the palm attitude"},
    {FaultCode::lambda_singular, "operational-space inertia Lambda near singular"},
    {FaultCode::controller_non_finite, "controller reports a non-finite value"},
    {FaultCode::non_finite_joint, "non-finite joint measurement"},
    {FaultCode::non_finite_ft, "non-finite F/T reading"},
    {FaultCode::non_finite_command, "non-finite torque command"},
    {FaultCode::stale_ft, "stale F/T reading"},
    {FaultCode::stale_joint, "stale joint measurement"},
    {FaultCode::watchdog, "watchdog: missed or late control cycle"},
    {FaultCode::link_clearance, "a link too close to the table"},
    {FaultCode::robot_not_commanding, "the robot no longer takes the commanded torque (FRI left command mode)"},
}};

SupervisorVerdict fault(FaultCode code, int joint, double value, double limit) {
  return SupervisorVerdict{code, to_string(code), joint, value, limit};
}

template <int N>
bool all_finite(const Eigen::Matrix<double, N, 1>& v) {
  return v.array().isFinite().all();
}

/// Bit-identical comparison (a noisy reading never repeats exactly; NaN never equals itself and is reported
/// separately).
bool identical(const Wrench& a, const Wrench& b) {
  for (int i = 0; i < 6; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

/// The link_clearance fault's reason naming the capsule, as a string that lives as long as the process
/// (SupervisorVerdict::reason is kept): interned once per name at configuration time.
const char* interned_clearance_reason(const std::string& capsule_name) {
  static std::mutex mutex;
  static std::set<std::string> reasons;
  const std::lock_guard<std::mutex> lock(mutex);
  return reasons.insert(capsule_name + " too close to the table").first->c_str();
}

}  // namespace

const char* to_string(FaultCode code) { return enum_name(kFaultCodeNames, code, "unknown fault"); }

int stale_ft_readings(double ft_stale_s, double dt_s) {
  if (!(ft_stale_s > 0.0) || !(dt_s > 0.0)) return 0;
  return std::max(2, static_cast<int>(std::ceil(ft_stale_s / dt_s * (1.0 - 1e-9))));
}

void SupervisorConfig::validate() const {
  // The ranges are the Bound constants of supervisor.hpp; the rules between fields follow them.
  require(kContactForceFactor, "contact_force_factor", contact_force_factor);
  require(kContactForceFloor, "contact_force_floor_N", contact_force_floor_N);
  require(kTorqueLimitFraction, "torque_limit_fraction", torque_limit_fraction);
  require(std::isfinite(torque_rate_limit_Nm_per_s), "torque_rate_limit_Nm_per_s", "finite (<= 0: off)",
          torque_rate_limit_Nm_per_s);
  require(kJointPositionMargin, "joint_position_margin_rad", joint_position_margin_rad);
  require(kVelocityLimitFraction, "velocity_limit_fraction", velocity_limit_fraction);
  constexpr const char* kMinNames[3] = {"workspace_min_ws_m[0]", "workspace_min_ws_m[1]", "workspace_min_ws_m[2]"};
  constexpr const char* kMaxNames[3] = {"workspace_max_ws_m[0]", "workspace_max_ws_m[1]", "workspace_max_ws_m[2]"};
  for (int i = 0; i < 3; ++i) {
    require(kWorkspace, kMinNames[i], workspace_min_ws_m[i]);
    require(kWorkspace, kMaxNames[i], workspace_max_ws_m[i]);
    require(workspace_max_ws_m[i] > workspace_min_ws_m[i], kMaxNames[i], std::string("> ") + kMinNames[i],
            workspace_max_ws_m[i]);
  }
  require(kFtStale, "ft_stale_s", ft_stale_s);
  require(kWatchdogFactor, "watchdog_factor", watchdog_factor);
  require(kFtSpikeForce, "ft_spike_force_N", ft_spike_force_N);
  require(kQGlitch, "q_glitch_rad", q_glitch_rad);
  require(kLinkClearanceMin, "link_clearance_min_m", link_clearance_min_m);
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(table_b_m.min_m[i]) && std::isfinite(table_b_m.max_m[i]) &&
                table_b_m.max_m[i] > table_b_m.min_m[i],
            "table_b_m", "finite, max > min on every axis", table_b_m.max_m[i]);
  }
  require(std::isfinite(ft_spike_torque_Nm) && ft_spike_torque_Nm > 0.0, "ft_spike_torque_Nm", "finite and > 0 Nm",
          ft_spike_torque_Nm);
}

void Supervisor::configure(const model::RobotModel& model, const SupervisorConfig& config) {
  config.validate();
  model_ = &model;
  config_ = config;
  data_ = std::make_unique<model::RobotData>(model);
  for (std::size_t k = 0; k < config.link_capsules.size(); ++k) {
    const model::LinkCapsule& c = config.link_capsules[k];
    capsule_frame_[k] = c.present() ? model.frame_id(c.link) : -1;
    clearance_reason_[k] = c.present() ? interned_clearance_reason(c.name) : "a link too close to the table";
  }
  reset();
}

void Supervisor::reset() {
  have_previous_ = false;
  ft_repeat_count_ = 0;
  ft_started_ = false;
  ft_pending_outlier_ = false;
  rejected_ft_samples_ = 0;
  q_history_ = 0;
  q_previous_rejected_ = false;
  rejected_q_samples_ = 0;
  link_clearance_m_ = std::numeric_limits<double>::infinity();
  closest_link_ = -1;
  first_fault_ = SupervisorVerdict{};
  first_fault_time_s_ = std::numeric_limits<double>::quiet_NaN();
}

SupervisorVerdict Supervisor::check(double t_s, double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                                    const RobotCommand& command) {
  if (model_ == nullptr) return fault(FaultCode::controller_non_finite, -1, 0.0, 0.0);
  // Stale F/T: count consecutive bit-identical raw readings.
  ft_repeat_count_ = have_previous_ && identical(raw.ft_raw_s, previous_ft_) ? ft_repeat_count_ + 1 : 0;
  update_link_clearance(raw.q_msr_rad, status.surface_height_error_m);
  const SupervisorVerdict verdict = evaluate(dt_s, raw, status, command);
  remember(raw, command);
  if (!verdict.ok() && first_fault_.ok()) {
    first_fault_ = verdict;
    first_fault_time_s_ = t_s;
  }
  return verdict;
}

void Supervisor::update_link_clearance(const JointVector& q_rad, double table_height_error_m) {
  link_clearance_m_ = std::numeric_limits<double>::infinity();
  closest_link_ = -1;
  if (!(config_.link_clearance_min_m > 0.0) || !all_finite(q_rad)) return;
  // The believed table, moved by the height error the palm found at contact ({ws} is {b} translated).
  model::AlignedBox table_b = config_.table_b_m;
  if (std::isfinite(table_height_error_m)) {
    table_b.min_m.z() += table_height_error_m;
    table_b.max_m.z() += table_height_error_m;
  }
  model::forward_kinematics(*model_, *data_, q_rad);
  for (int k = 0; k < model::kNumLinkCapsules; ++k) {
    const model::LinkCapsule& c = config_.link_capsules[static_cast<std::size_t>(k)];
    if (!c.measured()) continue;  // the hand: the tool, >= 13 mm behind the palm's plane by construction
    const Pose T_b_link = model::frame_pose(*model_, *data_, capsule_frame_[static_cast<std::size_t>(k)]);
    const double clearance_m =
        model::capsule_box_clearance_m(T_b_link * c.a_link_m, T_b_link * c.b_link_m, c.radius_m, table_b);
    if (clearance_m < link_clearance_m_) {
      link_clearance_m_ = clearance_m;
      closest_link_ = k;
    }
  }
}

void Supervisor::remember(const RobotMeasurement& raw, const RobotCommand& command) {
  have_previous_ = true;
  previous_cycle_ = raw.cycle;
  previous_time_s_ = raw.time_s;
  previous_ft_ = raw.ft_raw_s;
  previous_tau_add_Nm_ = command.tau_add_Nm;
}

SupervisorVerdict Supervisor::check_signals(double dt_s, const RobotMeasurement& raw,
                                            const RobotCommand& command) const {
  // The robot ignores the command (FRI: MON, or quality below BAD): nothing else matters.
  if (!raw.torque_accepted) return fault(FaultCode::robot_not_commanding, -1, 0.0, 0.0);
  // Signals first: a limit check on corrupt data means nothing.
  if (!std::isfinite(raw.time_s)) return fault(FaultCode::non_finite_joint, -1, raw.time_s, 0.0);
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(raw.q_msr_rad[i])) return fault(FaultCode::non_finite_joint, i, raw.q_msr_rad[i], 0.0);
    if (!std::isfinite(raw.tau_msr_Nm[i])) return fault(FaultCode::non_finite_joint, i, raw.tau_msr_Nm[i], 0.0);
  }
  if (!all_finite(raw.ft_raw_s)) return fault(FaultCode::non_finite_ft, -1, 0.0, 0.0);
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(command.tau_add_Nm[i]))
      return fault(FaultCode::non_finite_command, i, command.tau_add_Nm[i], 0.0);
  }
  if (have_previous_) {
    if (raw.cycle == previous_cycle_ || !(raw.time_s > previous_time_s_)) {
      return fault(FaultCode::stale_joint, -1, raw.time_s - previous_time_s_, 0.0);
    }
    const double gap_s = raw.time_s - previous_time_s_;
    const double max_gap_s = config_.watchdog_factor * dt_s;
    if (gap_s > max_gap_s) return fault(FaultCode::watchdog, -1, gap_s, max_gap_s);
    if (raw.cycle > previous_cycle_ + 1) {
      return fault(FaultCode::watchdog, -1, static_cast<double>(raw.cycle - previous_cycle_) * dt_s, max_gap_s);
    }
  }
  const int stale_readings = stale_ft_readings(config_.ft_stale_s, dt_s);
  if (stale_readings > 0 && ft_repeat_count_ + 1 >= stale_readings) {
    return fault(FaultCode::stale_ft, -1, (ft_repeat_count_ + 1) * dt_s, stale_readings * dt_s);
  }
  return SupervisorVerdict{};
}

SupervisorVerdict Supervisor::check_joints(double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                                           const RobotCommand& command) const {
  const model::JointLimits& lim = model_->limits();
  // Joints: torque, saturation, torque rate, position margin, velocity.
  for (int i = 0; i < kNumJoints; ++i) {
    const double torque_limit_Nm = config_.torque_limit_fraction * lim.torque_max_Nm[i];
    if (std::abs(raw.tau_msr_Nm[i]) > torque_limit_Nm)
      return fault(FaultCode::joint_torque, i, raw.tau_msr_Nm[i], torque_limit_Nm);
  }
  if (config_.abort_on_robot_saturation && raw.torque_saturated) {
    return fault(FaultCode::robot_saturation, -1, 0.0, 0.0);
  }
  if (have_previous_ && config_.torque_rate_limit_Nm_per_s > 0.0 && dt_s > 0.0) {
    for (int i = 0; i < kNumJoints; ++i) {
      const double rate_Nm_s = (command.tau_add_Nm[i] - previous_tau_add_Nm_[i]) / dt_s;
      const double rate_limit_Nm_s = config_.torque_rate_limit_Nm_per_s;
      if (std::abs(rate_Nm_s) > rate_limit_Nm_s) return fault(FaultCode::torque_rate, i, rate_Nm_s, rate_limit_Nm_s);
    }
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double q = raw.q_msr_rad[i];
    const double low = lim.position_min_rad[i] + config_.joint_position_margin_rad;
    const double high = lim.position_max_rad[i] - config_.joint_position_margin_rad;
    if (q < low) return fault(FaultCode::joint_position, i, q, low);
    if (q > high) return fault(FaultCode::joint_position, i, q, high);
  }
  for (int i = 0; i < kNumJoints; ++i) {
    const double qd = status.qd_estimate_rad_s[i];
    const double qd_limit = config_.velocity_limit_fraction * lim.velocity_max_rad_s[i];
    if (!(std::abs(qd) <= qd_limit)) return fault(FaultCode::joint_velocity, i, qd, qd_limit);
  }
  return SupervisorVerdict{};
}

SupervisorVerdict Supervisor::evaluate(double dt_s, const RobotMeasurement& raw, const TaskStatus& status,
                                       const RobotCommand& command) const {
  if (const SupervisorVerdict v = check_signals(dt_s, raw, command); !v.ok()) return v;

  // What the controller reports.
  switch (status.control_reason) {
    case control::ControlReason::zyz_singularity:
      return fault(FaultCode::zyz_singularity, -1, status.x_ws[4], 0.0);
    case control::ControlReason::lambda_singular:
      return fault(FaultCode::lambda_singular, -1, 0.0, 0.0);
    case control::ControlReason::non_finite:
      return fault(FaultCode::controller_non_finite, -1, 0.0, 0.0);
    default:
      break;
  }

  // Contact force.
  const double force_N = std::max(std::abs(status.pressing_force_N), status.contact_wrench_ee_ws.head<3>().norm());
  const double ref_N = status.pressing_force_ref_N;
  const double force_limit_N =
      std::isfinite(ref_N) ? std::max(config_.contact_force_factor * std::abs(ref_N), config_.contact_force_floor_N)
                           : config_.contact_force_floor_N;
  if (!(force_N <= force_limit_N)) return fault(FaultCode::contact_force, -1, force_N, force_limit_N);

  if (const SupervisorVerdict v = check_joints(dt_s, raw, status, command); !v.ok()) return v;

  // Workspace box of the palm in {ws}.
  if (!(config_.workspace_after_approach_only && status.phase == Phase::approach)) {
    for (int a = 0; a < 3; ++a) {
      const double p = status.x_ws[a];
      if (!(p >= config_.workspace_min_ws_m[a]))
        return fault(FaultCode::workspace, a, p, config_.workspace_min_ws_m[a]);
      if (!(p <= config_.workspace_max_ws_m[a]))
        return fault(FaultCode::workspace, a, p, config_.workspace_max_ws_m[a]);
    }
  }

  // Links 1-7, the wrist and the F/T sensor against the believed table (computed in check()).
  if (link_clearance_m_ < config_.link_clearance_min_m) {
    SupervisorVerdict v = fault(FaultCode::link_clearance, -1, link_clearance_m_, config_.link_clearance_min_m);
    v.reason = closest_link_ >= 0 ? clearance_reason_[static_cast<std::size_t>(closest_link_)]
                                  : "a link too close to the table";
    return v;
  }
  return SupervisorVerdict{};
}

const Wrench& Supervisor::filter_ft(const Wrench& raw_s) {
  if (!all_finite(raw_s)) {
    ++rejected_ft_samples_;
    return ft_accepted_;
  }
  if (!ft_started_) {
    ft_started_ = true;
    ft_accepted_ = raw_s;
    return ft_accepted_;
  }
  const auto near = [this](const Wrench& a, const Wrench& b) {
    return (a.head<3>() - b.head<3>()).norm() <= config_.ft_spike_force_N &&
           (a.tail<3>() - b.tail<3>()).norm() <= config_.ft_spike_torque_Nm;
  };
  if (near(raw_s, ft_accepted_)) {
    ft_pending_outlier_ = false;
    ft_accepted_ = raw_s;
  } else if (ft_pending_outlier_ && near(raw_s, ft_outlier_)) {
    // The second sample in a row away from the accepted value and near the first: a real step.
    ft_pending_outlier_ = false;
    ft_accepted_ = raw_s;
  } else {
    ft_pending_outlier_ = true;
    ft_outlier_ = raw_s;
    ++rejected_ft_samples_;
  }
  return ft_accepted_;
}

const JointVector& Supervisor::filter_q(const JointVector& q_msr_rad) {
  if (q_history_ == 0) {
    if (!all_finite(q_msr_rad)) {
      ++rejected_q_samples_;
      return q_last_rad_;
    }
    q_last_rad_ = q_before_last_rad_ = q_msr_rad;
    q_history_ = 1;
    return q_last_rad_;
  }
  // The first two finite samples are taken as they come (no velocity yet to predict with).
  const JointVector predicted_rad = 2.0 * q_last_rad_ - q_before_last_rad_;
  const bool finite = all_finite(q_msr_rad);
  const bool glitch =
      !finite || (q_history_ >= 2 && (q_msr_rad - predicted_rad).cwiseAbs().maxCoeff() > config_.q_glitch_rad);
  q_before_last_rad_ = q_last_rad_;
  if (glitch && (!q_previous_rejected_ || !finite)) {
    // Only single samples are replaced: a second deviating sample in a row is real motion (or a real offset).
    q_previous_rejected_ = true;
    ++rejected_q_samples_;
    q_last_rad_ = predicted_rad;
  } else if (glitch) {
    // Accepted after a replaced sample: restart the prediction from measured samples only (a velocity taken
    // from the predicted sample would make the next prediction wrong by the deviation).
    q_previous_rejected_ = false;
    q_last_rad_ = q_before_last_rad_ = q_msr_rad;
    q_history_ = 1;
  } else {
    q_previous_rejected_ = false;
    q_last_rad_ = q_msr_rad;
    q_history_ = 2;
  }
  return q_last_rad_;
}

}  // namespace hfpc::task
