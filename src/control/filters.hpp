// SPDX-License-Identifier: Apache-2.0
#pragma once
// Signal filters used by the controllers: the report's exponential smoothing of joint rates (section 6.1.2), the
// second-order Butterworth low-pass of signal/low_pass.hpp (section 6.1.1) and a first-order approach to a target.
// Fixed size, no heap.
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/types.hpp"
#include "signal/low_pass.hpp"

namespace hfpc::control {

/// The report's smoothing (section 6.1.2) is alpha = 0.2 per 3 ms cycle. Held as a time constant so that it means
/// the same at any control period: alpha = 1 - exp(-t_s / tau), tau = -3 ms / ln 0.8. These digits make alpha the
/// double 0.2 exactly at t_s = 0.003 s (so the LWR at 3 ms runs bit for bit as with alpha = 0.2); at 1 ms alpha is
/// 0.0717.
inline constexpr double kVelocitySmoothingTimeConstant_s = 0.01344426035317365;

/// alpha = 1 - exp(-t_s / tau) of one sample t_s after the last; tau = 0: 1 (no smoothing).
inline double smoothing_alpha(double t_s, double time_constant_s) {
  return time_constant_s > 0.0 ? -std::expm1(-t_s / time_constant_s) : 1.0;
}

/// qd_k = (1 - alpha) qd_{k-1} + alpha (q_k - q_{k-1}) / t_s, and the same on qd for qdd (report section 6.1.2),
/// alpha from the time constant and t_s (smoothing_alpha).
template <int N>
class ExponentialRateEstimator {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  explicit ExponentialRateEstimator(double time_constant_s = kVelocitySmoothingTimeConstant_s) {
    set_time_constant(time_constant_s);
  }
  void set_time_constant(double time_constant_s) {
    if (!(std::isfinite(time_constant_s) && time_constant_s >= 0.0)) {
      throw std::invalid_argument("ExponentialRateEstimator: time constant = " + std::to_string(time_constant_s) +
                                  " s must be finite and >= 0");
    }
    time_constant_s_ = time_constant_s;
    alpha_t_s_ = 0.0;
  }
  /// Start at rest at q (qd_0 = 0, qdd_0 = 0).
  void reset(const Vector& q) {
    q_prev_ = q;
    qd_.setZero();
    qdd_.setZero();
  }
  /// One sample t_s after the previous one. t_s <= 0 leaves the estimates unchanged.
  void update(const Vector& q, double t_s) {
    if (!(t_s > 0.0)) return;
    if (t_s != alpha_t_s_) {
      alpha_ = smoothing_alpha(t_s, time_constant_s_);
      alpha_t_s_ = t_s;
    }
    const Vector qd_prev = qd_;
    qd_ = (1.0 - alpha_) * qd_ + alpha_ * (q - q_prev_) / t_s;
    qdd_ = (1.0 - alpha_) * qdd_ + alpha_ * (qd_ - qd_prev) / t_s;
    q_prev_ = q;
  }
  const Vector& velocity() const { return qd_; }
  const Vector& acceleration() const { return qdd_; }
  double time_constant_s() const { return time_constant_s_; }
  /// The alpha of the last update (0 before any).
  double alpha() const { return alpha_; }

 private:
  double time_constant_s_ = kVelocitySmoothingTimeConstant_s;
  double alpha_ = 0.0;
  double alpha_t_s_ = 0.0;  ///< the t_s alpha_ was computed for
  Vector q_prev_ = Vector::Zero();
  Vector qd_ = Vector::Zero();
  Vector qdd_ = Vector::Zero();
};

/// The F/T low-pass is the one of the signal layer.
using signal::ButterworthLowPass2;

/// First-order filter toward a target, y += (1 - exp(-dt / tau)) (target - y): how gains and set points move at
/// run time (franka's example controllers do the same with a fixed factor per cycle).
template <typename T>
inline void first_order_toward(T& value, const T& target, double dt_s, double time_constant_s) {
  if (time_constant_s <= 0.0) {
    value = target;
    return;
  }
  const double blend = 1.0 - std::exp(-dt_s / time_constant_s);
  value = value + blend * (target - value);
}

}  // namespace hfpc::control
