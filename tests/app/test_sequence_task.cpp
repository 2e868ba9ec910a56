// SPDX-License-Identifier: Apache-2.0
// Issue 15 item 7: the shipped scenarios written as sequences (task.kind: sequence) are the press and drag tasks
// they replace. Each scenario's task section in the old shorthand (tests/app/data/shorthand/, as shipped before)
// is put in place of its steps; both load to the same step list, and ContactTask driven by the simulator commands
// the same torques cycle by cycle from the approach into the task (the shorthand expands to steps, so this is the
// YAML's equivalence; the machine's against the one before it is in docs/tasks.md: bit-identical summary.json).
// Also: the step reader's errors name the file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/control_loop.hpp"
#include "app/scenario.hpp"
#include "app/sim_robot_adapter.hpp"
#include "app/tare.hpp"
#include "io/config.hpp"
#include "sensing/payload.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "support/sim_loop.hpp"
#include "support/text_file.hpp"
#include "task/contact_task.hpp"

namespace hfpc::app {
namespace {

namespace fs = std::filesystem;

/// The shipped scenario with its task section replaced by `task_yaml`, written to a temporary file.
fs::path with_task(const std::string& name, const std::string& task_yaml, const std::string& tag) {
  std::string text = hfpc::test::read_text_file(std::string(HFPC_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  const std::size_t begin = text.find("\ntask:\n") + 1;
  const std::size_t end = text.find("\ncontroller:\n") + 1;
  text.replace(begin, end - begin, task_yaml);
  // The task sections written before task.contact_detect_s (the shorthands as shipped then) get its default, as the
  // section's last key (the steps' line numbers stay).
  if (task_yaml.find("contact_detect_s") == std::string::npos)
    text.insert(begin + task_yaml.size(), "  contact_detect_s: 0.015\n");
  const fs::path file = fs::temp_directory_path() / ("hfpc_test_sequence_" + tag + "_" + name + ".yaml");
  std::ofstream(file) << text;
  return file;
}

Scenario load(const fs::path& file, const model::RobotModel& model, std::vector<std::string> overrides = {}) {
  Scenario s = load_scenario(file, overrides, model);
  s.world.urdf_path = hfpc::test::lwr_urdf_path();
  return s;
}

Scenario shorthand(const std::string& name, const model::RobotModel& model) {
  const std::string task =
      hfpc::test::read_text_file(std::string(HFPC_SOURCE_DIR) + "/tests/app/data/shorthand/" + name + ".task.yaml");
  return load(with_task(name, task.substr(task.find("\ntask:\n") + 1), "shorthand"), model);
}

void expect_same_steps(const task::ContactTaskConfig& a, const task::ContactTaskConfig& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    const task::TaskStep& x = a.steps[i];
    const task::TaskStep& y = b.steps[i];
    EXPECT_EQ(x.kind, y.kind) << i;
    EXPECT_EQ((x.position_ws_m - y.position_ws_m).norm(), 0.0) << i;
    for (const auto field :
         {&task::TaskStep::heading_rad, &task::TaskStep::duration_s, &task::TaskStep::settle_s,
          &task::TaskStep::force_N, &task::TaskStep::ramp_s, &task::TaskStep::hold_s, &task::TaskStep::detect_N,
          &task::TaskStep::timeout_s, &task::TaskStep::integral_limit_m_s2, &task::TaskStep::surface_z_ws_m,
          &task::TaskStep::height_m, &task::TaskStep::closure})
      EXPECT_EQ(x.*field, y.*field) << "step " << i;
    EXPECT_EQ((x.displacement_ws_m - y.displacement_ws_m).norm(), 0.0) << i;
  }
  ASSERT_EQ(a.grasp.enabled, b.grasp.enabled);
  if (!a.grasp.enabled) return;
  EXPECT_EQ((a.grasp.palm_point_ws_m - b.grasp.palm_point_ws_m).norm(), 0.0);
  for (const auto field :
       {&task::GraspConfig::heading_rad, &task::GraspConfig::clearance_m, &task::GraspConfig::liftoff_duration_s,
        &task::GraspConfig::move_duration_s, &task::GraspConfig::descend_duration_s,
        &task::GraspConfig::descend_force_limit_N, &task::GraspConfig::closure, &task::GraspConfig::close_s,
        &task::GraspConfig::lift_height_m, &task::GraspConfig::lift_duration_s, &task::GraspConfig::hold_s,
        &task::GraspConfig::place_speed_m_s, &task::GraspConfig::open_s})
    EXPECT_EQ(a.grasp.*field, b.grasp.*field);
}

/// ContactTask on the simulator through app::run_control_loop, as `hfpc run` drives it, for at most max_cycles
/// cycles or until the task finishes: after_command(command, robot) sees each cycle once its command is sent.
template <class AfterCommand>
void run_task(sim::SimulatedRobot& robot, task::ContactTask& task, int max_cycles, AfterCommand after_command) {
  int cycles = 0;
  auto finished = [&] { return task.finished() || cycles >= max_cycles; };
  auto command = [&](const CycleContext& cycle) -> std::optional<RobotCommand> {
    return task.update(cycle.measurement.time_s, cycle.dt_s, cycle.measurement);
  };
  auto record = [&](const CycleContext&, const RobotCommand& sent) {
    after_command(sent, robot);
    ++cycles;
  };
  test::run_sim_loop(robot, finished, command, record);
}

/// The torques one scenario's task commands (as the robot applies them) for `cycles` cycles on its own simulator,
/// and whether it reached the task phase.
struct TorqueTrace {
  std::vector<JointVector> applied_Nm;
  bool reached_task = false;
};

TorqueTrace run_scenario_task(const model::RobotModel& model, const Scenario& s, int cycles) {
  sim::SimulatedRobot robot(s.world);
  task::ContactTask task;
  task.configure(model, s.task,
                 sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor"))));
  robot.reset(s.initial_q_rad);
  robot.ft_bias();
  const RobotMeasurement m = robot.measure();
  EXPECT_TRUE(task.start(m.time_s, m, robot.applied_command_Nm()).ok);
  TorqueTrace trace;
  trace.applied_Nm.reserve(static_cast<std::size_t>(cycles));
  run_task(robot, task, cycles, [&](const RobotCommand&, const sim::SimulatedRobot& r) {
    trace.applied_Nm.push_back(r.applied_command_Nm());
  });
  trace.reached_task = task.phase() == task::Phase::task;
  return trace;
}

/// Both scenarios, each on its own simulator with the same seed, for `cycles` control cycles: the largest
/// difference of the commanded torques, and whether both reached the task phase.
struct Lockstep {
  double max_torque_difference_Nm = 0.0;
  bool reached_task = false;
};

Lockstep run_both(const model::RobotModel& model, const Scenario& a, const Scenario& b, int cycles) {
  const TorqueTrace trace_a = run_scenario_task(model, a, cycles);
  const TorqueTrace trace_b = run_scenario_task(model, b, cycles);
  Lockstep result;
  EXPECT_EQ(trace_a.applied_Nm.size(), static_cast<std::size_t>(cycles));
  EXPECT_EQ(trace_b.applied_Nm.size(), static_cast<std::size_t>(cycles));
  for (std::size_t k = 0; k < std::min(trace_a.applied_Nm.size(), trace_b.applied_Nm.size()); ++k)
    result.max_torque_difference_Nm = std::max(result.max_torque_difference_Nm,
                                               (trace_a.applied_Nm[k] - trace_b.applied_Nm[k]).cwiseAbs().maxCoeff());
  result.reached_task = trace_a.reached_task && trace_b.reached_task;
  return result;
}

class SequenceTask : public testing::TestWithParam<const char*> {};

TEST_P(SequenceTask, TheShippedSequenceIsTheShorthandItReplaces) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  const std::string name = GetParam();
  const Scenario sequence = load(std::string(HFPC_SOURCE_DIR) + "/scenarios/" + name + ".yaml", model);
  const Scenario old = shorthand(name, model);
  expect_same_steps(sequence.task, old.task);
  EXPECT_EQ(sequence.task_step_keys.front(), "task.steps[0].move");
  EXPECT_EQ(old.task_step_keys.front(), "task.contact_point_ws_m");
  // 2200 cycles (6.6 s): the approach (3.5 s), the contact and into the task; the drags' first second of pressing.
  const Lockstep run = run_both(model, sequence, old, 2200);
  EXPECT_TRUE(run.reached_task);
  EXPECT_LE(run.max_torque_difference_Nm, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SequenceTask, testing::Values("press_button", "drag_banana", "drag_ruler"));

std::string load_error(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  try {
    load_scenario(file, overrides, model);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// The shorthands' approach keys are read by their declarations: their bound and unit, at their line or --set.
TEST(SequenceSteps, TheShorthandsApproachKeysAreCheckedLikeEveryKey) {
  const std::string task =
      hfpc::test::read_text_file(std::string(HFPC_SOURCE_DIR) + "/tests/app/data/shorthand/press_button.task.yaml");
  const fs::path file = with_task("press_button", task.substr(task.find("\ntask:\n") + 1), "approach");
  EXPECT_EQ(load_error(file), "no error");
  const std::string hover = load_error(file, {"task.hover_height_m=0.5"});
  EXPECT_NE(hover.find("--set task.hover_height_m: 0.5 is out of range: allowed [0.005, 0.3] m"), std::string::npos)
      << hover;
  const std::string settle = load_error(file, {"task.approach_settle_s=-1"});
  EXPECT_NE(settle.find("--set task.approach_settle_s: -1 is out of range: allowed [0, 10] s"), std::string::npos)
      << settle;
  std::string text = hfpc::test::read_text_file(file.string());
  const std::string point = "contact_point_ws_m: [0.0, 0.0, 0.055]";
  const std::size_t at = text.find(point);
  ASSERT_NE(at, std::string::npos);
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  text.replace(at, point.size(), "contact_point_ws_m: [0.0, 0.0, 1.5]");
  const fs::path bad = fs::temp_directory_path() / "hfpc_test_sequence_approach_bad.yaml";
  std::ofstream(bad) << text;
  const std::string element = load_error(bad);
  EXPECT_NE(element.find("hfpc_test_sequence_approach_bad.yaml:" + std::to_string(line) + ": task.contact_point_ws_m"),
            std::string::npos)
      << element;
  EXPECT_NE(element.find("allowed [-1, 1] m"), std::string::npos) << element;
}

const std::string kWipe = std::string(HFPC_SOURCE_DIR) + "/scenarios/wipe_square.yaml";

/// "FILE.yaml:LINE: " of step `index` in a file of wipe_with_steps (one line per step after "steps:").
std::string step_line(std::size_t index) {
  const std::string text = hfpc::test::read_text_file(kWipe);
  const auto task_line =
      std::count(text.begin(), text.begin() + static_cast<long>(text.find("\ntask:\n") + 1), '\n') + 1;
  return "wipe_square.yaml:" + std::to_string(task_line + 3 + static_cast<long>(index)) + ": ";
}

std::string wipe_with_steps(const std::string& steps, const std::string& tag) {
  return with_task("wipe_square", "task:\n  kind: sequence\n  steps:\n" + steps + "\n", tag).string();
}

const std::string kMove =
    "    - move: {position_ws_m: [0.05, -0.05, 0.03], heading_rad: 2.1416, duration_s: 3.0, "
    "settle_s: 0.5}\n";
const std::string kContact =
    "    - contact: {force_N: 1.0, ramp_s: 0.3, detect_N: 0.5, timeout_s: 5.0, "
    "integral_limit_m_s2: 0.8, settle_s: 1.0, surface_z_ws_m: 0.0}\n";
const std::string kRetreat = "    - retreat: {height_m: 0.08, duration_s: 1.5}\n";

TEST(SequenceSteps, EachStepIsCheckedLikeEveryKey) {
  EXPECT_EQ(load_error(kWipe), "no error");
  // A value out of its declared bounds, at its line and key.
  const std::string force = load_error(kWipe, {"task.steps[3].drag.force_N=25"});
  EXPECT_NE(force.find("--set task.steps[3].drag.force_N: 25 is out of range: allowed [0.1, 20] N"), std::string::npos)
      << force;
  // A key of another kind of step, or an unknown one, is rejected.
  const std::string foreign = load_error(wipe_with_steps(kMove + kContact +
                                                             "    - press: {force_N: 2.0, ramp_s: 1.0, hold_s: "
                                                             "1.0, displacement_ws_m: [0.1, 0.0]}\n" +
                                                             kRetreat,
                                                         "foreign"));
  EXPECT_NE(foreign.find("unknown key 'task.steps[2].press.displacement_ws_m'"), std::string::npos) << foreign;
  const std::string kind = load_error(wipe_with_steps(kMove + "    - wiggle: {duration_s: 1.0}\n" + kRetreat, "kind"));
  EXPECT_NE(kind.find(step_line(1) + "task.steps[1]: a step is a map of one key: move, contact"), std::string::npos)
      << kind;
  // The order: a press needs contact, the last step is a retreat, a hand needs the fingers.
  const std::string order = load_error(
      wipe_with_steps(kMove + "    - press: {force_N: 2.0, ramp_s: 1.0, hold_s: 1.0}\n" + kRetreat, "order"));
  EXPECT_NE(order.find(step_line(1) + "task.steps[1].press: a press step must follow a contact step"),
            std::string::npos)
      << order;
  const std::string last = load_error(wipe_with_steps(kMove + kContact, "last"));
  EXPECT_NE(last.find("task.steps[1].contact: the last step must be a retreat"), std::string::npos) << last;
  const std::string hand =
      load_error(wipe_with_steps(kMove + kContact + "    - hand: {closure: 1.0, duration_s: 1.0}\n" + kRetreat, "hand"),
                 {"world.hand.model=block"});
  EXPECT_NE(hand.find("task.steps[2].hand.closure: a hand step needs the hand's fingers"), std::string::npos) << hand;
  // A drag that would leave the table, from where the steps before it put the palm.
  const std::string off = load_error(kWipe, {"task.steps[2].drag.displacement_ws_m=[-0.32,0.0]"});
  EXPECT_NE(off.find("task.steps[2].drag.displacement_ws_m: the drag ends off the table"), std::string::npos) << off;
}

// A sequence beyond the shorthands: after a release, a Cartesian move up, the hand closed and opened again off the
// table, a move to another spot and a second contact there with a press; run by ContactTask on the simulator (the
// URDF payload, tared).
TEST(SequenceSteps, HandStepsAndASecondContactAfterCartesianMoves) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(hfpc::test::lwr_urdf_path());
  const auto move = [](const std::string& xyz) {
    return "    - move: {position_ws_m: [" + xyz + "], heading_rad: 2.1416, duration_s: 2.0, settle_s: 0.2}\n";
  };
  const std::string release = "    - release: {force_N: 0.3, ramp_s: 0.3}\n";
  const std::string steps = kMove + kContact + release + move("0.03, -0.03, 0.06") +
                            "    - hand: {closure: 0.5, duration_s: 1.5}\n" +
                            "    - hand: {closure: 0.0, duration_s: 1.5}\n" + move("0.02, -0.02, 0.03") + kContact +
                            "    - press: {force_N: 2.0, ramp_s: 0.5, hold_s: 1.0}\n" + release + kRetreat;
  const Scenario s = load(wipe_with_steps(steps, "hand_move"), model);
  ASSERT_EQ(s.task.steps.size(), 11u);
  sim::SimulatedRobot robot(s.world);
  robot.reset(s.initial_q_rad);
  robot.ft_bias();
  SimRobotAdapter adapter(robot);
  task::ContactTask task;
  task.configure(model, s.task,
                 tare_payload_offsets(
                     adapter, model, s.task.approach, s.arm.frames.sensor,
                     sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id("ft_sensor")))));
  const RobotMeasurement m = robot.measure();
  ASSERT_TRUE(task.start(m.time_s, m, robot.applied_command_Nm()).ok);
  double closure_max = 0.0;
  double closure_at_end = -1.0;
  // The palm where each later move ended (at the start of the step after it).
  std::array<double, 2> move_error_m = {-1.0, -1.0};
  run_task(robot, task, 12000, [&](const RobotCommand& command, const sim::SimulatedRobot&) {
    if (task.phase() == task::Phase::hand) closure_max = std::max(closure_max, command.hand_closure);
    for (const std::size_t after : {4u, 7u}) {
      double& error = move_error_m[after == 4u ? 0 : 1];
      if (task.step_index() == after && error < 0.0)
        error = (task.status().x_ws.head<3>() - s.task.steps[after - 1].position_ws_m).norm();
    }
    closure_at_end = command.hand_closure;
  });
  EXPECT_TRUE(task.finished());
  EXPECT_FALSE(task.safe_stopped()) << task.safe_stop_reason();
  std::string phases;
  for (const task::PhaseEvent& e : task.events()) phases += std::string(task::to_string(e.to)) + " ";
  EXPECT_EQ(phases, "contact release move hand move contact task release retreat done ");
  EXPECT_DOUBLE_EQ(closure_max, 0.5);
  EXPECT_DOUBLE_EQ(closure_at_end, 0.0);  // the second hand step's, held to the end
  // Every DoF position-controlled (K = 450 1/s^2) with the tared URDF payload: the palm within 5 mm of each move's
  // goal as the next step begins (3.8 and 1.6 mm measured).
  for (const double error : move_error_m) {
    EXPECT_GE(error, 0.0);
    EXPECT_LT(error, 0.005) << "move errors " << move_error_m[0] << ", " << move_error_m[1] << " m";
  }
  ASSERT_EQ(task.segments().size(), 1u);
  EXPECT_DOUBLE_EQ(task.segments().front().setpoint_N, 2.0);
  EXPECT_NEAR(task.segments().front().t1_s - task.segments().front().t0_s, 0.5, 0.01);
}

}  // namespace
}  // namespace hfpc::app
