// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fault injection of the simulated robot (issue 7): faults of the measurement (F/T dropout, single-sample F/T
// spikes, a linear zero-drift ramp, encoder glitches, time stamp jitter), of the command path (skipped control
// cycles: the robot keeps the last command, as the real FRI does) and of the world (the object slipping: its
// friction on the table drops at a given time). All off by default. Every random fault draws from its own stream
// seeded from the world seed, so enabling one fault changes neither the others nor the sensor noise; no heap use
// after construction. The table height offset and the link mass / payload mismatch are in TableConfig and
// MismatchConfig.
#include <cstdint>
#include <random>
#include <string>

#include "model/bound.hpp"
#include "model/robot_io.hpp"
#include "model/types.hpp"

namespace hfpc::sim {

/// Uniform in [0, 1) from 53 random bits (the same on every platform): every random draw of the simulated robot.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// What the F/T reading shows during a dropout: the last reading repeated bit for bit, or NaN.
enum class FtDropoutMode { stale, nan };

/// Parse "stale" | "nan"; throws std::invalid_argument naming the allowed values.
FtDropoutMode ft_dropout_mode_from_string(const std::string& name);
const char* to_string(FtDropoutMode mode);

struct FaultConfig {
  /// F/T dropout over the measurement times [start, start + duration); start < 0: off.
  double ft_dropout_start_s = -1.0;
  double ft_dropout_duration_s = 0.05;
  FtDropoutMode ft_dropout_mode = FtDropoutMode::stale;

  /// Single-sample spikes: each cycle's reading carries one with probability rate x control period; the spike
  /// is +-ft_spike_force_N (random sign) on one random force axis of {s}, for that one reading only; never two
  /// readings in a row.
  double ft_spike_rate_Hz = 0.0;
  double ft_spike_force_N = 50.0;

  /// Zero drift ramp on the force channels in {s}: 0 at t = 0, growing linearly to ft_drift_ramp_N at
  /// ft_drift_ramp_duration_s, then held. The bias command zeroes what has built up so far (like a real offset).
  Vector3 ft_drift_ramp_N = Vector3::Zero();
  double ft_drift_ramp_duration_s = 20.0;

  /// Encoder glitches: each cycle with probability rate x control period, one random joint reads
  /// +-encoder_glitch_rad (random sign) off for that one measurement; never two measurements in a row.
  double encoder_glitch_rate_Hz = 0.0;
  double encoder_glitch_rad = 0.01;

  /// Skipped control cycles: with this probability the robot ignores the new command and keeps the previous one.
  double skip_cycle_probability = 0.0;

  /// Time stamp jitter: the measurement's time_s is off by a uniform draw in [-jitter, +jitter].
  double timestamp_jitter_s = 0.0;

  /// The object slips: from this time on (< 0: off) the object-table sliding friction is slip_friction.
  double slip_time_s = -1.0;
  double slip_friction = 0.1;

  // The ranges validate() checks (and the scenario keys world.faults.* take). The two rates are bounded by the
  // control period only (a scenario caps them lower: app/scenario_params_world.cpp).
  static constexpr Bound kFtDropoutStart{.lo = -1.0, .hi = 3600.0, .unit = "s (< 0: off)"};
  static constexpr Bound kFtDropoutDuration{.lo = 0.0, .hi = 10.0, .lo_open = true, .unit = "s"};
  static constexpr Bound kFtSpikeForce{.lo = 0.0, .hi = 500.0, .unit = "N"};
  static constexpr Bound kFtDriftRamp{.lo = -10.0, .hi = 10.0, .unit = "N"};  ///< each axis
  static constexpr Bound kFtDriftRampDuration{.lo = 0.001, .hi = 3600.0, .unit = "s"};
  static constexpr Bound kEncoderGlitch{.lo = 0.0, .hi = 0.5, .unit = "rad"};
  static constexpr Bound kSkipCycleProbability{.lo = 0.0, .hi = 0.9};
  static constexpr Bound kTimestampJitter{.lo = 0.0, .hi = 0.01, .unit = "s"};  ///< also < control period
  static constexpr Bound kSlipTime{.lo = -1.0, .hi = 3600.0, .unit = "s (< 0: off)"};
  static constexpr Bound kSlipFriction{.lo = 0.0, .hi = 2.0};

  /// Throws std::invalid_argument naming the parameter ("sim::WorldConfig: faults.<name>") and its range.
  void validate(double control_period_s) const;
};

/// What the faults did (evaluation and logging only; never feed it to a controller).
struct FaultEvents {
  bool ft_dropout = false;        ///< the present reading is in a dropout window
  bool ft_spike = false;          ///< the present reading carries a spike
  int encoder_glitch_joint = -1;  ///< the joint whose present reading is glitched, or -1
  bool command_skipped = false;   ///< the last cycle ran on the previous command
  bool slipped = false;           ///< the object friction has dropped
  std::uint64_t spike_count = 0;
  std::uint64_t glitch_count = 0;
  std::uint64_t skipped_count = 0;
};

/// The random and timed faults of the measurement and the command path (the slip is done by SimulatedRobot on
/// its mjModel). Call order per cycle: skip_command() before the physics, next_measurement() after it.
class FaultInjector {
 public:
  FaultInjector(const FaultConfig& config, double control_period_s);

  /// Back to t = 0: reseed every stream, no events, drift ramp from zero; ft_clean_s is the reading at t = 0.
  void reset(std::uint64_t seed, const Wrench& ft_clean_s);
  /// Suspend every fault (no draws, nothing applied) until start_at(), e.g. during a calibration run.
  void suspend() { active_ = false; }
  /// Activate the faults with their clock at t_origin_s: the timed faults (dropout, drift ramp, slip) count
  /// from there. reset() restores the default: active, origin 0.
  void start_at(double t_origin_s) {
    active_ = true;
    t_origin_s_ = t_origin_s;
  }
  bool active() const { return active_; }
  /// Whether the robot ignores the command for the cycle about to run (one draw per cycle).
  bool skip_command();
  /// Draw the events of the measurement at t_s (after the cycle's physics); ft_clean_s is the sensor output.
  void next_measurement(double t_s, const Wrench& ft_clean_s);
  /// The sensor's bias command at t_s: the drift built up so far becomes part of the zeroed offset.
  void on_bias(double t_s, const Wrench& ft_clean_s);
  /// Apply the present events to a measurement whose ft_raw_s is the sensor output without faults.
  void apply(RobotMeasurement& measurement) const;
  /// True once, at the first measurement time >= slip_time_s.
  bool slip_due(double t_s) const {
    return active_ && config_.slip_time_s >= 0.0 && !events_.slipped && t_s - t_origin_s_ >= config_.slip_time_s;
  }
  void mark_slipped() { events_.slipped = true; }
  const FaultEvents& events() const { return events_; }
  const FaultConfig& config() const { return config_; }

 private:
  bool in_dropout(double t_s) const;
  Vector3 drift_ramp_N(double t_s) const;
  Wrench faulty_reading(const Wrench& ft_clean_s) const;

  FaultConfig config_;
  double control_period_s_;
  std::mt19937_64 spike_rng_, glitch_rng_, skip_rng_, jitter_rng_;
  FaultEvents events_;
  bool active_ = true;
  double t_origin_s_ = 0.0;
  /// Time of the present measurement on the fault clock.
  double t_s_ = 0.0;
  Wrench spike_s_ = Wrench::Zero();
  double glitch_rad_ = 0.0;
  double jitter_s_ = 0.0;
  Vector3 drift_at_bias_N_ = Vector3::Zero();
  Wrench held_reading_s_ = Wrench::Zero();
};

}  // namespace hfpc::sim
