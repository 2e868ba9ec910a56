// SPDX-License-Identifier: Apache-2.0
#pragma once
// Generalised-momentum disturbance observer (De Luca and Mattone, ICRA 2003; Haddadin et al., IEEE T-RO 2017,
// "Robot collisions: a survey on detection, isolation, and identification", eq. 19): with p = M(q) qd,
//   pdot = tau_known + tau_contact + d + C(q, qd)' qd,   C' qd = Mdot qd - C qd,
//   r = K_o (p(t) - p(0) - integral of (tau_known + C' qd + tau_contact + r) dt)
// is d through the first-order lag K_o / (s + K_o) on every joint. tau_known is the torque the controller
// commanded (the robot adds its own gravity compensation), tau_contact = J_S' w the contact torque the F/T
// sensor explains, so d is what neither explains: residual joint friction, the robot's gravity-model and
// load-data error, and the inertia error.
// The scenarios give it the unfiltered compensated F/T wrench (the force law takes the 8 Hz one); docs/control.md
// ("Residual friction", "The observer in the loop model") says why, on which joints its estimate is cancelled, and
// what bounds its margin. Plain functions over fixed-size types; update() never allocates.
#include "model/types.hpp"

namespace hfpc::control {

class MomentumObserver {
 public:
  /// K_o (1/s): the observer's bandwidth; 0 leaves the estimate at zero.
  void set_gain(double gain_per_s) { gain_per_s_ = gain_per_s; }
  /// Start: r = 0, p(0) = M qd.
  void reset(const JointMatrix& mass_matrix, const JointVector& qd);
  /// One cycle. tau_known_Nm: the commanded torque that acted over the last cycle; tau_contact_Nm: J_S' w of the
  /// sensed contact (environment on hand); coriolis_Nm: C qd.
  const JointVector& update(const JointMatrix& mass_matrix, const JointVector& qd, const JointVector& tau_known_Nm,
                            const JointVector& tau_contact_Nm, const JointVector& coriolis_Nm, double dt_s);
  /// The disturbance estimate r (Nm).
  const JointVector& estimate_Nm() const { return residual_Nm_; }

 private:
  double gain_per_s_ = 0.0;
  JointVector momentum_start_ = JointVector::Zero();
  JointVector integral_ = JointVector::Zero();
  JointVector residual_Nm_ = JointVector::Zero();
  JointMatrix previous_mass_matrix_ = JointMatrix::Zero();
};

}  // namespace hfpc::control
