// SPDX-License-Identifier: Apache-2.0
#pragma once
// Contact-wrench compensation of the raw F/T reading (report section 4.3, eqs. 19-24), per cycle and
// allocation-free. Output: f_c, tau_c at S in {s}, what the environment exerts on the hand (model/robot_io.hpp).
//
//   f_c       = f_m - m g_s + m a_cm,s - f_off
//   tau_c(S)  = tau_m - (m c) x (g_s - a_cm,s) - tau_off [+ I alpha_s + omega_s x I omega_s]   (eq. 20, optional)
//
// with g_s = R_b_s^T g_b and a_cm the acceleration of the identified CoM point, a_cm = J_c qdd + Jdot_c qd.
#include <string>

#include "model/hand_frames.hpp"
#include "model/kinematics.hpp"
#include "model/table_frame.hpp"
#include "sensing/payload.hpp"

namespace hfpc::sensing {

struct CompensationOptions {
  std::string sensor_frame = model::kDefaultSensorFrame;    ///< S
  std::string contact_frame = model::kDefaultContactFrame;  ///< E, the contact point for wrench_at_contact_s()
  /// Add the rotational terms of eq. 20 (needs params.inertia_com_kgm2); the report neglects them (eqs. 21, 22).
  bool rotational_terms = false;
};

class WrenchCompensator {
 public:
  /// Configuration time: looks up the frames (throws model::ModelError naming an unknown frame), allocates the
  /// workspace. The model must outlive the compensator.
  WrenchCompensator(const model::RobotModel& model, const PayloadParameters& params,
                    const CompensationOptions& options = {});

  /// One cycle: contact wrench at S in {s} from the raw reading and joint state estimates. No allocation.
  const Wrench& compensate(const JointVector& q_rad, const JointVector& qd_rad_s, const JointVector& qdd_rad_s2,
                           const Wrench& ft_raw_s);
  /// Still robot (qd = qdd = 0).
  const Wrench& compensate_static(const JointVector& q_rad, const Wrench& ft_raw_s);

  // Results of the last compensate() call.
  const Wrench& contact_wrench_s() const { return contact_wrench_s_; }
  /// Contact wrench moved to the contact point E (palm), {s} axes.
  Wrench wrench_at_contact_s() const;
  /// Contact wrench at S in table axes {ws}.
  Wrench contact_wrench_ws(const model::TableFrame& table) const;
  /// Contact wrench at E in table axes {ws} (the force the controller's z law uses).
  Wrench wrench_at_contact_ws(const model::TableFrame& table) const;
  const Vector3& gravity_s() const { return gravity_s_; }
  const Vector3& com_acceleration_s() const { return com_acc_s_; }
  const Pose& T_b_s() const { return T_b_s_; }

  const PayloadParameters& params() const { return params_; }
  void set_params(const PayloadParameters& params) { params_ = params; }

 private:
  const model::RobotModel* model_;
  model::RobotData data_;
  PayloadParameters params_;
  CompensationOptions options_;
  model::FrameId sensor_id_;
  Vector3 p_s_ee_s_;  ///< S to E in {s}
  Jacobian J_s_ = Jacobian::Zero();
  Pose T_b_s_ = Pose::Identity();
  Vector3 gravity_s_ = Vector3::Zero();
  Vector3 com_acc_s_ = Vector3::Zero();
  Wrench contact_wrench_s_ = Wrench::Zero();
};

/// The inverse of compensation: the raw reading of a payload with parameters `params` that moves with
/// sensor-frame gravity g_s, CoM acceleration a_cm,s, angular velocity and acceleration (all {s}) while the
/// environment exerts `contact_wrench_s` at S (eqs. 20, 23, 24). For tests and simulators without a sensor model.
Wrench predict_reading(const PayloadParameters& params, const Vector3& gravity_s, const Vector3& com_acc_s,
                       const Vector3& omega_s, const Vector3& alpha_s, const Wrench& contact_wrench_s);

}  // namespace hfpc::sensing
