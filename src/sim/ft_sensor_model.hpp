// SPDX-License-Identifier: Apache-2.0
#pragma once
// ATI Mini45 SI-145-5 model (datasheet and lab measurements): Gaussian noise on every raw sample at the physics rate,
// the built-in 8 Hz low-pass as a 2nd-order Butterworth biquad at that rate, an optional random-walk zero drift, the
// software offset of the bias command (report section 4.2) and optional output quantisation. The stream the controller
// receives (a Net F/T box over UDP) samples that output at FtSensorConfig::sample_rate_Hz and holds it, each sample
// arriving latency_s late. Seeded; no heap use after construction.
#include <array>
#include <cstdint>
#include <random>

#include "model/types.hpp"
#include "signal/low_pass.hpp"
#include "sim/world_config.hpp"

namespace hfpc::sim {

class FtSensorModel {
 public:
  FtSensorModel(const FtSensorConfig& config, double sample_period_s, std::uint64_t seed);

  /// Reset filter state to `true_reading_s` (noise-free), clear drift and offset, reseed.
  void reset(const Wrench& true_reading_s, std::uint64_t seed);
  /// One raw sample at the physics rate: the true wrench the hand exerts on the sensor, at S in {s}.
  void sample(const Wrench& true_reading_s);
  /// The sensor output as delivered: the latest sample of (filtered + drift) that has arrived, plus the software
  /// offset, quantised if configured.
  Wrench output() const;
  /// The bias command: choose the software offset so that the present output is zero (report 4.2).
  void bias();
  const Wrench& offset() const { return offset_s_; }
  /// Samples delivered since the reset (the stream's sample counter: +1 per sample at sample_rate_Hz).
  std::uint64_t deliveries() const { return deliveries_; }
  /// Standard deviation of the filtered noise per channel (for tests and documentation).
  Wrench filtered_noise_sigma() const;

 private:
  FtSensorConfig config_;
  double sample_period_s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  signal::ButterworthLowPass2<6> filter_;  ///< passes the wrench through when filter_cutoff_Hz <= 0
  Wrench sigma_ = Wrench::Zero();
  Wrench filtered_ = Wrench::Zero();
  Wrench drift_ = Wrench::Zero();
  Wrench offset_s_ = Wrench::Zero();
  /// (filtered + drift) of the last kHistory physics steps, newest at history_head_.
  static constexpr int kHistory = FtSensorConfig::kMaxLatencySteps + 1;
  std::array<Wrench, kHistory> history_{};
  int history_head_ = 0;
  int latency_steps_ = 0;
  double delivery_period_s_ = 0.0;  ///< 0: every physics step
  double time_s_ = 0.0;
  double next_delivery_s_ = 0.0;
  Wrench delivered_ = Wrench::Zero();
  std::uint64_t deliveries_ = 0;
};

}  // namespace hfpc::sim
