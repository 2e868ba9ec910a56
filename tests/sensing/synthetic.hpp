// SPDX-License-Identifier: Apache-2.0
#pragma once
// Synthetic F/T data with known truth for the sensing tests: the URDF's hand on the model's sensor frame, a
// plate + software-bias offset, and Gaussian sensor noise like the ATI Mini45 (ATI Mini45 lab measurements).
#include <random>

#include "model/kinematics.hpp"
#include "sensing/payload.hpp"
#include "support/robot_files.hpp"

namespace hfpc::test {

/// Per-sample noise sigma: 0.02 N on fx, fy, 0.05 N on fz; torques scaled by the Mini45 resolutions.
inline Wrench sensor_noise_sigma() {
  Wrench sigma;
  sigma << 0.02, 0.02, 0.05, 0.001, 0.001, 0.0005;
  return sigma;
}

/// The hand of the URDF as seen from S, with offsets: a software bias taken at gravity g0_s plus a plate term.
inline sensing::PayloadParameters urdf_hand_truth(const model::RobotModel& model) {
  sensing::PayloadParameters truth =
      sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")));
  const Vector3 g0_s(1.2, -8.8, 4.0);
  const Vector3 plate_force_N(0.4, -0.3, 0.7);
  const Vector3 plate_torque_Nm(0.02, -0.015, 0.01);
  truth.force_offset_N = -truth.mass_kg * g0_s + plate_force_N;
  truth.torque_offset_Nm = g0_s.cross(truth.mass_kg * truth.com_m) + plate_torque_Nm;
  return truth;
}

/// The report's estimate (section 4.3.1) as a parameter set.
inline sensing::PayloadParameters report_estimate() {
  sensing::PayloadParameters p;
  p.mass_kg = 0.6848;
  p.com_m = Vector3(0.32, 0.28, 11.20) / 100.0;
  p.force_offset_N = Vector3(0.8577, -6.0316, 0.8438);
  p.torque_offset_Nm = Vector3(0.8299, 0.0772, -0.0149);
  return p;
}

class NoisySensor {
 public:
  explicit NoisySensor(unsigned seed, Wrench sigma = sensor_noise_sigma()) : rng_(seed), sigma_(sigma) {}
  Wrench sample(const Wrench& truth) {
    Wrench out = truth;
    for (int k = 0; k < 6; ++k) out(k) += sigma_(k) * normal_(rng_);
    return out;
  }
  Wrench average(const Wrench& truth, int samples) {
    Wrench sum = Wrench::Zero();
    for (int i = 0; i < samples; ++i) sum += sample(truth);
    return sum / samples;
  }
  std::mt19937& rng() { return rng_; }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Wrench sigma_;
};

/// Uniformly random joint configuration inside the limits shrunk by margin_rad.
inline JointVector random_configuration(const model::RobotModel& model, std::mt19937& rng, double margin_rad) {
  JointVector q;
  for (int k = 0; k < kNumJoints; ++k) {
    std::uniform_real_distribution<double> u(model.limits().position_min_rad(k) + margin_rad,
                                             model.limits().position_max_rad(k) - margin_rad);
    q(k) = u(rng);
  }
  return q;
}

}  // namespace hfpc::test
