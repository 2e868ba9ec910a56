// SPDX-License-Identifier: Apache-2.0
#include "sim/ft_sensor_model.hpp"

#include <cmath>

namespace hfpc::sim {

FtSensorModel::FtSensorModel(const FtSensorConfig& config, double sample_period_s, std::uint64_t seed)
    : config_(config), sample_period_s_(sample_period_s), rng_(seed) {
  if (config.filter_cutoff_Hz > 0.0) filter_.configure(config.filter_cutoff_Hz, 1.0 / sample_period_s);
  sigma_.head<3>() = config.force_noise_sigma_N;
  sigma_.tail<3>() = config.torque_noise_sigma_Nm;
  latency_steps_ = static_cast<int>(std::lround(config.latency_s / sample_period_s));
  delivery_period_s_ = config.sample_rate_Hz > 0.0 ? 1.0 / config.sample_rate_Hz : 0.0;
}

void FtSensorModel::reset(const Wrench& true_reading_s, std::uint64_t seed) {
  rng_.seed(seed);
  unit_normal_.reset();
  filter_.reset(true_reading_s);
  filtered_ = true_reading_s;
  drift_.setZero();
  offset_s_.setZero();
  history_.fill(true_reading_s);
  history_head_ = 0;
  time_s_ = 0.0;
  next_delivery_s_ = delivery_period_s_;
  delivered_ = true_reading_s;
  deliveries_ = 0;
}

void FtSensorModel::sample(const Wrench& true_reading_s) {
  const double sqrt_dt = std::sqrt(sample_period_s_);
  Wrench noisy;
  for (int i = 0; i < 6; ++i) noisy[i] = true_reading_s[i] + sigma_[i] * unit_normal_(rng_);
  filtered_ = filter_.update(noisy);
  if (config_.force_drift_N_per_sqrt_s > 0.0 || config_.torque_drift_Nm_per_sqrt_s > 0.0) {
    for (int i = 0; i < 6; ++i) {
      const double rate = i < 3 ? config_.force_drift_N_per_sqrt_s : config_.torque_drift_Nm_per_sqrt_s;
      drift_[i] += rate * sqrt_dt * unit_normal_(rng_);
    }
  }
  history_head_ = (history_head_ + 1) % kHistory;
  history_[static_cast<std::size_t>(history_head_)] = filtered_ + drift_;
  time_s_ += sample_period_s_;
  // A sample taken now arrives latency_steps_ later: what arrives now was taken that many steps ago.
  if (delivery_period_s_ <= 0.0 || time_s_ >= next_delivery_s_ - 1e-6 * sample_period_s_) {
    delivered_ = history_[static_cast<std::size_t>((history_head_ - latency_steps_ + kHistory) % kHistory)];
    if (delivery_period_s_ > 0.0) next_delivery_s_ += delivery_period_s_;
    ++deliveries_;
  }
}

Wrench FtSensorModel::output() const {
  Wrench out = delivered_ + offset_s_;
  if (config_.quantise) {
    for (int i = 0; i < 3; ++i) {
      out[i] = config_.force_resolution_N[i] * std::round(out[i] / config_.force_resolution_N[i]);
      out[i + 3] = config_.torque_resolution_Nm[i] * std::round(out[i + 3] / config_.torque_resolution_Nm[i]);
    }
  }
  return out;
}

void FtSensorModel::bias() { offset_s_ = -delivered_; }

Wrench FtSensorModel::filtered_noise_sigma() const { return sigma_ * std::sqrt(filter_.noise_gain()); }

}  // namespace hfpc::sim
