// SPDX-License-Identifier: Apache-2.0
#pragma once
// One-DoF model of the z force loop (docs/control.md, "Loop model"): the law a = K_f (F_des - F) - B_f zd + a_I,
// a_I = K_i * sum (F_des - F) dt, through eq. 18 as u = Lambda_z a + F_meas (the measured wrench w_S fed back), the
// FRI command delay and zero-order hold, the joint-torque loop lag, a pad of stiffness k_e and damping c_e, and the
// F/T chain (sample-and-hold at the delivery rate, transport latency, and a 2nd-order Butterworth: the box's at the
// raw rate, or the software one at the control rate). Velocity: backward difference of z at the control period,
// exponentially smoothed (report 6.1.2). Optionally the momentum observer (control/disturbance_observer.hpp) along
// z, r = K_o (Lambda_z v_est - integral of (u_known - F_obs + r) dt), cancelled as u -= r, with u_known the command
// sent observer_delay_cycles + 1 cycles before and F_obs the F/T record without the software filter.
//
// Two independent routes over the same loop:
//  * loop_gain(): the open loop L(jw) cut at the applied force (frequency domain, closed forms), margins from the
//    Nyquist criterion (winding number of 1 + g e^{-j phi} L);
//  * simulate(): the same loop in the time domain, cycle by cycle, the plant integrated at 0.1 ms.
#include <algorithm>
#include <cmath>
#include <complex>
#include <deque>
#include <numbers>
#include <vector>

#include "control/filters.hpp"

namespace hfpc::test {

struct ForceLoopParams {
  double mass_kg = 1.2;  ///< Lambda_z of the arm at the palm (believed = true)
  /// The hand between the F/T sensor and the contact (part of Lambda_z): the sensor weighs its inertial force
  /// m_h zdd, and the compensation subtracts m_h times the rate estimator's acceleration (report 4.3).
  double hand_mass_kg = 0.0;
  double k_e_N_m = 1500.0;  ///< contact stiffness
  double c_e_Ns_m = 6.0;    ///< contact damping
  double K_f = 1.0;         ///< 1/kg
  double B_f = 30.0;        ///< 1/s
  double K_i = 3.0;         ///< 1/(kg s)
  double control_period_s = 0.003;
  double velocity_alpha = 0.2;
  int command_delay_cycles = 1;
  double torque_time_constant_s = 0.001;
  double filter_cutoff_Hz = 8.0;
  double raw_rate_Hz = 1000.0;
  double sensor_rate_Hz = 500.0;  ///< F/T delivery (sample and hold)
  double sensor_latency_s = 0.001;
  /// false: the Butterworth runs in the box at raw_rate_Hz (the report's chain); true: in software at the control
  /// rate on the delivered record (the scenarios' chain), and the observer takes the unfiltered record
  bool software_filter = false;
  double observer_gain_per_s = 0.0;  ///< K_o; 0: no observer
  /// The command delay the observer assumes (controller key); a fraction blends the two neighbouring commands
  double observer_delay_cycles = 1.0;
  /// eq. 18's contact term on z: 1 the measured force (the report's, u = Lambda a + F_meas), 0 the reference force
  double measured_force_feedthrough = 1.0;
  double actuator_gain = 1.0;  ///< g: applied force = g * commanded (the margin's scale factor)
};

using Complex = std::complex<double>;

inline Complex zero_order_hold(Complex s, double T) { return T > 0.0 ? (1.0 - std::exp(-s * T)) / (s * T) : 1.0; }

/// 2nd-order Butterworth low-pass (bilinear transform with prewarping) at sample rate f_Hz, evaluated at s.
inline Complex butterworth(Complex s, double cutoff_Hz, double f_Hz) {
  const double k = std::tan(std::numbers::pi * cutoff_Hz / f_Hz);
  const double norm = 1.0 + std::numbers::sqrt2 * k + k * k;
  const double b0 = k * k / norm, a1 = 2.0 * (k * k - 1.0) / norm, a2 = (1.0 - std::numbers::sqrt2 * k + k * k) / norm;
  const Complex zi = std::exp(-s / f_Hz);
  return b0 * (1.0 + 2.0 * zi + zi * zi) / (1.0 + a1 * zi + a2 * zi * zi);
}

/// The command the observer takes as the one that acted, per command sent: z^-(1 + d_o), d_o blended linearly.
inline Complex assumed_command(const ForceLoopParams& p, Complex z) {
  const double whole = std::floor(p.observer_delay_cycles), fraction = p.observer_delay_cycles - whole;
  return (1.0 - fraction) * std::pow(z, -(1.0 + whole)) + fraction * std::pow(z, -(2.0 + whole));
}

/// Open-loop gain L(jw), cut at the applied force: closed loop is 1 + L = 0.
inline Complex loop_gain(const ForceLoopParams& p, double w_rad_s) {
  const Complex s(0.0, w_rad_s);
  const double Ts = p.control_period_s;
  const Complex z = std::exp(s * Ts);
  const Complex plant = 1.0 / (p.mass_kg * s * s + p.c_e_Ns_m * s + p.k_e_N_m);  // z / u_applied
  const Complex contact = p.k_e_N_m + p.c_e_Ns_m * s;                            // F_true / z
  const Complex wrist = contact + p.hand_mass_kg * s * s;                        // sensor's force / z
  const Complex record = zero_order_hold(s, 1.0 / p.sensor_rate_Hz) * std::exp(-s * p.sensor_latency_s);
  const Complex filter = butterworth(s, p.filter_cutoff_Hz, p.software_filter ? 1.0 / Ts : p.raw_rate_Hz);
  // v_est / z: smoothed backward difference; the acceleration estimate: the same applied to v_est.
  const Complex smoothing = p.velocity_alpha / (1.0 - (1.0 - p.velocity_alpha) / z);
  const Complex velocity = smoothing * (1.0 - 1.0 / z) / Ts;
  const Complex acceleration = smoothing * (1.0 - 1.0 / z) / Ts * velocity;
  // The compensated record (the inertia term uses q at the control instant, no sensor latency) and the force law's
  // F_meas: the software filter on the compensated record, or the box's on the raw reading.
  const Complex compensated = record * wrist - p.hand_mass_kg * acceleration;
  const Complex F_meas =
      p.software_filter ? filter * compensated : filter * record * wrist - p.hand_mass_kg * acceleration;
  const Complex integral = p.K_i * Ts / (1.0 - 1.0 / z);
  // u = -(m (K_f + I) - feedthrough) F_meas - m B_f v_est (+ reference terms).
  Complex controller =
      (p.mass_kg * (p.K_f + integral) - p.measured_force_feedthrough) * F_meas + p.mass_kg * p.B_f * velocity;
  if (p.observer_gain_per_s > 0.0) {
    // r_k = K_o (m v_k - I_k), I_k = I_{k-1} + Ts (u_known_k - F_obs_k + r_{k-1}), u_known = z^-(1+d_o) u, and u -= r:
    // u = -[C D + K_o m (1 - z^-1) v_est + K_o Ts F_obs] / (D - K_o Ts z^-(1+d_o)), D = 1 - (1 - K_o Ts) z^-1.
    const double KoTs = p.observer_gain_per_s * Ts;
    const Complex D = 1.0 - (1.0 - KoTs) / z;
    // The compensated record (the scenarios' chain), or the box-filtered reading the force law takes too.
    const Complex F_obs = p.software_filter ? compensated : F_meas;
    controller = (controller * D + p.observer_gain_per_s * p.mass_kg * (1.0 - 1.0 / z) * velocity + KoTs * F_obs) /
                 (D - KoTs * assumed_command(p, z));
  }
  const Complex actuator = p.actuator_gain * std::exp(-s * (p.command_delay_cycles * Ts)) * zero_order_hold(s, Ts) /
                           (1.0 + s * p.torque_time_constant_s);
  return actuator * plant * controller;
}

struct LoopMargins {
  int unstable_poles = 0;              ///< closed-loop poles in the right half plane (Nyquist)
  double gain_margin = 0.0;            ///< smallest g > 1 with g L unstable (inf if none up to 100)
  double phase_margin_deg = 0.0;       ///< smallest extra phase lag that destabilises (180 if none)
  double modulus_margin = 0.0;         ///< min |1 + L|
  double crossover_rad_s = 0.0;        ///< highest w with |L| crossing 1
  double phase_crossover_rad_s = 0.0;  ///< w where g_margin L passes through -1 (oscillation at the limit)
};

class LoopAnalysis {
 public:
  explicit LoopAnalysis(const ForceLoopParams& p)
      : integrators_((p.K_i > 0.0 ? 1 : 0) + (p.observer_gain_per_s > 0.0 ? 1 : 0)) {
    const double w_max = std::numbers::pi / p.control_period_s * 0.999;
    const int n = 8000;
    w_.resize(n);
    L_.resize(n);
    for (int i = 0; i < n; ++i) {
      w_[i] = std::pow(10.0, -2.0 + (std::log10(w_max) + 2.0) * i / (n - 1));
      L_[i] = loop_gain(p, w_[i]);
    }
  }
  /// Closed-loop RHP poles of 1 + g e^{-j phi} L (open loop stable but for the integrators at 0).
  int unstable_poles(double g = 1.0, double phi_rad = 0.0) const {
    const Complex rot = g * std::exp(Complex(0.0, -phi_rad));
    double total = 0.0;
    double prev = std::arg(1.0 + rot * L_[0]);
    for (std::size_t i = 1; i < L_.size(); ++i) {
      const double a = std::arg(1.0 + rot * L_[i]);
      double d = a - prev;
      while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
      while (d < -std::numbers::pi) d += 2.0 * std::numbers::pi;
      total += d;
      prev = a;
    }
    // Both frequency halves, and the indentation around the poles at s = 0 (-pi each): the force integral's, and the
    // observer's, whose cancellation fed back through its own known torque integrates too (D - K_o Ts z^-(1+d_o)
    // vanishes at z = 1).
    const double winding = 2.0 * total - integrators_ * std::numbers::pi;
    return static_cast<int>(std::lround(-winding / (2.0 * std::numbers::pi)));
  }
  /// The gain margin alone (0 if the loop is unstable): what margins() computes first, at half its cost.
  double gain_margin() const {
    if (unstable_poles() != 0) return 0.0;
    return bisect([&](double g) { return unstable_poles(g) != 0; }, 1.0, 100.0);
  }
  LoopMargins margins() const {
    LoopMargins m;
    m.unstable_poles = unstable_poles();
    m.modulus_margin = 1e9;
    for (std::size_t i = 0; i < L_.size(); ++i) {
      m.modulus_margin = std::min(m.modulus_margin, std::abs(1.0 + L_[i]));
      if (i > 0 && (std::abs(L_[i - 1]) - 1.0) * (std::abs(L_[i]) - 1.0) < 0.0) m.crossover_rad_s = w_[i];
    }
    m.gain_margin = bisect([&](double g) { return unstable_poles(g) != 0; }, 1.0, 100.0);
    m.phase_margin_deg =
        bisect([&](double phi) { return unstable_poles(1.0, phi * std::numbers::pi / 180.0) != 0; }, 0.0, 180.0);
    // At the critical gain the locus passes through -1: the frequency of the resulting oscillation.
    double best = 1e9;
    for (std::size_t i = 0; i < L_.size(); ++i) {
      const double d = std::abs(1.0 + m.gain_margin * L_[i]);
      if (d < best) {
        best = d;
        m.phase_crossover_rad_s = w_[i];
      }
    }
    return m;
  }

 private:
  template <typename F>
  static double bisect(F unstable, double lo, double hi) {
    // Scan up (geometric) for the first unstable value, then bisect; hi if none.
    double prev = lo;
    const int steps = 400;
    for (int i = 1; i <= steps; ++i) {
      const double x = lo == 0.0 ? hi * i / steps : lo * std::pow(hi / lo, static_cast<double>(i) / steps);
      if (unstable(x)) {
        double a = prev, b = x;
        for (int k = 0; k < 40; ++k) {
          const double c = 0.5 * (a + b);
          (unstable(c) ? b : a) = c;
        }
        return 0.5 * (a + b);
      }
      prev = x;
    }
    return hi;
  }
  int integrators_;
  std::vector<double> w_;
  std::vector<Complex> L_;
};

struct LoopSimulation {
  std::vector<double> t_s;
  std::vector<double> force_N;  ///< true contact force
  bool diverged = false;
};

/// The same loop in the time domain, linear (bilateral contact, no noise): F_des held at 3 N from a start 0.5 N
/// off, so the envelope of F - F_des shows growth or decay.
inline LoopSimulation simulate(const ForceLoopParams& p, double duration_s, double start_error_N = 0.5) {
  const double dt = 1e-4;
  const double Ts = p.control_period_s;
  const double F_des = 3.0;
  double z = (F_des - start_error_N) / p.k_e_N_m, v = 0.0;
  const Eigen::Matrix<double, 1, 1> F_start = Eigen::Matrix<double, 1, 1>::Constant(p.k_e_N_m * z);
  // The box's filter at the raw rate, or the software one at the control rate.
  control::ButterworthLowPass2<1> box_filter(p.filter_cutoff_Hz, p.raw_rate_Hz);
  control::ButterworthLowPass2<1> software_filter(p.filter_cutoff_Hz, 1.0 / Ts);
  box_filter.reset(F_start);
  software_filter.reset(F_start);
  std::deque<std::pair<double, double>> raw;  // (time, value) of the raw-rate samples (box-filtered or not)
  double record = F_start(0), next_sensor = 0.0, next_raw = 0.0, next_control = 0.0;
  double z_prev = z, v_est = 0.0, a_est = 0.0, a_I = 0.0, u_applied = 0.0;  // a_I from zero: only the start error
  double acc = 0.0;                                                         // excites
  double observer_integral = 0.0, observer_r = 0.0;                         // p(0) = m v_est(0) = 0
  // Commands not yet applied: the one computed at cycle k acts from cycle k + command_delay_cycles.
  std::deque<double> queue(static_cast<std::size_t>(p.command_delay_cycles), F_des - start_error_N);
  // Commands sent, newest last: the observer's known torque is the one sent observer_delay_cycles + 1 cycles ago.
  const int whole_delay = static_cast<int>(std::floor(p.observer_delay_cycles));
  const double delay_fraction = p.observer_delay_cycles - whole_delay;
  std::deque<double> sent(static_cast<std::size_t>(whole_delay + 2), F_des - start_error_N);
  double u_cmd = F_des - start_error_N;
  u_applied = u_cmd;
  LoopSimulation out;
  for (double t = 0.0; t < duration_s; t += dt) {
    const double F_true = p.k_e_N_m * z + p.c_e_Ns_m * v;
    if (t >= next_raw - 1e-12) {
      const double F_wrist = F_true + p.hand_mass_kg * acc;  // what the sensor between arm and hand weighs
      const Eigen::Matrix<double, 1, 1> sample = Eigen::Matrix<double, 1, 1>::Constant(F_wrist);
      raw.emplace_back(t, p.software_filter ? F_wrist : box_filter.update(sample)(0));
      if (raw.size() > 200) raw.pop_front();
      next_raw += 1.0 / p.raw_rate_Hz;
    }
    if (t >= next_sensor - 1e-12) {
      // The delivered record: the newest raw-rate sample at least sensor_latency_s old.
      for (auto it = raw.rbegin(); it != raw.rend(); ++it) {
        if (it->first <= t - p.sensor_latency_s + 1e-12) {
          record = it->second;
          break;
        }
      }
      next_sensor += 1.0 / p.sensor_rate_Hz;
    }
    if (t >= next_control - 1e-12) {
      const double v_raw = (z - z_prev) / Ts, v_prev = v_est;
      z_prev = z;
      v_est = (1.0 - p.velocity_alpha) * v_est + p.velocity_alpha * v_raw;
      a_est = (1.0 - p.velocity_alpha) * a_est + p.velocity_alpha * (v_est - v_prev) / Ts;
      const double compensated = record - p.hand_mass_kg * a_est;
      const double F_meas = p.software_filter
                                ? software_filter.update(Eigen::Matrix<double, 1, 1>::Constant(compensated))(0)
                                : compensated;
      const double error = F_des - F_meas;
      a_I += p.K_i * error * Ts;
      const double a = p.K_f * error - p.B_f * v_est + a_I;
      double u = p.mass_kg * a + p.measured_force_feedthrough * F_meas + (1.0 - p.measured_force_feedthrough) * F_des;
      if (p.observer_gain_per_s > 0.0) {
        const double F_obs = p.software_filter ? compensated : F_meas;
        // sent = [u_{k-2-n}, u_{k-1-n}, ..., u_{k-1}]: the one sent 1 + n cycles ago, blended with the one before.
        const double u_known = (1.0 - delay_fraction) * sent[1] + delay_fraction * sent[0];
        observer_integral += (u_known - F_obs + observer_r) * Ts;
        observer_r = p.observer_gain_per_s * (p.mass_kg * v_est - observer_integral);
        u -= observer_r;
      }
      sent.push_back(u);
      sent.pop_front();
      queue.push_back(u);
      u_cmd = queue.front();
      queue.pop_front();
      next_control += Ts;
      out.t_s.push_back(t);
      out.force_N.push_back(F_true);
    }
    if (p.torque_time_constant_s > 0.0)
      u_applied += (u_cmd - u_applied) * (1.0 - std::exp(-dt / p.torque_time_constant_s));
    else
      u_applied = u_cmd;
    acc = (p.actuator_gain * u_applied - F_true) / p.mass_kg;
    v += acc * dt;
    z += v * dt;
    if (!std::isfinite(z) || std::abs(F_true) > 1e6) {
      out.diverged = true;
      break;
    }
  }
  return out;
}

/// RMS of F about its mean over [t0, t1): the oscillation's size (a loop without integral and g != 1 settles off
/// 3 N, which is not an oscillation).
inline double error_rms(const LoopSimulation& s, double t0, double t1) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    if (s.t_s[i] < t0 || s.t_s[i] >= t1) continue;
    sum += s.force_N[i];
    sum2 += s.force_N[i] * s.force_N[i];
    ++n;
  }
  if (n == 0) return 0.0;
  const double mean = sum / n;
  return std::sqrt(std::max(sum2 / n - mean * mean, 0.0));
}

/// Dominant oscillation frequency of F over [t0, t1) from its mean crossings (rad/s).
inline double oscillation_rad_s(const LoopSimulation& s, double t0, double t1) {
  double mean = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.t_s.size(); ++i)
    if (s.t_s[i] >= t0 && s.t_s[i] < t1) mean += s.force_N[i], ++n;
  mean /= std::max(n, 1);
  int crossings = 0;
  double first = -1.0, last = -1.0;
  for (std::size_t i = 1; i < s.t_s.size(); ++i) {
    if (s.t_s[i] < t0 || s.t_s[i] >= t1) continue;
    if ((s.force_N[i - 1] - mean) * (s.force_N[i] - mean) < 0.0) {
      if (first < 0.0) first = s.t_s[i];
      last = s.t_s[i];
      ++crossings;
    }
  }
  return crossings > 1 ? std::numbers::pi * (crossings - 1) / (last - first) : 0.0;
}

}  // namespace hfpc::test
