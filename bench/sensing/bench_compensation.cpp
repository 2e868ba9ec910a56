// SPDX-License-Identifier: Apache-2.0
// Cost of one compensation cycle (FK + Jacobian + Jdot qd of S + the section 4.3 formulas), and of the
// 60-pose identification (configuration time).
#include <benchmark/benchmark.h>

#include "sensing/calibration.hpp"
#include "sensing/compensation.hpp"
#include "support/robot_files.hpp"

namespace {

const hfpc::model::RobotModel& lwr_model() { return hfpc::test::lwr_model(); }

hfpc::sensing::PayloadParameters hand() {
  return hfpc::sensing::PayloadParameters::from_inertia(
      lwr_model().inertia_past_frame(lwr_model().frame_id("ft_sensor")));
}

void BM_Compensate(benchmark::State& state) {
  hfpc::sensing::CompensationOptions options;
  options.rotational_terms = state.range(0) != 0;
  hfpc::sensing::WrenchCompensator compensator(lwr_model(), hand(), options);
  hfpc::JointVector q = hfpc::JointVector::Constant(0.3);
  const hfpc::JointVector qd = hfpc::JointVector::Constant(0.2);
  const hfpc::JointVector qdd = hfpc::JointVector::Constant(-0.1);
  hfpc::Wrench raw;
  raw << 0.1, -2.0, 5.0, 0.01, 0.02, -0.03;
  for (auto _ : state) {
    q(0) += 1e-9;
    benchmark::DoNotOptimize(compensator.compensate(q, qd, qdd, raw));
  }
}
BENCHMARK(BM_Compensate)->Arg(0)->Arg(1);

void BM_Identify60Poses(benchmark::State& state) {
  hfpc::sensing::CalibrationAccumulator accumulator(lwr_model());
  const hfpc::sensing::PayloadParameters p = hand();
  hfpc::model::RobotData data(lwr_model());
  const hfpc::model::FrameId sensor = lwr_model().frame_id("ft_sensor");
  for (const hfpc::JointVector& q : hfpc::sensing::default_calibration_poses()) {
    const hfpc::Vector3 g_s = hfpc::sensing::gravity_in_frame(lwr_model(), data, sensor, q);
    accumulator.add_pose(g_s, hfpc::sensing::predict_static_reading(p, g_s));
  }
  for (auto _ : state) benchmark::DoNotOptimize(accumulator.identify());
}
BENCHMARK(BM_Identify60Poses);

}  // namespace
