// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_keys.hpp"

#include <string>

#include "app/scenario_params.hpp"

namespace hfpc::app {
namespace {

using T = io::ParamType;

// Whether a key of a variant applies: of the object variants to the object type read so far, of the task
// variants to the task kind read so far.
bool applies(const io::ParamSpec& spec, const Scenario& s) {
  if (spec.when.empty()) return true;
  if (spec.when == detail::kObject) return s.world.object != sim::ObjectKind::none;
  if (spec.when == detail::kShorthand) return s.task_kind == "press" || s.task_kind == "drag";
  if (spec.when == "task.kind: " + s.task_kind) return true;
  return spec.when == "world.object.type: " + std::string(sim::to_string(s.world.object));
}

// The value of key `name` of section r, as spec's type reads it.
KeyValue read_value(const io::ConfigReader& r, std::string_view name, const io::ParamSpec& spec) {
  KeyValue v;
  switch (spec.type) {
    case T::number:
      if (spec.optional) {
        const auto value = r.find(name);
        v.present = value.has_value();
        if (v.present) v.number = value->as_number(spec);
      } else {
        v.number = r.at(name).as_number(spec);
      }
      break;
    case T::integer:
      v.number = r.at(name).as_integer(spec);
      break;
    case T::vector:
    case T::joint_vector:
      v.numbers = r.at(name).as_numbers(spec);
      break;
    case T::integer_list:
      for (const io::ConfigReader& element :
           r.at(name).as_list(static_cast<std::size_t>(spec.min_size), static_cast<std::size_t>(spec.size)))
        v.numbers.push_back(element.as_integer(spec));
      break;
    case T::boolean:
      v.flag = r.get_bool(name);
      break;
    case T::string:
      v.text = r.get_string(name);
      break;
    case T::choice:
      v.text = r.at(name).as_choice(spec);
      break;
    case T::list:
      break;
  }
  return v;
}

// Reads the key down the sections of its dotted path.
void read_key(const io::ConfigReader& section, std::string_view rest, const ScenarioKey& key, Scenario& s) {
  const std::size_t dot = rest.find('.');
  if (dot == std::string_view::npos) {
    key.set(s, read_value(section, rest, key.spec));
    return;
  }
  read_key(section.section(rest.substr(0, dot)), rest.substr(dot + 1), key, s);
}

// Reads every key of one section that has a setter of kind `member` into target.
template <class Setter, class Target>
void read_section_keys(const io::ConfigReader& section, Setter ScenarioKey::*member, Target& target) {
  const std::string prefix = declared_path(section.path()) + ".";
  for (const ScenarioKey& key : scenario_keys()) {
    const std::string_view path = key.spec.path;
    if (key.*member == nullptr || path.substr(0, prefix.size()) != prefix) continue;
    const std::string_view name = path.substr(prefix.size());
    if (name.find('.') == std::string_view::npos) (key.*member)(target, read_value(section, name, key.spec));
  }
}

}  // namespace

void read_step_keys(const io::ConfigReader& section, task::TaskStep& step) {
  read_section_keys(section, &ScenarioKey::step, step);
}

void read_grasp_keys(const io::ConfigReader& section, task::GraspConfig& grasp) {
  read_section_keys(section, &ScenarioKey::grasp, grasp);
}

sim::TablePose& object_pose(sim::WorldConfig& world) {
  switch (world.object) {
    case sim::ObjectKind::button:
      return world.button.pose;
    case sim::ObjectKind::banana:
      return world.banana.pose;
    case sim::ObjectKind::ruler:
    case sim::ObjectKind::none:
      break;
  }
  return world.ruler.pose;
}

void read_declared_keys(const io::ConfigReader& root, Scenario& s) {
  for (const ScenarioKey& key : scenario_keys())
    if (key.set != nullptr && applies(key.spec, s)) read_key(root, key.spec.path, key, s);
}

}  // namespace hfpc::app
