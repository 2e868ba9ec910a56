// SPDX-License-Identifier: Apache-2.0
// Per-call cost of the model terms one control cycle needs (report eq. 18), and the same set through KDL's
// solvers on the same chain for comparison. Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true.
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <string>

#include "model/kinematics.hpp"
#include "support/kdl_chain.hpp"
#include "support/robot_files.hpp"

namespace {

using namespace hfpc;
using namespace hfpc::model;

const RobotModel& lwr() { return hfpc::test::lwr_model(); }

/// A palm-down-like state near the middle of the joint ranges, with moderate joint rates.
JointVector bench_q() { return (JointVector() << 0.3, 0.6, -0.2, -1.4, 0.1, -0.8, 0.4).finished(); }
JointVector bench_qd() { return (JointVector() << 0.2, -0.3, 0.1, 0.4, -0.2, 0.3, -0.1).finished(); }

/// Segment count of the KDL chain up to and including the segment named `name`.
int kdl_segments_to(const std::string& name) {
  const KDL::Chain& chain = hfpc::test::lwr_kdl_chain();
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
    if (chain.getSegment(s).getName() == name) return static_cast<int>(s) + 1;
  return -1;
}

void BM_hfpc_forward_kinematics(benchmark::State& state) {
  RobotData data(lwr());
  const JointVector q = bench_q(), qd = bench_qd();
  for (auto _ : state) {
    forward_kinematics(lwr(), data, q, qd);
    benchmark::DoNotOptimize(data.T_b_body);
  }
}
BENCHMARK(BM_hfpc_forward_kinematics);

void BM_hfpc_frame_pose_palm(benchmark::State& state) {
  RobotData data(lwr());
  const FrameId palm = lwr().frame_id("palm");
  const JointVector q = bench_q();
  for (auto _ : state) {
    forward_kinematics(lwr(), data, q);
    Pose T = frame_pose(lwr(), data, palm);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_hfpc_frame_pose_palm);

/// Jacobian of one frame after forward kinematics (the per-call cost of the Jacobian alone).
void BM_hfpc_frame_jacobian(benchmark::State& state, const char* frame_name) {
  RobotData data(lwr());
  const FrameId frame = lwr().frame_id(frame_name);
  forward_kinematics(lwr(), data, bench_q());
  Jacobian J;
  for (auto _ : state) {
    frame_jacobian(lwr(), data, frame, J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK_CAPTURE(BM_hfpc_frame_jacobian, ft_sensor, "ft_sensor");
BENCHMARK_CAPTURE(BM_hfpc_frame_jacobian, palm, "palm");
BENCHMARK_CAPTURE(BM_hfpc_frame_jacobian, link_4, "link_4");
BENCHMARK_CAPTURE(BM_hfpc_frame_jacobian, link_5, "link_5");

void BM_hfpc_jdot_qd_palm(benchmark::State& state) {
  RobotData data(lwr());
  const FrameId palm = lwr().frame_id("palm");
  forward_kinematics(lwr(), data, bench_q(), bench_qd());
  for (auto _ : state) {
    Vector6 jdot_qd = frame_jdot_qd(lwr(), data, palm);
    benchmark::DoNotOptimize(jdot_qd);
  }
}
BENCHMARK(BM_hfpc_jdot_qd_palm);

void BM_hfpc_mass_matrix(benchmark::State& state) {
  RobotData data(lwr());
  forward_kinematics(lwr(), data, bench_q(), bench_qd());
  for (auto _ : state) benchmark::DoNotOptimize(compute_mass_matrix(lwr(), data));
}
BENCHMARK(BM_hfpc_mass_matrix);

void BM_hfpc_coriolis(benchmark::State& state) {
  RobotData data(lwr());
  forward_kinematics(lwr(), data, bench_q(), bench_qd());
  for (auto _ : state) benchmark::DoNotOptimize(compute_coriolis(lwr(), data));
}
BENCHMARK(BM_hfpc_coriolis);

void BM_hfpc_gravity(benchmark::State& state) {
  RobotData data(lwr());
  forward_kinematics(lwr(), data, bench_q());
  for (auto _ : state) benchmark::DoNotOptimize(compute_gravity(lwr(), data));
}
BENCHMARK(BM_hfpc_gravity);

/// "All model terms one control cycle of eq. 18 needs", as one number.
void BM_hfpc_cycle_terms(benchmark::State& state) {
  RobotData data(lwr());
  const CycleFrames frames{lwr().frame_id("ft_sensor"), lwr().frame_id("palm"), lwr().frame_id("link_4"),
                           lwr().frame_id("link_5")};
  CycleTerms terms;
  const JointVector q = bench_q(), qd = bench_qd();
  for (auto _ : state) {
    compute_cycle_terms(lwr(), data, frames, q, qd, terms);
    benchmark::DoNotOptimize(terms);
  }
}
BENCHMARK(BM_hfpc_cycle_terms);

KDL::JntArray to_kdl(const JointVector& v) {
  KDL::JntArray out(kNumJoints);
  out.data = v;
  return out;
}

void BM_kdl_fk_palm(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(hfpc::test::lwr_kdl_chain());
  const KDL::JntArray q = to_kdl(bench_q());
  KDL::Frame F;
  for (auto _ : state) {
    fk.JntToCart(q, F);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_kdl_fk_palm);

void BM_kdl_jacobian(benchmark::State& state, const char* frame_name) {
  KDL::ChainJntToJacSolver solver(hfpc::test::lwr_kdl_chain());
  const KDL::JntArray q = to_kdl(bench_q());
  const int segments = kdl_segments_to(frame_name);
  KDL::Jacobian J(kNumJoints);
  for (auto _ : state) {
    solver.JntToJac(q, J, segments);
    benchmark::DoNotOptimize(J.data);
  }
}
BENCHMARK_CAPTURE(BM_kdl_jacobian, ft_sensor, "ft_sensor");
BENCHMARK_CAPTURE(BM_kdl_jacobian, palm, "palm");
BENCHMARK_CAPTURE(BM_kdl_jacobian, link_4, "link_4");
BENCHMARK_CAPTURE(BM_kdl_jacobian, link_5, "link_5");

void BM_kdl_jdot_qd_palm(benchmark::State& state) {
  KDL::ChainJntToJacDotSolver solver(hfpc::test::lwr_kdl_chain());
  solver.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);
  KDL::JntArrayVel q(kNumJoints);
  q.q.data = bench_q();
  q.qdot.data = bench_qd();
  KDL::Twist jdot_qd;
  for (auto _ : state) {
    solver.JntToJacDot(q, jdot_qd);
    benchmark::DoNotOptimize(jdot_qd);
  }
}
BENCHMARK(BM_kdl_jdot_qd_palm);

void BM_kdl_mass_matrix(benchmark::State& state) {
  KDL::ChainDynParam dyn(hfpc::test::lwr_kdl_chain(), KDL::Vector(0, 0, -9.81));
  const KDL::JntArray q = to_kdl(bench_q());
  KDL::JntSpaceInertiaMatrix B(kNumJoints);
  for (auto _ : state) {
    dyn.JntToMass(q, B);
    benchmark::DoNotOptimize(B.data);
  }
}
BENCHMARK(BM_kdl_mass_matrix);

void BM_kdl_coriolis(benchmark::State& state) {
  KDL::ChainDynParam dyn(hfpc::test::lwr_kdl_chain(), KDL::Vector(0, 0, -9.81));
  const KDL::JntArray q = to_kdl(bench_q()), qd = to_kdl(bench_qd());
  KDL::JntArray c(kNumJoints);
  for (auto _ : state) {
    dyn.JntToCoriolis(q, qd, c);
    benchmark::DoNotOptimize(c.data);
  }
}
BENCHMARK(BM_kdl_coriolis);

void BM_kdl_gravity(benchmark::State& state) {
  KDL::ChainDynParam dyn(hfpc::test::lwr_kdl_chain(), KDL::Vector(0, 0, -9.81));
  const KDL::JntArray q = to_kdl(bench_q());
  KDL::JntArray g(kNumJoints);
  for (auto _ : state) {
    dyn.JntToGravity(q, g);
    benchmark::DoNotOptimize(g.data);
  }
}
BENCHMARK(BM_kdl_gravity);

/// The same cycle set through KDL: FK and Jacobian of S, E, link 4, link 5, Jdot qd of E and S, B, C qd.
void BM_kdl_cycle_terms(benchmark::State& state) {
  KDL::ChainFkSolverPos_recursive fk(hfpc::test::lwr_kdl_chain());
  KDL::ChainJntToJacSolver jac(hfpc::test::lwr_kdl_chain());
  KDL::ChainJntToJacDotSolver jacdot(hfpc::test::lwr_kdl_chain());
  jacdot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);
  KDL::ChainDynParam dyn(hfpc::test::lwr_kdl_chain(), KDL::Vector(0, 0, -9.81));
  const int segments[4] = {kdl_segments_to("ft_sensor"), kdl_segments_to("palm"), kdl_segments_to("link_4"),
                           kdl_segments_to("link_5")};
  KDL::JntArrayVel qv(kNumJoints);
  qv.q.data = bench_q();
  qv.qdot.data = bench_qd();
  KDL::Frame F[4];
  KDL::Jacobian J[4] = {KDL::Jacobian(kNumJoints), KDL::Jacobian(kNumJoints), KDL::Jacobian(kNumJoints),
                        KDL::Jacobian(kNumJoints)};
  KDL::Twist jdot_qd_ee, jdot_qd_s;
  KDL::JntSpaceInertiaMatrix B(kNumJoints);
  KDL::JntArray c(kNumJoints);
  for (auto _ : state) {
    for (int f = 0; f < 4; ++f) {
      fk.JntToCart(qv.q, F[f], segments[f]);
      jac.JntToJac(qv.q, J[f], segments[f]);
    }
    jacdot.JntToJacDot(qv, jdot_qd_ee, segments[1]);
    jacdot.JntToJacDot(qv, jdot_qd_s, segments[0]);
    dyn.JntToMass(qv.q, B);
    dyn.JntToCoriolis(qv.q, qv.qdot, c);
    benchmark::DoNotOptimize(F);
    benchmark::DoNotOptimize(B.data);
    benchmark::DoNotOptimize(c.data);
  }
}
BENCHMARK(BM_kdl_cycle_terms);

}  // namespace
