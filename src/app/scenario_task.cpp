// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_task.hpp"

#include <array>

#include "app/scenario_keys.hpp"

namespace hfpc::app {
namespace {

using Section = DeclaredReader;
using task::StepKind;
using task::TaskStep;

constexpr std::array<StepKind, 8> kStepKinds = {StepKind::move,    StepKind::contact, StepKind::press, StepKind::drag,
                                                StepKind::release, StepKind::retreat, StepKind::hand,  StepKind::grasp};

// The grasp's parameters, from task.grasp (drag) or a grasp step (the keys' setters: scenario_params_task.cpp);
// false when it is switched off.
bool read_grasp(const Section& grasp, task::GraspConfig& g) {
  read_grasp_keys(grasp.reader(), g);
  return g.enabled;
}

// The values of one step of kind s.kind, from its section p (a sequence's step or a shorthand's section): every key
// declared under that section, by its setter (scenario_params_task.cpp, scenario_params_steps.cpp).
void read_step_values(const Section& p, TaskStep& s) { read_step_keys(p.reader(), s); }

void read_sequence(const Section& t, task::ContactTaskConfig& task, std::vector<std::string>& keys) {
  for (const io::ConfigReader& element : t.list("steps")) {
    const StepKind* kind = nullptr;
    int kinds = 0;
    for (const StepKind& k : kStepKinds)
      if (element.has(task::to_string(k))) {
        kind = &k;
        ++kinds;
      }
    if (kinds != 1)
      element.fail("a step is a map of one key: move, contact, press, drag, release, retreat, hand or grasp");
    TaskStep s;
    s.kind = *kind;
    const Section p = Section(element, detail::kSequence).section(task::to_string(s.kind), detail::kSequence);
    read_step_values(p, s);
    // A grasp switched off (task.steps[i].grasp.enabled: false) is left out: the drag alone.
    if (s.kind == StepKind::grasp && !read_grasp(p, task.grasp)) continue;
    task.steps.push_back(s);
    keys.push_back(p.reader().path());
  }
}

// The press and drag shorthands: the approach to the pre-contact pose, the contact, the set points or the drag,
// the release, the grasp (a drag's, when enabled) and the retreat.
void read_shorthand(const Section& t, const ShorthandApproach& shorthand, bool press, task::ContactTaskConfig& task,
                    std::vector<std::string>& keys) {
  const auto add = [&](StepKind kind, const Section& p, const std::string& key) {
    TaskStep s;
    s.kind = kind;
    read_step_values(p, s);
    task.steps.push_back(s);
    keys.push_back(key);
    return &task.steps.back();
  };
  const Vector3& contact_point = shorthand.contact_point_ws_m;
  TaskStep approach;
  approach.position_ws_m = Vector3(contact_point.x(), contact_point.y(), contact_point.z() + shorthand.hover_height_m);
  approach.heading_rad = shorthand.hand_heading_rad;
  approach.duration_s = shorthand.duration_s;
  approach.settle_s = shorthand.settle_s;
  task.steps.push_back(approach);
  keys.emplace_back("task.contact_point_ws_m");
  add(StepKind::contact, t.section("contact"), "task.contact")->surface_z_ws_m = contact_point.z();
  if (press) {
    const std::vector<io::ConfigReader> setpoints = t.list("setpoints");
    for (std::size_t i = 0; i < setpoints.size(); ++i)
      add(StepKind::press, Section(setpoints[i], detail::kPress), "task.setpoints[" + std::to_string(i) + "]");
  } else {
    const Section drag = t.section("drag", detail::kDrag);
    add(StepKind::drag, drag, "task.drag");
  }
  add(StepKind::release, t.section("release"), "task.release");
  if (!press && read_grasp(t.section("grasp", detail::kDrag), task.grasp)) {
    task.steps.push_back(TaskStep{.kind = StepKind::grasp});
    keys.emplace_back("task.grasp");
  }
  add(StepKind::retreat, t.section("retreat"), "task.retreat");
}

}  // namespace

void read_task(const Section& t, Scenario& s) {
  s.task.steps.clear();
  s.task_step_keys.clear();
  s.task.grasp.enabled = false;
  if (s.task_kind == "sequence")
    read_sequence(t, s.task, s.task_step_keys);
  else
    read_shorthand(t, s.shorthand_approach, s.task_kind == "press", s.task, s.task_step_keys);
}

}  // namespace hfpc::app
