// SPDX-License-Identifier: Apache-2.0
// HybridGains and HybridControllerConfig: the checks a C++ user's values get at configure().
#include <array>
#include <cmath>
#include <string>

#include "control/hybrid_controller.hpp"
#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::control {

namespace {

constexpr Require require{"HybridControllerConfig"};

constexpr std::array<EnumName<NullSpaceTask>, 2> kNullSpaceTaskNames{
    {{NullSpaceTask::elbow_height_roll, "elbow_height_roll"}, {NullSpaceTask::joint_posture, "joint_posture"}}};

void require_nonnegative(const Vector6& v, const char* field) {
  require(v.allFinite() && (v.array() >= 0.0).all(), field, "finite and >= 0 for every DoF");
}

}  // namespace

const char* to_string(NullSpaceTask task) { return enum_name(kNullSpaceTaskNames, task, "elbow_height_roll"); }

NullSpaceTask null_space_task_from_string(const std::string& name) {
  return enum_from_name(kNullSpaceTaskNames, name, "control::NullSpaceTask", "null_space");
}

void HybridGains::validate() const {
  require_nonnegative(stiffness, "gains.stiffness");
  require_nonnegative(damping, "gains.damping");
  require_nonnegative(force_gain, "gains.force_gain");
  require_nonnegative(force_damping, "gains.force_damping");
  require_nonnegative(force_integral_gain, "gains.force_integral_gain");
  require(std::isfinite(internal_motion.k_p_z) && internal_motion.k_p_z >= 0.0, "gains.internal_motion.k_p_z", ">= 0");
  require(std::isfinite(internal_motion.k_p_att) && internal_motion.k_p_att >= 0.0, "gains.internal_motion.k_p_att",
          ">= 0");
  require(std::isfinite(internal_motion.k_d) && internal_motion.k_d >= 0.0, "gains.internal_motion.k_d", ">= 0");
  require(std::isfinite(joint_posture.K_q_Nm_per_rad) && joint_posture.K_q_Nm_per_rad >= 0.0,
          "gains.joint_posture.K_q_Nm_per_rad", ">= 0 Nm/rad");
  require(std::isfinite(joint_posture.D_q_Nms_per_rad) && joint_posture.D_q_Nms_per_rad >= 0.0,
          "gains.joint_posture.D_q_Nms_per_rad", ">= 0 Nm s/rad");
}

void HybridControllerConfig::validate() const {
  gains.validate();
  require(p_ws_b_m.allFinite(), "p_ws_b_m", "finite");
  require(std::isnan(link4_height_offset_m) || std::isfinite(link4_height_offset_m), "link4_height_offset_m",
          "finite or NaN (offset at activation)");
  require(std::isnan(link5_phi_des_rad) || std::isfinite(link5_phi_des_rad), "link5_phi_des_rad",
          "finite or NaN (value at activation)");
  require(std::isfinite(force_integral_limit_m_s2) && force_integral_limit_m_s2 >= 0.0, "force_integral_limit_m_s2",
          "finite and >= 0 (m/s^2)");
  require(gain_time_constant_s >= 0.0 && gain_time_constant_s < 10.0, "gain_time_constant_s", "in [0, 10) s");
  require(selection_switch_time_s >= 0.0 && selection_switch_time_s < 10.0, "selection_switch_time_s", "in [0, 10) s");
  require(std::isfinite(velocity_smoothing_time_constant_s) && velocity_smoothing_time_constant_s >= 0.0,
          "velocity_smoothing_time_constant_s", "finite and >= 0 s");
  require(kMinAbsSinTheta, "min_abs_sin_theta", min_abs_sin_theta);
  require(min_lambda_eigenvalue > 0.0, "min_lambda_eigenvalue", "> 0");
  require(max_torque_rate_Nm_per_s > 0.0, "max_torque_rate_Nm_per_s", "> 0 (Nm/s)");
  require(hold_damping_Nms_per_rad >= 0.0, "hold_damping_Nms_per_rad", ">= 0");
  require(std::isfinite(observer_gain_per_s) && observer_gain_per_s >= 0.0, "observer_gain_per_s", ">= 0 (1/s)");
  require(std::isfinite(compensation_limit_Nm) && compensation_limit_Nm >= 0.0, "compensation_limit_Nm", ">= 0 (Nm)");
  require(observer_command_delay_cycles >= 0 && observer_command_delay_cycles <= 3, "observer_command_delay_cycles",
          "in [0, 3]");
  require(std::isfinite(design_stiffness_N_m) && design_stiffness_N_m > 0.0, "design_stiffness_N_m", "> 0 N/m");
  require(min_force_gain_scale > 0.0 && min_force_gain_scale <= 1.0, "min_force_gain_scale", "in (0, 1]");
  stiffness_estimator.validate();
  require(std::isfinite(oscillation_force_damping_per_s) && oscillation_force_damping_per_s >= 0.0,
          "oscillation_force_damping_per_s", ">= 0 (1/s)");
  oscillation_monitor.validate();
}

}  // namespace hfpc::control
