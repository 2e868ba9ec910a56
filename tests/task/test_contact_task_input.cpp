// SPDX-License-Identifier: Apache-2.0
// The software F/T filter's input (docs/control.md, "Two F/T paths"): the cycle's mean record when the scenario asks
// for it and the robot interface provides it, the latest record otherwise.
#include <gtest/gtest.h>

#include <limits>

#include "task/contact_task.hpp"

namespace hfpc::task {
namespace {

RobotMeasurement with_records(const Wrench& latest_s, const Wrench& mean_s) {
  RobotMeasurement m;
  m.ft_raw_s = latest_s;
  m.ft_cycle_mean_s = mean_s;
  return m;
}

TEST(ContactTaskInput, TheSoftwareFilterTakesTheCycleMeanOnlyWhenAskedForAndFinite) {
  const Wrench latest_s = (Wrench() << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3).finished();
  const Wrench mean_s = (Wrench() << 1.5, 2.5, 2.0, 0.15, 0.25, 0.35).finished();
  const RobotMeasurement both = with_records(latest_s, mean_s);
  EXPECT_EQ(software_filter_input(both, true), mean_s);
  EXPECT_EQ(software_filter_input(both, false), latest_s);
  // An interface that gives no mean leaves it NaN (RobotMeasurement's default): the latest record then.
  const RobotMeasurement no_mean = with_records(latest_s, RobotMeasurement{}.ft_cycle_mean_s);
  ASSERT_TRUE(no_mean.ft_cycle_mean_s.array().isNaN().all());
  EXPECT_EQ(software_filter_input(no_mean, true), latest_s);
  Wrench partly_nan_s = mean_s;
  partly_nan_s[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(software_filter_input(with_records(latest_s, partly_nan_s), true), latest_s);
}

}  // namespace
}  // namespace hfpc::task
