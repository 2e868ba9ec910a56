// SPDX-License-Identifier: Apache-2.0
// The whole control loop of a scenario, as `hfpc run` drives it (run_control_loop with ScenarioCycle), on the
// realistic plant: the measurement, the supervisor's filters, ContactTask::update (the software F/T filter,
// compensation, the hybrid and approach controllers, the disturbance observer, the stiffness scheduling), the
// supervisor's check, the command, the cycle's record and log.csv row and the simulator's step allocate nothing in
// any cycle, from the approach to the end of the retreat, and the drag finishes. The tare runs through the same
// loop, also allocation-free. The payload is the URDF's (no calibration: allocation, not accuracy, is the point).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/arm_file.hpp"
#include "app/control_loop.hpp"
#include "app/run_log.hpp"
#include "app/scenario.hpp"
#include "app/scenario_cycle.hpp"
#include "app/sim_robot_adapter.hpp"
#include "app/tare.hpp"
#include "sensing/payload.hpp"
#include "sim/simulated_robot.hpp"
#include "sim/softhand.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_files.hpp"
#include "task/contact_task.hpp"
#include "task/phase_plan.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {
namespace {

/// The open SoftHand's segment ends in E, the hand points `hfpc run` gives the approach's path check.
std::vector<task::HandPoint> softhand_points_ee() {
  const sim::SoftHandModel hand = sim::SoftHandModel::from_file(hfpc::test::softhand_path());
  const std::vector<Pose> segments =
      hand.segment_poses_ee(std::vector<double>(static_cast<std::size_t>(hand.num_joints()), 0.0));
  std::vector<task::HandPoint> points;
  for (int i = 0; i < hand.num_joints(); ++i) {
    const Pose& T = segments[static_cast<std::size_t>(i)];
    points.push_back({T.translation(), hand.radius_m});
    points.push_back({T * Vector3(hand.joint(i).length_m, 0.0, 0.0), hand.radius_m});
  }
  return points;
}

/// A whole drag through run_control_loop; ground_truth false records and logs as `hfpc run --robot` does (no
/// simulator handed to ScenarioCycle, no ground-truth columns), the remote loop's handler. On the Panda the
/// approach goes through its waypoint (task/approach_path.hpp): the descent is re-planned inside the loop.
void expect_heap_free_drag(bool ground_truth, bool panda = false) {
  const std::string file = std::string(HFPC_SOURCE_DIR) + "/scenarios/drag_ruler.yaml";
  std::vector<std::string> overrides;
  if (panda)
    overrides = {std::string("robot=") + HFPC_SOURCE_DIR + "/arms/panda.yaml", "task.steps[4].grasp.enabled=false"};
  const LoadedArm arm = load_scenario_arm(file, overrides);
  const model::RobotModel& model = arm.model;
  Scenario scenario = load_scenario(file, overrides, model);
  if (!panda) scenario.world.urdf_path = hfpc::test::lwr_urdf_path();
  scenario.task.approach_hand_points_ee = softhand_points_ee();
  ASSERT_GT(scenario.task.ft_filter_cutoff_Hz, 0.0) << "the scenario's software F/T filter is what this covers";
  ASSERT_GT(scenario.task.hybrid.observer_gain_per_s, 0.0);
  ASSERT_TRUE(scenario.task.hybrid.stiffness_scheduling);
  sim::SimulatedRobot simulated(scenario.world);
  simulated.reset(scenario.initial_q_rad);
  simulated.ft_bias();
  SimRobotAdapter robot(simulated);
  const sensing::PayloadParameters payload = tare_payload_offsets(
      robot, model, scenario.task.approach, scenario.arm.frames.sensor,
      sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor"))));
  task::ContactTask task;
  task.configure(model, scenario.task, payload);
  task::Supervisor supervisor;
  supervisor.configure(model, scenario.supervisor);
  const RobotMeasurement start = robot.measure();
  ASSERT_TRUE(task.start(start.time_s, start, robot.applied_command_Nm()).ok);
  EXPECT_EQ(task.approach_plan().via_waypoint, panda);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (ground_truth ? "hfpc_test_task_loop" : "hfpc_test_task_loop_remote");
  std::filesystem::create_directories(dir);
  RunLog log(dir / "log.csv", ground_truth);
  io::ProgressBar progress(scenario.max_duration_s, nullptr);
  const auto max_cycles = static_cast<std::size_t>(scenario.max_duration_s / scenario.world.control_period_s) + 16;
  ScenarioCycle cycle(model, task, supervisor, ground_truth ? &simulated : nullptr, &log, progress, max_cycles,
                      task::plan_phases(scenario.task));
  LoopLimits limits;
  limits.max_duration_s = scenario.max_duration_s;
  limits.grace_s = 10.0;
  LoopResult result;
  std::size_t allocations = 0;
  {
    const test::AllocationScope scope;
    result = run_control_loop(robot, cycle, limits);
    allocations = scope.count();
  }
  log.close();
  std::ifstream csv(dir / "log.csv");
  std::string header;
  std::getline(csv, header);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(header.find("force_true_N") != std::string::npos, ground_truth) << header;
  EXPECT_EQ(header.find(",link_clearance_m") != std::string::npos, ground_truth) << header;
  EXPECT_NE(header.find("sup_link_clearance_m"), std::string::npos) << header;
  if (!ground_truth) {
    EXPECT_TRUE(std::isnan(cycle.records().back().force_true_N));
  }

  bool dragged = false;
  for (const CycleRecord& r : cycle.records()) dragged = dragged || r.in_window;
  EXPECT_EQ(result.end, LoopEnd::finished);
  EXPECT_TRUE(task.finished());
  EXPECT_FALSE(task.safe_stopped()) << task.safe_stop_reason();
  EXPECT_FALSE(supervisor.faulted()) << supervisor.first_fault().reason;
  EXPECT_TRUE(dragged);
  EXPECT_GT(result.cycles, 3000u);
  EXPECT_EQ(allocations, 0u) << "heap allocations in " << result.cycles << " cycles";
}

TEST(TaskLoop, EveryCycleOfADragIsHeapFree) { expect_heap_free_drag(true); }

TEST(TaskLoop, EveryCycleWithoutGroundTruthIsHeapFree) { expect_heap_free_drag(false); }

TEST(TaskLoop, EveryCycleOfAPandaDragThroughTheApproachWaypointIsHeapFree) { expect_heap_free_drag(true, true); }

TEST(TaskLoop, TheTareLoopIsHeapFree) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  Scenario scenario = load_scenario(std::string(HFPC_SOURCE_DIR) + "/scenarios/press_button.yaml", {}, model);
  scenario.world.urdf_path = hfpc::test::lwr_urdf_path();
  sim::SimulatedRobot simulated(scenario.world);
  simulated.reset(scenario.initial_q_rad);
  simulated.ft_bias();
  SimRobotAdapter robot(simulated);
  const sensing::PayloadParameters urdf_payload =
      sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")));
  const double t0 = robot.measure().time_s;
  const test::AllocationScope scope;  // the tare's setup and its RobotData allocate; its cycles must not
  const sensing::PayloadParameters tared =
      tare_payload_offsets(robot, model, scenario.task.approach, scenario.arm.frames.sensor, urdf_payload);
  const std::size_t allocations = scope.count();
  EXPECT_NEAR(robot.measure().time_s - t0, kTareSamples * scenario.world.control_period_s, 1e-3);
  EXPECT_TRUE(tared.force_offset_N.allFinite());
  // A few at configuration (controller workspaces, the model's data), none per cycle: far fewer than the cycles.
  EXPECT_LT(allocations, static_cast<std::size_t>(kTareSamples / 2));
}

}  // namespace
}  // namespace hfpc::app
