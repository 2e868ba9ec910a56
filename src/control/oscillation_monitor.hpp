// SPDX-License-Identifier: Apache-2.0
#pragma once
// Oscillation monitor of the z force loop (docs/control.md, "Damping against a limit cycle"): the RMS of the force
// error's fast part, e_fast = e - LP(e) (first-order low-pass, highpass_time_constant_s), averaged as
// LP(e_fast^2) over energy_time_constant_s, and a damping level in [0, 1] that rises towards 1 while that RMS is
// above threshold_N and e_fast keeps changing sign (a leaky count of sign changes beyond +-threshold_N / 2, memory
// crossing_time_constant_s, at least min_crossings: a limit cycle, not the single overshoot of a touch)
// (attack_time_constant_s) and falls back to 0 otherwise (release_time_constant_s). It reacts to
// the oscillation itself, whatever its cause (a kinked contact such as a bottomed button, stick-slip on a stiff
// pad), where a stiffness estimate fitted through the kink does not see the stiff part. update() never allocates.
#include <algorithm>
#include <cmath>

#include "control/filters.hpp"
#include "model/require.hpp"

namespace hfpc::control {

struct OscillationMonitorConfig {
  double threshold_N = 0.0;                ///< RMS of the fast force error that raises the level; 0: off
  double highpass_time_constant_s = 0.05;  ///< e_fast = e - LP(e): passes the loop's 20-100 rad/s
  double energy_time_constant_s = 0.1;     ///< averaging of e_fast^2
  double attack_time_constant_s = 0.03;    ///< level towards 1 while oscillating
  double release_time_constant_s = 2.0;    ///< level back towards 0
  double crossing_time_constant_s = 0.3;   ///< memory of the sign-change count
  double min_crossings = 2.5;              ///< leaky count of sign changes that makes it an oscillation
  void validate() const {
    constexpr Require require{"OscillationMonitorConfig"};
    require(std::isfinite(threshold_N) && threshold_N >= 0.0, "threshold_N", ">= 0 N");
    for (const double tau : {highpass_time_constant_s, energy_time_constant_s, attack_time_constant_s,
                             release_time_constant_s, crossing_time_constant_s})
      require(std::isfinite(tau) && tau > 0.0, "time constants", "> 0 s");
    require(std::isfinite(min_crossings) && min_crossings >= 0.0, "min_crossings", ">= 0");
  }
};

class OscillationMonitor {
 public:
  void configure(const OscillationMonitorConfig& config) {
    config.validate();
    config_ = config;
    reset();
  }
  void reset() {
    started_ = false;
    error_slow_N_ = energy_N2_ = level_ = crossings_ = 0.0;
    last_sign_ = 0;
  }
  /// One cycle of the force error (N); returns the damping level in [0, 1].
  double update(double force_error_N, double dt_s) {
    if (config_.threshold_N <= 0.0 || !std::isfinite(force_error_N) || !(dt_s > 0.0)) return level_;
    if (!started_) error_slow_N_ = force_error_N;
    started_ = true;
    first_order_toward(error_slow_N_, force_error_N, dt_s, config_.highpass_time_constant_s);
    const double fast_N = force_error_N - error_slow_N_;
    first_order_toward(energy_N2_, fast_N * fast_N, dt_s, config_.energy_time_constant_s);
    const int sign = fast_N > 0.5 * config_.threshold_N ? 1 : (fast_N < -0.5 * config_.threshold_N ? -1 : 0);
    crossings_ *= std::exp(-dt_s / config_.crossing_time_constant_s);
    if (sign != 0 && sign != last_sign_) {
      if (last_sign_ != 0) crossings_ += 1.0;
      last_sign_ = sign;
    }
    const bool oscillating = rms_N() > config_.threshold_N && crossings_ >= config_.min_crossings;
    first_order_toward(level_, oscillating ? 1.0 : 0.0, dt_s,
                       oscillating ? config_.attack_time_constant_s : config_.release_time_constant_s);
    return level_;
  }
  double rms_N() const { return std::sqrt(energy_N2_); }
  double level() const { return level_; }

 private:
  OscillationMonitorConfig config_{};
  bool started_ = false;
  double error_slow_N_ = 0.0;
  double energy_N2_ = 0.0;
  double level_ = 0.0;
  double crossings_ = 0.0;
  int last_sign_ = 0;
};

}  // namespace hfpc::control
