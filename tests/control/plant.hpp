// SPDX-License-Identifier: Apache-2.0
#pragma once
// Test-side plant: the rigid-body model of hfpc_model integrated by semi-implicit Euler (qdd = B^-1 (tau - C qd +
// J_E,lin' f_contact), gravity compensated exactly as the robot does), with an optional spring-damper pad along
// z_ws at the palm E. The controller runs every `control_every` plant steps with a zero-order hold.
#include <random>

#include <Eigen/Cholesky>

#include "control/approach_controller.hpp"
#include "control/filters.hpp"
#include "model/kinematics.hpp"
#include "model/robot_io.hpp"
#include "model/table_frame.hpp"
#include "support/robot_files.hpp"

namespace hfpc::test {

struct PadContact {
  bool enabled = false;
  double surface_z_ws_m = 0.0;        ///< pad surface height in {ws}
  double stiffness_N_per_m = 1500.0;  ///< the soft hand
  double damping_Ns_per_m = 10.0;
};

class Plant {
 public:
  Plant(const model::RobotModel& model, const JointVector& q0, const Vector3& p_ws_b_m = Vector3(-0.7, 0.0, 0.075))
      : model_(model), data_(model), table_(model::TableFrame::from_offset(p_ws_b_m)), q_(q0) {
    palm_ = model.frame_id("palm");
    sensor_ = model.frame_id("ft_sensor");
    update_contact();
  }

  /// One plant step of dt with torque tau (additional torque: gravity is compensated) plus a joint disturbance.
  void step(const JointVector& tau, double dt_s, const JointVector& tau_disturbance = JointVector::Zero()) {
    model::forward_kinematics(model_, data_, q_, qd_);
    const JointMatrix& B = model::compute_mass_matrix(model_, data_);
    const JointVector& Cqd = model::compute_coriolis(model_, data_);
    model::frame_jacobian(model_, data_, palm_, J_ee_);
    const JointVector tau_contact = J_ee_.topRows<3>().transpose() * contact_force_b_;
    qdd_ = B.llt().solve(tau + tau_disturbance + tau_contact - Cqd);
    qd_ += dt_s * qdd_;
    q_ += dt_s * qd_;
    time_s_ += dt_s;
    update_contact();
  }

  RobotMeasurement measurement() const {
    RobotMeasurement m;
    m.time_s = time_s_;
    m.q_msr_rad = q_;
    return m;
  }
  /// Contact wrench environment-on-hand at S in {s} (what the sensing layer outputs), exact.
  Wrench contact_wrench_s() const {
    Wrench w_b = Wrench::Zero();
    w_b.head<3>() = contact_force_b_;
    // The force acts at E; moment about S: (p_E - p_S) x f.
    w_b.tail<3>() = (T_b_ee_.translation() - T_b_s_.translation()).cross(contact_force_b_);
    Wrench w_s;
    w_s.head<3>() = T_b_s_.linear().transpose() * w_b.head<3>();
    w_s.tail<3>() = T_b_s_.linear().transpose() * w_b.tail<3>();
    return w_s;
  }
  /// Contact force on the hand along +z_ws (N, > 0 when pressed).
  double contact_force_z_N() const { return contact_force_b_.z(); }
  /// Re-evaluate the contact after changing pad or external_force_b.
  void refresh_contact() { update_contact(); }

  PadContact pad;
  /// A constant force of the environment on the hand at E, base axes (e.g. a lateral push).
  Vector3 external_force_b = Vector3::Zero();
  const JointVector& q() const { return q_; }
  const JointVector& qd() const { return qd_; }
  const JointVector& qdd() const { return qdd_; }
  double time_s() const { return time_s_; }
  const Pose& T_b_ee() const { return T_b_ee_; }
  const Pose& T_b_s() const { return T_b_s_; }
  const model::TableFrame& table() const { return table_; }

 private:
  void update_contact() {
    model::forward_kinematics(model_, data_, q_, qd_);
    T_b_ee_ = model::frame_pose(model_, data_, palm_);
    T_b_s_ = model::frame_pose(model_, data_, sensor_);
    contact_force_b_ = external_force_b;
    if (!pad.enabled) return;
    const double z_ws = table_.point_in_ws(T_b_ee_.translation()).z();
    const double depth = pad.surface_z_ws_m - z_ws;
    if (depth <= 0.0) return;
    const Twist v = model::frame_twist(model_, data_, palm_);
    const double force = pad.stiffness_N_per_m * depth - pad.damping_Ns_per_m * v.z();
    contact_force_b_.z() += std::max(force, 0.0);
  }

  const model::RobotModel& model_;
  model::RobotData data_;
  model::TableFrame table_;
  model::FrameId palm_, sensor_;
  JointVector q_;
  JointVector qd_ = JointVector::Zero();
  JointVector qdd_ = JointVector::Zero();
  Jacobian J_ee_;
  Pose T_b_ee_ = Pose::Identity(), T_b_s_ = Pose::Identity();
  Vector3 contact_force_b_ = Vector3::Zero();
  double time_s_ = 0.0;
};

/// Palm down (x_ee along -z_ws) with the flange axis z_ee horizontal at heading `flange_heading_rad` about z_b
/// (pi: pointing away from the robot along -x_b) and E at p_b.
inline Pose palm_down_pose_b(const Vector3& p_b, double flange_heading_rad) {
  Pose T = Pose::Identity();
  Matrix3 R;
  R.col(0) = Vector3(0.0, 0.0, -1.0);
  R.col(2) = Vector3(std::cos(flange_heading_rad), std::sin(flange_heading_rad), 0.0);
  R.col(1) = R.col(2).cross(R.col(0));
  T.linear() = R;
  T.translation() = p_b;
  return T;
}

/// The palm-down working configuration of the tests: E at (-0.8, 0, 0.15) m in {b} ((-0.1, 0, 0.075) m in {ws}),
/// flange heading 2.0 rad; found by IK from a grid search, at least 0.69 rad from every joint limit.
inline constexpr double kNominalFlangeHeadingRad = 2.0;
inline Vector3 nominal_palm_b() { return Vector3(-0.8, 0.0, 0.15); }
inline JointVector nominal_q() {
  JointVector q;
  q << 0.382091, 1.38146, -0.200747, -0.707853, 1.70091, -1.39966, 2.0828;
  return q;
}

/// Run controller and plant together: plant at 1 kHz, controller every 3 plant steps (zero-order hold).
/// `controller(t, dt)` returns the torque; `each_step(k)` is called after every plant step.
template <typename Controller, typename EachStep>
void run_closed_loop(Plant& plant, double duration_s, Controller&& controller, EachStep&& each_step,
                     const JointVector& tau_disturbance = JointVector::Zero()) {
  constexpr double kPlantDt = 0.001;
  constexpr int kControlEvery = 3;
  const int steps = static_cast<int>(duration_s / kPlantDt + 0.5);
  JointVector tau = JointVector::Zero();
  for (int k = 0; k < steps; ++k) {
    if (k % kControlEvery == 0) tau = controller(plant.time_s(), kPlantDt * kControlEvery);
    plant.step(tau, kPlantDt, tau_disturbance);
    each_step(k);
  }
}

}  // namespace hfpc::test
