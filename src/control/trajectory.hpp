// SPDX-License-Identifier: Apache-2.0
#pragma once
// Point-to-point references of report section 2.6 and section 5: quintic for positions/angles (zero velocity and
// acceleration at the end), cubic for the force set point (zero rate at the end). Both start from a general
// state (value, rate[, acceleration]) so that a trajectory can be re-planned from the current reference without a
// jump; with a zero start rate they are exactly the report's polynomials.
#include "model/types.hpp"

namespace hfpc::control {

/// A rest-to-rest quintic (the report's case) peaks at mid-time at this many times its mean rate: 15/8 |dp| / T.
inline constexpr double kQuinticPeakRateFactor = 15.0 / 8.0;

/// Position, velocity, acceleration of a sampled reference.
template <int N>
struct ReferenceSample {
  Eigen::Matrix<double, N, 1> position = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> velocity = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, 1> acceleration = Eigen::Matrix<double, N, 1>::Zero();
};

/// s(tau) = sum c_k tau^k, tau = t - t0, tau in [0, T]: s(0) = p0, s'(0) = v0, s''(0) = a0, s(T) = pf,
/// s'(T) = s''(T) = 0. Before t0 it holds the start, after t0 + T the goal.
template <int N>
class QuinticTrajectory {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  /// Hold `p` (zero rate) from now on.
  void hold(const Vector& p) { plan(0.0, p, Vector::Zero(), Vector::Zero(), p, 0.0); }
  /// duration_s <= 0 jumps to the goal (use only for holds).
  void plan(double t0_s, const Vector& p0, const Vector& v0, const Vector& a0, const Vector& pf, double duration_s) {
    t0_ = t0_s;
    T_ = duration_s > 0.0 ? duration_s : 0.0;
    goal_ = pf;
    c_[0] = p0;
    c_[1] = v0;
    c_[2] = 0.5 * a0;
    if (T_ == 0.0) {
      c_[0] = pf;
      c_[1].setZero();
      c_[2].setZero();
      c_[3].setZero();
      c_[4].setZero();
      c_[5].setZero();
      return;
    }
    const double T = T_, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    const Vector h = pf - p0;
    // Closed form of the three end conditions for c3, c4, c5 (standard quintic with general start state).
    c_[3] = (20.0 * h - (12.0 * v0) * T - (3.0 * a0) * T2) / (2.0 * T3);
    c_[4] = (-30.0 * h + (16.0 * v0) * T + (3.0 * a0) * T2) / (2.0 * T4);
    c_[5] = (12.0 * h - (6.0 * v0) * T - a0 * T2) / (2.0 * T5);
  }
  void sample(double t_s, ReferenceSample<N>& out) const {
    double tau = t_s - t0_;
    if (tau < 0.0) tau = 0.0;
    if (tau >= T_) {
      out.position = goal_;
      out.velocity.setZero();
      out.acceleration.setZero();
      return;
    }
    const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
    out.position = c_[0] + c_[1] * tau + c_[2] * t2 + c_[3] * t3 + c_[4] * t4 + c_[5] * t5;
    out.velocity = c_[1] + 2.0 * c_[2] * tau + 3.0 * c_[3] * t2 + 4.0 * c_[4] * t3 + 5.0 * c_[5] * t4;
    out.acceleration = 2.0 * c_[2] + 6.0 * c_[3] * tau + 12.0 * c_[4] * t2 + 20.0 * c_[5] * t3;
  }
  const Vector& goal() const { return goal_; }
  double end_time_s() const { return t0_ + T_; }

 private:
  double t0_ = 0.0;
  double T_ = 0.0;
  Vector goal_ = Vector::Zero();
  Vector c_[6] = {Vector::Zero(), Vector::Zero(), Vector::Zero(), Vector::Zero(), Vector::Zero(), Vector::Zero()};
};

/// s(tau) = c0 + c1 tau + c2 tau^2 + c3 tau^3: s(0) = f0, s'(0) = fd0, s(T) = ff, s'(T) = 0.
template <int N>
class CubicTrajectory {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  void hold(const Vector& f) { plan(0.0, f, Vector::Zero(), f, 0.0); }
  void plan(double t0_s, const Vector& f0, const Vector& fd0, const Vector& ff, double duration_s) {
    t0_ = t0_s;
    T_ = duration_s > 0.0 ? duration_s : 0.0;
    goal_ = ff;
    if (T_ == 0.0) {
      c0_ = ff;
      c1_.setZero();
      c2_.setZero();
      c3_.setZero();
      return;
    }
    const double T = T_;
    const Vector h = ff - f0;
    c0_ = f0;
    c1_ = fd0;
    c2_ = (3.0 * h - 2.0 * fd0 * T) / (T * T);
    c3_ = (-2.0 * h + fd0 * T) / (T * T * T);
  }
  void sample(double t_s, Vector& value, Vector& rate) const {
    double tau = t_s - t0_;
    if (tau < 0.0) tau = 0.0;
    if (tau >= T_) {
      value = goal_;
      rate.setZero();
      return;
    }
    value = c0_ + c1_ * tau + c2_ * tau * tau + c3_ * tau * tau * tau;
    rate = c1_ + 2.0 * c2_ * tau + 3.0 * c3_ * tau * tau;
  }
  const Vector& goal() const { return goal_; }
  double end_time_s() const { return t0_ + T_; }

 private:
  double t0_ = 0.0;
  double T_ = 0.0;
  Vector goal_ = Vector::Zero();
  Vector c0_ = Vector::Zero(), c1_ = Vector::Zero(), c2_ = Vector::Zero(), c3_ = Vector::Zero();
};

}  // namespace hfpc::control
