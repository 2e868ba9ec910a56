// SPDX-License-Identifier: Apache-2.0
#include "sim/simulated_robot.hpp"

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "sim/contact_filter.hpp"
#include "sim/mj_access.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/softhand.hpp"

namespace hfpc::sim {
namespace {

model::RobotModel load_believed_model(const WorldConfig& config) {
  config.validate();
  return model::RobotModel::from_urdf_file(config.urdf_path);
}

/// The plant's URDF: its inertials (and the KRC's model); the controller's URDF when none is configured.
std::string plant_urdf_path(const WorldConfig& effective) {
  const std::filesystem::path inertials = effective.plant.inertials_urdf_path;
  if (inertials.empty()) return effective.urdf_path;
  if (inertials.is_absolute()) return inertials.string();
  return (std::filesystem::path(effective.urdf_path).parent_path() / inertials).string();
}

/// The plant's URDF must describe the same arm as the controller's: same joints, origins, axes and limits.
void require_same_kinematics(const model::RobotModel& believed, const model::RobotModel& plant) {
  for (int i = 0; i < kNumJoints; ++i) {
    const bool same =
        believed.joint_names()[static_cast<std::size_t>(i)] == plant.joint_names()[static_cast<std::size_t>(i)] &&
        believed.joint_origin(i).isApprox(plant.joint_origin(i), 1e-12) &&
        believed.joint_axis(i).isApprox(plant.joint_axis(i), 1e-12) &&
        believed.limits().position_min_rad[i] == plant.limits().position_min_rad[i] &&
        believed.limits().position_max_rad[i] == plant.limits().position_max_rad[i];
    if (!same)
      throw std::runtime_error("sim: the plant's URDF " + plant.source() + " differs from the controller's " +
                               believed.source() + " at joint " + std::to_string(i + 1) +
                               " (name, origin, axis or limits): only inertials may differ");
  }
}

}  // namespace

using mj_access::body_pose_b;
using mj_access::require_id;
using mj_access::site_pose_b;

mjModel* load_mjcf_string(const std::string& xml) {
  static std::atomic<int> counter{0};
  const auto path = std::filesystem::temp_directory_path() /
                    ("hfpc_world_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".xml");
  {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("sim: cannot write the generated MJCF to " + path.string());
    out << xml;
  }
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  std::filesystem::remove(path);
  if (!m) throw std::runtime_error(std::string("sim: MuJoCo rejected the generated MJCF: ") + error);
  return m;
}

SimulatedRobot::SimulatedRobot(const WorldConfig& config)
    : config_(config.effective()),
      model_(load_believed_model(config)),
      krc_model_(model::RobotModel::from_urdf_file(plant_urdf_path(config_))),
      krc_data_(krc_model_),
      table_(model::TableFrame::from_offset(config.table.p_ws_b_m)),
      ft_(config_.ft, config.physics_timestep_s, config.seed),
      faults_(config.faults, config.control_period_s) {
  require_same_kinematics(model_, krc_model_);
  WorldConfig plant_world = config_;
  plant_world.urdf_path = plant_urdf_path(config_);
  install_arm_contact_filter();
  m_ = load_mjcf_string(build_world_mjcf(plant_world));
  has_friction_ = (config_.plant.joint_coulomb_Nm.array() > 0.0).any();
  const double T = config_.plant.torque_time_constant_s;
  torque_lag_factor_ = T > 0.0 ? 1.0 - std::exp(-config_.physics_timestep_s / T) : 1.0;
  d_ = mj_makeData(m_);
  substeps_ = config_.substeps();
  ft_samples_.reserve(static_cast<std::size_t>(substeps_));
  for (int i = 0; i < kNumJoints; ++i) {
    const int jnt = require_id(m_, mjOBJ_JOINT, model_.joint_names()[static_cast<std::size_t>(i)].c_str());
    arm_qpos_[static_cast<std::size_t>(i)] = m_->jnt_qposadr[jnt];
    arm_dof_[static_cast<std::size_t>(i)] = m_->jnt_dofadr[jnt];
  }
  force_adr_ = m_->sensor_adr[require_id(m_, mjOBJ_SENSOR, mjcf_names::force_sensor)];
  torque_adr_ = m_->sensor_adr[require_id(m_, mjOBJ_SENSOR, mjcf_names::torque_sensor)];
  hand_body_ = require_id(m_, mjOBJ_BODY, mjcf_names::hand_body);
  pad_body_ = require_id(m_, mjOBJ_BODY, mjcf_names::pad_body);
  palm_site_ = require_id(m_, mjOBJ_SITE, mjcf_names::palm_site);
  ft_site_ = require_id(m_, mjOBJ_SITE, mjcf_names::ft_site);
  if (config_.pad.compliant) pad_qpos_ = m_->jnt_qposadr[require_id(m_, mjOBJ_JOINT, mjcf_names::pad_joint)];
  if (config_.object != ObjectKind::none) object_body_ = require_id(m_, mjOBJ_BODY, mjcf_names::object_body);
  if (config_.object == ObjectKind::button)
    button_qpos_ = m_->jnt_qposadr[require_id(m_, mjOBJ_JOINT, mjcf_names::button_joint)];
  if (object_body_ >= 0 && config_.object != ObjectKind::button) {
    slip_geoms_.push_back(require_id(m_, mjOBJ_GEOM, mjcf_names::table_geom));
    for (int g = 0; g < m_->ngeom; ++g) {
      if (m_->geom_bodyid[g] == object_body_) slip_geoms_.push_back(g);
    }
    // Contacts take the larger friction of the two geoms: the object-table pair gets the slip value only when
    // both have it; the pad (friction >= slip) keeps its grip on the object and the table.
    for (const int g : slip_geoms_) slip_geom_friction_.push_back(m_->geom_friction[3 * g]);
  }
  body_is_hand_.assign(static_cast<std::size_t>(m_->nbody), 0);
  body_is_hand_[static_cast<std::size_t>(hand_body_)] = 1;
  body_is_hand_[static_cast<std::size_t>(pad_body_)] = 1;
  const std::string finger_prefix = mjcf_names::finger_prefix;
  for (int b = 0; b < m_->nbody; ++b) {
    const char* name = mj_id2name(m_, mjOBJ_BODY, b);
    if (name && std::string(name).rfind(finger_prefix, 0) == 0) body_is_hand_[static_cast<std::size_t>(b)] = 1;
  }
  if (!config_.softhand_path.empty()) {
    const SoftHandModel hand = SoftHandModel::from_file(config_.resolved_softhand_path());
    hand_motor_ = require_id(m_, mjOBJ_ACTUATOR, mjcf_names::hand_motor);
    hand_tendon_ = require_id(m_, mjOBJ_TENDON, mjcf_names::hand_tendon);
    hand_closed_length_ = hand.closed_tendon_length_rad();
    hand_closure_step_ = config_.physics_timestep_s / hand.motor.closing_time_s;
    hand_actuator_reduction_ = hand.motor.actuator_reduction;
  }
  init_link_clearance_geoms();
  reset(config_.home_q_rad);
}

SimulatedRobot::~SimulatedRobot() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void SimulatedRobot::reset(const JointVector& q0) {
  const auto& lim = model_.limits();
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(q0[i]) || q0[i] < lim.position_min_rad[i] || q0[i] > lim.position_max_rad[i])
      throw std::invalid_argument("sim::SimulatedRobot::reset: q0[" + std::to_string(i) +
                                  "] = " + std::to_string(q0[i]) + " rad is outside the joint limits [" +
                                  std::to_string(lim.position_min_rad[i]) + ", " +
                                  std::to_string(lim.position_max_rad[i]) + "]");
  }
  mj_resetData(m_, d_);
  for (int i = 0; i < kNumJoints; ++i) d_->qpos[arm_qpos_[static_cast<std::size_t>(i)]] = q0[i];
  // Gravity compensation already on, so the first sensor reading is the static one.
  model::forward_kinematics(krc_model_, krc_data_, q0);
  const JointVector& gravity_Nm = model::compute_gravity(krc_model_, krc_data_);
  for (int i = 0; i < kNumJoints; ++i) d_->qfrc_applied[arm_dof_[static_cast<std::size_t>(i)]] = gravity_Nm[i];
  update_friction();
  mj_forward(m_, d_);
  cycle_ = 0;
  tau_add_Nm_.setZero();
  tau_add_pending_Nm_.setZero();
  for (JointVector& c : arrived_commands_) c.setZero();
  command_head_ = 0;
  last_arrived_Nm_.setZero();
  hand_closure_cmd_ = hand_closure_pending_ = hand_closure_ref_ = 0.0;
  set_slip_friction(false);
  // The joint-torque loop starts settled on the gravity compensation.
  tau_applied_Nm_ = config_.plant.torque_time_constant_s > 0.0 ? gravity_Nm : JointVector::Zero();
  // The plant's own random stream (jitter, lost datagrams, torque sensor noise), apart from sensor and faults.
  plant_rng_.seed(config_.seed ^ 0x5f3759df9e3779b9ULL);
  plant_normal_.reset();
  time_stamp_jitter_s_ = 0.0;
  tau_msr_noise_Nm_.setZero();
  for (int i = 0; i < kNumJoints; ++i)
    tau_msr_offset_Nm_[i] = (i % 2 == 0 ? 1.0 : -1.0) * config_.plant.joint_torque_offset_Nm;
  saturated_ = false;
  limit_hit_ = on_joint_limit();
  ft_.reset(true_ft_reading_s(), config_.seed);
  ft_samples_.clear();
  ft_samples_before_bias_ = 0;
  ft_deliveries_seen_ = 0;
  faults_.reset(config_.seed, ft_.output());
}

void SimulatedRobot::command(const RobotCommand& cmd) {
  tau_add_pending_Nm_ = cmd.tau_add_Nm;
  hand_closure_pending_ = std::isfinite(cmd.hand_closure) ? std::clamp(cmd.hand_closure, 0.0, 1.0) : 0.0;
}

void SimulatedRobot::set_slip_friction(bool slipped) {
  for (std::size_t k = 0; k < slip_geoms_.size(); ++k) {
    m_->geom_friction[3 * slip_geoms_[k]] = slipped ? config_.faults.slip_friction : slip_geom_friction_[k];
  }
}

void SimulatedRobot::update_friction() {
  if (!has_friction_) return;
  // Coulomb friction with stiction: break-away stiction_factor x Coulomb at rest, Coulomb above v_s.
  const PlantConfig& p = config_.plant;
  for (int i = 0; i < kNumJoints; ++i) {
    const int dof = arm_dof_[static_cast<std::size_t>(i)];
    const double v = d_->qvel[dof] / p.stiction_velocity_rad_s;
    m_->dof_frictionloss[dof] = p.joint_coulomb_Nm[i] * (1.0 + (p.stiction_factor - 1.0) * std::exp(-v * v));
  }
}

void SimulatedRobot::physics_step() {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i) q[i] = d_->qpos[arm_qpos_[static_cast<std::size_t>(i)]];
  // The KRC's gravity compensation of the arm and its configured load data (its own model, not the truth).
  model::forward_kinematics(krc_model_, krc_data_, q);
  const JointVector& gravity_Nm = model::compute_gravity(krc_model_, krc_data_);
  const JointVector& limit_Nm = model_.limits().torque_max_Nm;
  for (int i = 0; i < kNumJoints; ++i) {
    const double wanted = tau_add_Nm_[i] + gravity_Nm[i];
    const double clipped = std::clamp(wanted, -limit_Nm[i], limit_Nm[i]);
    saturated_ = saturated_ || clipped != wanted || !std::isfinite(wanted);
    const double commanded = std::isfinite(clipped) ? clipped : 0.0;
    // The joint-torque loop as a first-order lag (factor 1 without one).
    tau_applied_Nm_[i] += torque_lag_factor_ * (commanded - tau_applied_Nm_[i]);
    d_->qfrc_applied[arm_dof_[static_cast<std::size_t>(i)]] = tau_applied_Nm_[i];
  }
  update_friction();
  if (hand_motor_ >= 0) {
    // The hand's controller: its position reference moves towards the command at the closing rate.
    hand_closure_ref_ += std::clamp(hand_closure_cmd_ - hand_closure_ref_, -hand_closure_step_, hand_closure_step_);
    d_->ctrl[hand_motor_] = hand_closure_ref_ * hand_closed_length_;
  }
  mj_step(m_, d_);
  // mj_step evaluated the sensors at the start of the step; one raw sample per physics step.
  ft_.sample(true_ft_reading_s());
  if (ft_.deliveries() != ft_deliveries_seen_ && ft_samples_.size() < ft_samples_.capacity())
    ft_samples_.push_back(ft_.output());
  ft_deliveries_seen_ = ft_.deliveries();
  limit_hit_ = limit_hit_ || on_joint_limit();
}

void SimulatedRobot::step_cycle() {
  ft_samples_.clear();
  ft_samples_before_bias_ = 0;
  saturated_ = false;
  limit_hit_ = false;
  const PlantConfig& plant = config_.plant;
  // FRI transport: a lost datagram leaves the robot with the last command that arrived; what arrives now acts
  // command_delay_cycles later.
  const bool lost = plant.lost_datagram_probability > 0.0 && uniform01(plant_rng_) < plant.lost_datagram_probability;
  if (!lost) last_arrived_Nm_ = tau_add_pending_Nm_;
  constexpr int kSlots = PlantConfig::kMaxCommandDelayCycles + 1;
  command_head_ = (command_head_ + 1) % kSlots;
  arrived_commands_[static_cast<std::size_t>(command_head_)] = last_arrived_Nm_;
  const JointVector& due =
      arrived_commands_[static_cast<std::size_t>((command_head_ - plant.command_delay_cycles + kSlots) % kSlots)];
  if (!faults_.skip_command()) tau_add_Nm_ = due;
  // The hand has its own controller and link: its command acts from the next cycle.
  hand_closure_cmd_ = hand_closure_pending_;
  for (int k = 0; k < substeps_; ++k) physics_step();
  ++cycle_;
  if (plant.timestamp_jitter_s > 0.0)
    time_stamp_jitter_s_ = plant.timestamp_jitter_s * (2.0 * uniform01(plant_rng_) - 1.0);
  if (plant.joint_torque_noise_sigma_Nm > 0.0)
    for (int i = 0; i < kNumJoints; ++i)
      tau_msr_noise_Nm_[i] = plant.joint_torque_noise_sigma_Nm * plant_normal_(plant_rng_);
  if (faults_.slip_due(d_->time)) {
    set_slip_friction(true);
    faults_.mark_slipped();
  }
  faults_.next_measurement(d_->time, ft_.output());
}

RobotMeasurement SimulatedRobot::measure() const {
  RobotMeasurement out;
  out.cycle = cycle_;
  out.time_s = d_->time + time_stamp_jitter_s_;
  const double res = config_.plant.joint_position_resolution_rad;
  for (int i = 0; i < kNumJoints; ++i) {
    const double q = d_->qpos[arm_qpos_[static_cast<std::size_t>(i)]];
    out.q_msr_rad[i] = res > 0.0 ? res * std::round(q / res) : q;
  }
  out.tau_msr_Nm = tau_applied_Nm_ + tau_msr_offset_Nm_ + tau_msr_noise_Nm_;
  out.ft_raw_s = ft_.output();
  // The cycle's mean over the samples since a bias command within it (the earlier ones carry the old offset).
  const std::size_t first = std::min(ft_samples_before_bias_, ft_samples_.size());
  if (ft_samples_.size() - first > 1) {
    Wrench sum_s = Wrench::Zero();
    for (std::size_t i = first; i < ft_samples_.size(); ++i) sum_s += ft_samples_[i];
    out.ft_cycle_mean_s = sum_s / static_cast<double>(ft_samples_.size() - first);
  } else {
    out.ft_cycle_mean_s = out.ft_raw_s;
  }
  out.torque_saturated = saturated_;
  out.joint_limit_hit = limit_hit_;
  if (hand_motor_ >= 0) {
    out.hand_closure = d_->ten_length[hand_tendon_] / hand_closed_length_;
    out.hand_motor_torque_Nm = d_->actuator_force[hand_motor_] / hand_actuator_reduction_;
  }
  faults_.apply(out);
  return out;
}

void SimulatedRobot::ft_bias() {
  ft_.bias();
  ft_samples_before_bias_ = ft_samples_.size();
  faults_.on_bias(d_->time, ft_.output());
}

Wrench SimulatedRobot::true_ft_reading_s() const {
  // MuJoCo: what the parent (arm side) exerts on the child (hand side), at the site, in site axes.
  // The sensor reports what the hand exerts on the sensor: the opposite (robot_io.hpp conventions).
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    w[i] = -d_->sensordata[force_adr_ + i];
    w[i + 3] = -d_->sensordata[torque_adr_ + i];
  }
  return w;
}

bool SimulatedRobot::on_joint_limit() const {
  constexpr double kStopTolerance_rad = 1e-4;
  const auto& lim = model_.limits();
  for (int i = 0; i < kNumJoints; ++i) {
    const double q = d_->qpos[arm_qpos_[static_cast<std::size_t>(i)]];
    if (q <= lim.position_min_rad[i] + kStopTolerance_rad || q >= lim.position_max_rad[i] - kStopTolerance_rad)
      return true;
  }
  return false;
}

JointVector SimulatedRobot::true_joint_velocities_rad_s() const {
  JointVector qd;
  for (int i = 0; i < kNumJoints; ++i) qd[i] = d_->qvel[arm_dof_[static_cast<std::size_t>(i)]];
  return qd;
}

}  // namespace hfpc::sim
