// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scenario keys with where each value goes: a declaration (scenario_params_*.cpp) carries the setter that puts
// its value into the Scenario, so a key is declared and read in one place; read_declared_keys() walks them.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/scenario.hpp"
#include "io/config.hpp"

namespace hfpc::app {

/// One key's value as its declared type reads it.
struct KeyValue {
  double number = 0.0;          ///< number, integer
  std::vector<double> numbers;  ///< vector, joint_vector, integer_list
  std::string text;             ///< string, choice
  bool flag = false;            ///< boolean
  bool present = true;          ///< an optional key: false when it is absent
};

using ScenarioSetter = void (*)(Scenario&, const KeyValue&);
using StepSetter = void (*)(task::TaskStep&, const KeyValue&);
using GraspSetter = void (*)(task::GraspConfig&, const KeyValue&);

/// A declaration and its setter: into the Scenario, into the task step its section is (task.contact,
/// task.steps[i].move, ...), or into a grasp (task.grasp, task.steps[i].grasp). None: a list (task.steps,
/// task.setpoints), whose elements read_task() (scenario_task.cpp) reads by their own declarations' setters.
struct ScenarioKey {
  io::ParamSpec spec;
  ScenarioSetter set = nullptr;
  StepSetter step = nullptr;
  GraspSetter grasp = nullptr;
};

inline void assign(double& field, const KeyValue& v) { field = v.number; }
inline void assign(int& field, const KeyValue& v) { field = static_cast<int>(v.number); }
inline void assign(bool& field, const KeyValue& v) { field = v.flag; }
inline void assign(std::string& field, const KeyValue& v) { field = v.text; }
inline void assign(std::optional<double>& field, const KeyValue& v) {
  field = v.present ? std::optional<double>(v.number) : std::nullopt;
}
template <int N>
void assign(Eigen::Matrix<double, N, 1>& field, const KeyValue& v) {
  for (int i = 0; i < N; ++i) field[i] = v.numbers[static_cast<std::size_t>(i)];
}

/// The pose of the object world.object names (button, banana or ruler), for the keys world.object.x_ws_m, ...
sim::TablePose& object_pose(sim::WorldConfig& world);

/// The setter of a key whose value is one field of the Scenario, e.g. HFPC_TO(world.plant.stiction_factor).
#define HFPC_TO(member) [](Scenario& s, const KeyValue& v) { assign(s.member, v); }
/// The setter of a key whose value is one field of a task step, or of a grasp.
#define HFPC_STEP(member) [](task::TaskStep& t, const KeyValue& v) { assign(t.member, v); }
#define HFPC_GRASP(member) [](task::GraspConfig& g, const KeyValue& v) { assign(g.member, v); }

/// Every declaration with its setter, in file order (scenario_params() is their specs).
const std::vector<ScenarioKey>& scenario_keys();

/// Reads every declared key that has a setter, in file order, into s: the bounds, units and messages are the
/// declaration's. A key of one object type is read when world.object.type (read before it) names that type, a key
/// of one task kind when task.kind (read before it) names that kind.
void read_declared_keys(const io::ConfigReader& root, Scenario& s);
/// Reads the keys of one step's section (section.path() "task.contact", "task.steps[2].move", ...) into step.
void read_step_keys(const io::ConfigReader& section, task::TaskStep& step);
/// Reads the keys of a grasp's section ("task.grasp", "task.steps[3].grasp") into grasp.
void read_grasp_keys(const io::ConfigReader& section, task::GraspConfig& grasp);

}  // namespace hfpc::app
