// SPDX-License-Identifier: Apache-2.0
// One full control cycle of each controller (model terms + outer law + inner loop + null space for the hybrid one),
// the hybrid one also with its model terms through KDL (the KDL-based route of the same cycle, side by side),
// each cycle timed individually with std::chrono: median and p99.9 exported as counters (microseconds). Also one
// IK solve of the approach controller.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "control/approach_controller.hpp"
#include "control/hybrid_controller.hpp"
#include "support/kdl_chain.hpp"
#include "support/kdl_cycle_terms.hpp"
#include "support/robot_files.hpp"

namespace {

using hfpc::JointVector;

const hfpc::model::RobotModel& lwr() { return hfpc::test::lwr_model(); }

JointVector working_q() {
  JointVector q;
  q << 0.382091, 1.38146, -0.200747, -0.707853, 1.70091, -1.39966, 2.0828;
  return q;
}

void export_percentiles(benchmark::State& state, std::vector<double>& samples_us) {
  if (samples_us.empty()) return;
  std::sort(samples_us.begin(), samples_us.end());
  auto at = [&](double p) { return samples_us[static_cast<std::size_t>(p * (samples_us.size() - 1))]; };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["p99.9_us"] = at(0.999);
  state.counters["max_us"] = samples_us.back();
}

template <typename Cycle>
void timed_cycles(benchmark::State& state, Cycle&& cycle) {
  std::vector<double> samples_us;
  samples_us.reserve(200000);
  std::uint64_t k = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    cycle(k++);
    const auto stop = std::chrono::steady_clock::now();
    samples_us.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }
  export_percentiles(state, samples_us);
}

/// One hybrid cycle; with a terms source, the same cycle with its model terms from that route.
void hybrid_cycles(benchmark::State& state, const hfpc::model::CycleTermsSource* terms_source) {
  hfpc::control::HybridController controller;
  controller.configure(lwr(), hfpc::control::HybridControllerConfig{});
  if (terms_source) controller.set_cycle_terms_source(*terms_source);
  hfpc::RobotMeasurement m;
  m.q_msr_rad = working_q();
  controller.activate(m);
  controller.set_pressing_force(0.0, 3.0, 1.0);
  hfpc::Wrench contact = hfpc::Wrench::Zero();
  contact(0) = 2.0;
  timed_cycles(state, [&](std::uint64_t k) {
    const double t = 0.003 * static_cast<double>(k + 1);
    m.q_msr_rad(1) = working_q()(1) + 1e-3 * std::sin(0.01 * static_cast<double>(k));
    benchmark::DoNotOptimize(controller.update(t, 0.003, m, contact));
  });
}

void BM_HybridCycle(benchmark::State& state) { hybrid_cycles(state, nullptr); }
BENCHMARK(BM_HybridCycle)->Iterations(100000)->Unit(benchmark::kMicrosecond);

/// The same cycle, its model terms through KDL's solvers (tests/support/kdl_cycle_terms.hpp): the KDL-based route.
void BM_HybridCycleKdlRoute(benchmark::State& state) {
  const hfpc::model::CycleFrames frames{lwr().frame_id("ft_sensor"), lwr().frame_id("palm"), lwr().frame_id("link_4"),
                                        lwr().frame_id("link_5")};
  hfpc::test::KdlCycleTerms kdl(lwr(), hfpc::test::lwr_kdl_chain(), frames);
  const hfpc::model::CycleTermsSource source = kdl.source();
  hybrid_cycles(state, &source);
}
BENCHMARK(BM_HybridCycleKdlRoute)->Iterations(100000)->Unit(benchmark::kMicrosecond);

void BM_ApproachCycle(benchmark::State& state) {
  hfpc::control::ApproachController controller;
  controller.configure(lwr(), hfpc::control::ApproachControllerConfig{});
  hfpc::RobotMeasurement m;
  m.q_msr_rad = working_q();
  controller.activate(m);
  JointVector goal = working_q();
  goal(0) += 0.3;
  controller.plan_to_joints(0.0, goal, 3.0);
  timed_cycles(state, [&](std::uint64_t k) {
    const double t = 0.003 * static_cast<double>(k % 1000);
    m.q_msr_rad(0) = working_q()(0) + 1e-3 * std::sin(0.01 * static_cast<double>(k));
    benchmark::DoNotOptimize(controller.update(t, 0.003, m));
  });
}
BENCHMARK(BM_ApproachCycle)->Iterations(100000)->Unit(benchmark::kMicrosecond);

void BM_IkSolve(benchmark::State& state) {
  hfpc::model::RobotData data(lwr());
  JointVector q_goal = working_q();
  q_goal += JointVector::Constant(0.3 / std::sqrt(7.0));  // 0.3 rad away
  hfpc::model::forward_kinematics(lwr(), data, q_goal);
  const hfpc::Pose goal = hfpc::model::frame_pose(lwr(), data, lwr().frame_id("palm"));
  const hfpc::control::ApproachControllerConfig config;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hfpc::control::solve_ik(lwr(), goal, working_q(), config));
  }
}
BENCHMARK(BM_IkSolve)->Unit(benchmark::kMicrosecond);

}  // namespace
