// SPDX-License-Identifier: Apache-2.0
// Bare MuJoCo stepping of the pressing scene versus one full interface cycle (physics + gravity compensation +
// F/T sensor model + bookkeeping), and 10 simulated seconds of pressing at 3 N (real-time factor) on the ideal
// and on the realistic plant, each with and without the arm's collision capsules (issue 17: the link geometry
// may cost at most 1.2x), in the scenarios' working posture.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include <mujoco/mujoco.h>

#include "model/kinematics.hpp"
#include "sim/palm_down_ik.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"

namespace {

using namespace hfpc;

/// The palm pressed on the table at 3 N by tau = J_S' w_S (recomputed each cycle at the measured q, as a
/// controller would) plus a joint damping B(q0) / 0.03 s standing in for the controller's damping.
struct PressingScene {
  sim::SimulatedRobot robot;
  const model::RobotModel& model;
  model::RobotData data;
  model::FrameId sensor, palm;
  JointMatrix damping_Nms;
  std::vector<double> settled_qpos, settled_qvel;

  explicit PressingScene(sim::ObjectKind object = sim::ObjectKind::none,
                         sim::PlantProfile profile = sim::PlantProfile::ideal, bool link_geometry = true,
                         bool softhand = false)
      : robot([object, profile, link_geometry, softhand] {
          sim::WorldConfig config;
          config.urdf_path = hfpc::test::lwr_urdf_path();
          config.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
          if (softhand) config.softhand_path = hfpc::test::softhand_path();
          config.object = object;
          config.plant.profile = profile;
          config.link_geometry = link_geometry;
          return config;
        }()),
        model(robot.believed_model()),
        data(model),
        sensor(model.frame_id("ft_sensor")),
        palm(model.frame_id("palm")) {
    // The scenarios' working attitude (heading psi = 2.1416, i.e. yaw = psi - pi) from their working posture, the
    // palm 0.5 mm above the table.
    constexpr double kYaw_rad = -1.0;
    JointVector seed;
    seed << 0.53, 1.13, -0.25, -1.41, -1.57, 1.30, -0.60;
    const auto q0 = sim::palm_down_configuration(model, robot.table_frame(), Vector3(0.0, 0.0, 0.0005), kYaw_rad, seed);
    robot.reset(*q0);
    model::forward_kinematics(model, data, *q0);
    damping_Nms = model::compute_mass_matrix(model, data) / 0.03;
    for (int k = 0; k < 700; ++k) cycle();  // settled in contact before timing
    const mjModel* m = robot.mj_model();
    settled_qpos.assign(robot.mj_data()->qpos, robot.mj_data()->qpos + m->nq);
    settled_qvel.assign(robot.mj_data()->qvel, robot.mj_data()->qvel + m->nv);
  }
  /// One control cycle: measure, pressing command, step.
  void cycle() {
    const RobotMeasurement msr = robot.measure();
    model::forward_kinematics(model, data, msr.q_msr_rad);
    Jacobian J_s;
    model::frame_jacobian(model, data, sensor, J_s);
    const Vector3 p_s = model::frame_pose(model, data, sensor).translation();
    const Vector3 p_e = model::frame_pose(model, data, palm).translation();
    const Vector3 f_push_b(0.0, 0.0, -3.0);
    Wrench w_s;
    w_s << f_push_b, (p_e - p_s).cross(f_push_b);
    RobotCommand cmd;
    cmd.tau_add_Nm.noalias() = J_s.transpose() * w_s - damping_Nms * robot.true_joint_velocities_rad_s();
    robot.command(cmd);
    robot.step_cycle();
  }
  /// Back to the settled pressing state (bare stepping holds the last torques, so it would drift off).
  void restore() {
    mjData* d = robot.mj_data();
    std::copy(settled_qpos.begin(), settled_qpos.end(), d->qpos);
    std::copy(settled_qvel.begin(), settled_qvel.end(), d->qvel);
  }
};

void BM_BareMjStep(benchmark::State& state) {
  PressingScene scene;
  const mjModel* m = scene.robot.mj_model();
  mjData* d = scene.robot.mj_data();
  int steps = 0;
  for (auto _ : state) {
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qacc);
    if (++steps % 300 == 0) scene.restore();
  }
  state.counters["contacts"] = d->ncon;
  state.counters["sim_s_per_s"] = benchmark::Counter(m->opt.timestep, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BareMjStep);

void BM_InterfaceCycle(benchmark::State& state) {
  PressingScene scene;
  const int substeps = scene.robot.config().substeps();
  int cycles = 0;
  for (auto _ : state) {
    scene.cycle();
    if (++cycles % 100 == 0) scene.restore();
  }
  state.counters["physics_steps"] = substeps;
  state.counters["contacts"] = scene.robot.mj_data()->ncon;
  state.counters["sim_s_per_s"] =
      benchmark::Counter(scene.robot.config().control_period_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_InterfaceCycle);

void BM_TenSecondsPressing(benchmark::State& state) {
  const auto object = static_cast<sim::ObjectKind>(state.range(0));
  const auto profile = static_cast<sim::PlantProfile>(state.range(1));
  const bool link_geometry = state.range(2) != 0;
  PressingScene scene(object, profile, link_geometry);
  // Without the link geometry, the world as before issue 17: no contact filter either (sim/contact_filter.hpp).
  const mjfConFilt filter = mjcb_contactfilter;
  if (!link_geometry) mjcb_contactfilter = nullptr;
  const int cycles = static_cast<int>(10.0 / scene.robot.config().control_period_s);
  for (auto _ : state) {
    for (int k = 0; k < cycles; ++k) scene.cycle();
  }
  mjcb_contactfilter = filter;
  state.SetLabel(std::string(sim::to_string(object)) + ", " + sim::to_string(profile) + " plant, " +
                 (link_geometry ? "link geometry" : "no link geometry"));
  state.counters["link_clearance_m"] = scene.robot.ground_truth().min_link_clearance_m;
  state.counters["contact_force_N"] = scene.robot.ground_truth().contact_wrench_ws_at_palm[2];
  state.counters["realtime_factor"] = benchmark::Counter(10.0, benchmark::Counter::kIsIterationInvariantRate);
}
// The ideal and the realistic plant side by side (issue 10: the realistic one may cost at most 1.3x), each without
// and with the link geometry (issue 17: at most 1.2x). Args: object, plant profile, link geometry.
BENCHMARK(BM_TenSecondsPressing)
    ->ArgsProduct({{static_cast<int>(sim::ObjectKind::none), static_cast<int>(sim::ObjectKind::ruler)},
                   {static_cast<int>(sim::PlantProfile::ideal), static_cast<int>(sim::PlantProfile::realistic)},
                   {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// Issue 12: the SoftHand's 19 finger joints, tendon and motor against the rigid hand, the scenarios' world
// (realistic plant, link geometry, the ruler), side by side in one run (the hand may cost at most 1.5x).
void BM_TenSecondsPressingHand(benchmark::State& state) {
  const bool softhand = state.range(0) != 0;
  PressingScene scene(sim::ObjectKind::ruler, sim::PlantProfile::realistic, true, softhand);
  const int cycles = static_cast<int>(10.0 / scene.robot.config().control_period_s);
  for (auto _ : state) {
    for (int k = 0; k < cycles; ++k) scene.cycle();
  }
  state.SetLabel(softhand ? "ruler, realistic plant, SoftHand" : "ruler, realistic plant, rigid hand");
  state.counters["realtime_factor"] = benchmark::Counter(10.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TenSecondsPressingHand)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
