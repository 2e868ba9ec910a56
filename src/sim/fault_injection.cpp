// SPDX-License-Identifier: Apache-2.0
#include "sim/fault_injection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::sim {
namespace {

constexpr Require require{"sim::WorldConfig", "faults."};
constexpr std::array<EnumName<FtDropoutMode>, 2> kFtDropoutModeNames{
    {{FtDropoutMode::stale, "stale"}, {FtDropoutMode::nan, "nan"}}};

/// Independent stream k of one seed (splitmix64 of seed and stream number).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

FtDropoutMode ft_dropout_mode_from_string(const std::string& name) {
  return enum_from_name(kFtDropoutModeNames, name, "sim::WorldConfig", "faults.ft_dropout_mode");
}

const char* to_string(FtDropoutMode mode) { return enum_name(kFtDropoutModeNames, mode, "nan"); }

void FaultConfig::validate(double control_period_s) const {
  // The ranges are the Bound constants of fault_injection.hpp (the scenario keys world.faults.* take them too).
  require(kFtDropoutStart, "ft_dropout_start_s", ft_dropout_start_s);
  require(kFtDropoutDuration, "ft_dropout_duration_s", ft_dropout_duration_s);
  require(std::isfinite(ft_spike_rate_Hz) && ft_spike_rate_Hz >= 0.0 && ft_spike_rate_Hz * control_period_s <= 1.0,
          "ft_spike_rate_Hz", "[0, 1 / control_period_s]", ft_spike_rate_Hz);
  require(kFtSpikeForce, "ft_spike_force_N", ft_spike_force_N);
  for (int i = 0; i < 3; ++i) require(kFtDriftRamp, "ft_drift_ramp_N[" + std::to_string(i) + "]", ft_drift_ramp_N[i]);
  require(kFtDriftRampDuration, "ft_drift_ramp_duration_s", ft_drift_ramp_duration_s);
  require(std::isfinite(encoder_glitch_rate_Hz) && encoder_glitch_rate_Hz >= 0.0 &&
              encoder_glitch_rate_Hz * control_period_s <= 1.0,
          "encoder_glitch_rate_Hz", "[0, 1 / control_period_s]", encoder_glitch_rate_Hz);
  require(kEncoderGlitch, "encoder_glitch_rad", encoder_glitch_rad);
  require(kSkipCycleProbability, "skip_cycle_probability", skip_cycle_probability);
  require(kTimestampJitter, "timestamp_jitter_s", timestamp_jitter_s);
  require(timestamp_jitter_s < control_period_s, "timestamp_jitter_s", "below control_period_s", timestamp_jitter_s);
  require(kSlipTime, "slip_time_s", slip_time_s);
  require(kSlipFriction, "slip_friction", slip_friction);
}

FaultInjector::FaultInjector(const FaultConfig& config, double control_period_s)
    : config_(config), control_period_s_(control_period_s) {}

void FaultInjector::reset(std::uint64_t seed, const Wrench& ft_clean_s) {
  spike_rng_.seed(stream_seed(seed, 0));
  glitch_rng_.seed(stream_seed(seed, 1));
  skip_rng_.seed(stream_seed(seed, 2));
  jitter_rng_.seed(stream_seed(seed, 3));
  events_ = {};
  active_ = true;
  t_origin_s_ = 0.0;
  t_s_ = 0.0;
  spike_s_.setZero();
  glitch_rad_ = 0.0;
  jitter_s_ = 0.0;
  drift_at_bias_N_.setZero();
  held_reading_s_ = ft_clean_s;
  events_.ft_dropout = in_dropout(0.0);
}

bool FaultInjector::skip_command() {
  events_.command_skipped =
      active_ && config_.skip_cycle_probability > 0.0 && uniform01(skip_rng_) < config_.skip_cycle_probability;
  if (events_.command_skipped) ++events_.skipped_count;
  return events_.command_skipped;
}

void FaultInjector::next_measurement(double t_s, const Wrench& ft_clean_s) {
  t_s_ = t_s - t_origin_s_;
  spike_s_.setZero();
  if (!active_) {
    events_.ft_spike = events_.ft_dropout = false;
    events_.encoder_glitch_joint = -1;
    jitter_s_ = 0.0;
    held_reading_s_ = ft_clean_s;
    return;
  }
  // Single-sample spikes: never two in a row (two would be indistinguishable from a step at two samples).
  const bool previous_spike = events_.ft_spike;
  events_.ft_spike = config_.ft_spike_rate_Hz > 0.0 &&
                     uniform01(spike_rng_) < config_.ft_spike_rate_Hz * control_period_s_ && !previous_spike;
  if (events_.ft_spike) {
    const int axis = std::min(2, static_cast<int>(3.0 * uniform01(spike_rng_)));
    spike_s_[axis] = uniform01(spike_rng_) < 0.5 ? -config_.ft_spike_force_N : config_.ft_spike_force_N;
    ++events_.spike_count;
  }
  const bool previous_glitch = events_.encoder_glitch_joint >= 0;
  events_.encoder_glitch_joint = -1;
  if (config_.encoder_glitch_rate_Hz > 0.0 &&
      uniform01(glitch_rng_) < config_.encoder_glitch_rate_Hz * control_period_s_ && !previous_glitch) {
    events_.encoder_glitch_joint = std::min(kNumJoints - 1, static_cast<int>(kNumJoints * uniform01(glitch_rng_)));
    glitch_rad_ = uniform01(glitch_rng_) < 0.5 ? -config_.encoder_glitch_rad : config_.encoder_glitch_rad;
    ++events_.glitch_count;
  }
  jitter_s_ =
      config_.timestamp_jitter_s > 0.0 ? config_.timestamp_jitter_s * (2.0 * uniform01(jitter_rng_) - 1.0) : 0.0;
  events_.ft_dropout = in_dropout(t_s_);
  if (!events_.ft_dropout) held_reading_s_ = faulty_reading(ft_clean_s);
}

void FaultInjector::on_bias(double t_s, const Wrench& ft_clean_s) {
  drift_at_bias_N_ = active_ ? drift_ramp_N(t_s - t_origin_s_) : Vector3::Zero();
  if (!events_.ft_dropout) held_reading_s_ = faulty_reading(ft_clean_s);
}

bool FaultInjector::in_dropout(double t_s) const {
  return config_.ft_dropout_start_s >= 0.0 && t_s >= config_.ft_dropout_start_s &&
         t_s < config_.ft_dropout_start_s + config_.ft_dropout_duration_s;
}

Vector3 FaultInjector::drift_ramp_N(double t_s) const {
  return config_.ft_drift_ramp_N * std::clamp(t_s / config_.ft_drift_ramp_duration_s, 0.0, 1.0);
}

Wrench FaultInjector::faulty_reading(const Wrench& ft_clean_s) const {
  Wrench out = ft_clean_s + spike_s_;
  out.head<3>() += drift_ramp_N(t_s_) - drift_at_bias_N_;
  return out;
}

void FaultInjector::apply(RobotMeasurement& measurement) const {
  if (!active_) return;
  measurement.time_s += jitter_s_;
  if (events_.encoder_glitch_joint >= 0) measurement.q_msr_rad[events_.encoder_glitch_joint] += glitch_rad_;
  if (!events_.ft_dropout) {
    measurement.ft_raw_s = faulty_reading(measurement.ft_raw_s);
    measurement.ft_cycle_mean_s = faulty_reading(measurement.ft_cycle_mean_s);
    return;
  }
  if (config_.ft_dropout_mode == FtDropoutMode::stale) {
    measurement.ft_raw_s = held_reading_s_;
  } else {
    measurement.ft_raw_s.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  measurement.ft_cycle_mean_s = measurement.ft_raw_s;
}

}  // namespace hfpc::sim
