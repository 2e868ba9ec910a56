// SPDX-License-Identifier: Apache-2.0
// The oscillation monitor of the z force loop (docs/control.md, "Damping against a limit cycle"): its RMS against
// the first-order high-pass's closed-form gain, a limit cycle raising the level, a touch's single overshoot and a
// small oscillation leaving it at zero, and the release.
#include <gtest/gtest.h>

#include <cmath>

#include "control/oscillation_monitor.hpp"

namespace hfpc::control {
namespace {

constexpr double kDt_s = 0.003;

OscillationMonitorConfig config(double threshold_N) {
  OscillationMonitorConfig c;
  c.threshold_N = threshold_N;
  return c;
}

/// Feeds amplitude * sin(w t) for duration_s; returns the last level.
double feed_sine(OscillationMonitor& monitor, double amplitude_N, double w_rad_s, double duration_s, double& t_s) {
  double level = 0.0;
  for (const double end = t_s + duration_s; t_s < end; t_s += kDt_s)
    level = monitor.update(amplitude_N * std::sin(w_rad_s * t_s), kDt_s);
  return level;
}

TEST(OscillationMonitor, RmsIsTheHighPassedSineRms) {
  // e_fast = e - LP(e) is a first-order high-pass, |H(jw)| = w tau / sqrt(1 + (w tau)^2); its RMS A |H| / sqrt 2.
  for (const double w : {20.0, 35.0, 80.0}) {
    OscillationMonitor monitor;
    monitor.configure(config(0.3));
    double t_s = 0.0;
    feed_sine(monitor, 1.0, w, 2.0, t_s);
    const double wt = w * 0.05;
    const double expected_N = wt / std::sqrt(1.0 + wt * wt) / std::sqrt(2.0);
    // The energy filter (0.1 s) leaves a ripple at 2 w: compare the mean over one more period.
    double sum = 0.0;
    int n = 0;
    for (const double end = t_s + 2.0 * M_PI / w; t_s < end; t_s += kDt_s, ++n) {
      monitor.update(std::sin(w * t_s), kDt_s);
      sum += monitor.rms_N();
    }
    EXPECT_NEAR(sum / n, expected_N, 0.05 * expected_N) << w;
  }
}

TEST(OscillationMonitor, ALimitCycleRaisesTheLevelAndItsEndReleasesIt) {
  OscillationMonitor monitor;
  monitor.configure(config(0.3));
  double t_s = 0.0;
  // The button's cycle on its stop: +-2 N at 35 rad/s (README, press_button sweep).
  const double level = feed_sine(monitor, 2.0, 35.0, 0.6, t_s);
  EXPECT_GT(level, 0.95);
  for (const double end = t_s + 5.0; t_s < end; t_s += kDt_s) monitor.update(0.0, kDt_s);
  // Release time constant 2 s: exp(-(5 - ~0.2) / 2) ~ 0.09 left.
  EXPECT_LT(monitor.level(), 0.12);
  EXPECT_GT(monitor.level(), 0.0);
}

TEST(OscillationMonitor, ATouchOvershootOrASmallOscillationLeavesItAtZero) {
  OscillationMonitor touch;
  touch.configure(config(0.3));
  // A touch: the error jumps by 1.5 N and decays with one overshoot of 20 % (a damped step, zeta 0.45, 30 rad/s).
  double max_level = 0.0;
  for (double t_s = 0.0; t_s < 3.0; t_s += kDt_s) {
    const double e = t_s < 0.5 ? 0.0
                               : 1.5 * std::exp(-13.5 * (t_s - 0.5)) *
                                     std::cos(26.8 * (t_s - 0.5));  // one positive lobe, one small negative one
    max_level = std::max(max_level, touch.update(e, kDt_s));
  }
  EXPECT_GT(touch.rms_N(), 0.0);
  EXPECT_LT(max_level, 0.05);
  OscillationMonitor small;
  small.configure(config(0.3));
  double t_s = 0.0;
  EXPECT_EQ(feed_sine(small, 0.3, 35.0, 3.0, t_s), 0.0);  // RMS 0.18 N: friction's stick-slip, below 0.3 N
}

TEST(OscillationMonitor, ThresholdZeroIsOff) {
  OscillationMonitor monitor;
  monitor.configure(config(0.0));
  double t_s = 0.0;
  EXPECT_EQ(feed_sine(monitor, 5.0, 35.0, 1.0, t_s), 0.0);
  OscillationMonitorConfig bad = config(0.3);
  bad.release_time_constant_s = 0.0;
  EXPECT_THROW(monitor.configure(bad), std::invalid_argument);
}

}  // namespace
}  // namespace hfpc::control
