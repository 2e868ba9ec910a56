// SPDX-License-Identifier: Apache-2.0
// hfpc as a library: load the robot model, run the hybrid force/position controller (report section 5, eq. 8)
// against the MuJoCo simulator on press_button, and print the force error of every set point. Built against an
// installed hfpc with find_package(hfpc) (examples/CMakeLists.txt); HFPC_EXAMPLE_DATA_DIR is hfpc_DATA_DIR.
#include <cstdio>
#include <string>
#include <vector>

#include "app/arm_file.hpp"
#include "app/scenario.hpp"
#include "app/sim_robot_adapter.hpp"
#include "app/tare.hpp"
#include "model/robot_model.hpp"
#include "sim/simulated_robot.hpp"
#include "task/contact_task.hpp"

int main() {
  using namespace hfpc;
  const std::string data = HFPC_EXAMPLE_DATA_DIR;
  // The shipped experiment on the perfect twin with the LWR4+'s arm file, the F/T payload taken from the model and
  // tared. A program that builds its own arm fills a model::ArmDescription (model/arm_description.hpp) instead.
  const std::string scenario_file = data + "/scenarios/press_button.yaml";
  const std::vector<std::string> overrides = {"robot=" + data + "/arms/lwr4plus.yaml", "world.plant.profile=ideal"};
  const app::LoadedArm arm = app::load_scenario_arm(scenario_file, overrides);
  const model::RobotModel& model = arm.model;
  app::Scenario scenario = app::load_scenario(scenario_file, overrides, model);
  sim::SimulatedRobot simulated(scenario.world);
  simulated.reset(scenario.initial_q_rad);
  simulated.ft_bias();
  app::SimRobotAdapter robot(simulated);
  const sensing::PayloadParameters payload = app::tare_payload_offsets(
      robot, model, scenario.task.approach, arm.arm.frames.sensor,
      sensing::PayloadParameters::from_inertia(model.inertia_past_frame(model.frame_id(arm.arm.frames.sensor))));
  task::ContactTask task;
  task.configure(model, scenario.task, payload);
  const RobotMeasurement start = robot.measure();
  if (!task.start(start.time_s, start, robot.applied_command_Nm()).ok) return 1;
  // The control loop: measure, update, command, step, until the task has retreated.
  const double dt_s = scenario.world.control_period_s;
  double worst_error_N = 0.0;
  while (!task.finished() && robot.measure().time_s - start.time_s < scenario.max_duration_s) {
    const RobotMeasurement m = robot.measure();
    robot.command(task.update(m.time_s, dt_s, m));
    robot.step_cycle();
    const task::TaskStatus& status = task.status();
    if (status.in_window) {
      const double error_N = status.pressing_force_ref_N - status.pressing_force_N;
      worst_error_N = error_N * error_N > worst_error_N * worst_error_N ? error_N : worst_error_N;
    }
  }
  for (const task::ForceSegment& s : task.segments())
    std::printf("set point %.2f N held from %.2f to %.2f s\n", s.setpoint_N, s.t0_s - start.time_s,
                s.t1_s - start.time_s);
  std::printf("largest force error in the windows: %.3f N (set point - measured)\n", worst_error_N);
  return task.phase() == task::Phase::done && !task.safe_stopped() ? 0 : 1;
}
