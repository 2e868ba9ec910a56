// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_task.hpp"

#include <array>

namespace hfpc::app {
namespace {

using Section = DeclaredReader;
using task::StepKind;
using task::TaskStep;

template <int N>
Eigen::Matrix<double, N, 1> vec(const Section& r, std::string_view key) {
  const std::vector<double> values = r.numbers(key);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = values[static_cast<std::size_t>(i)];
  return v;
}

constexpr std::array<StepKind, 8> kStepKinds = {StepKind::move,    StepKind::contact, StepKind::press, StepKind::drag,
                                                StepKind::release, StepKind::retreat, StepKind::hand,  StepKind::grasp};

// The grasp's parameters, from task.grasp (drag) or a grasp step; false when it is switched off.
bool read_grasp(const Section& grasp, task::GraspConfig& g) {
  g.enabled = grasp.boolean("enabled");
  g.palm_point_ws_m = vec<3>(grasp, "palm_point_ws_m");
  g.heading_rad = grasp.number("heading_rad");
  g.clearance_m = grasp.number("clearance_m");
  g.liftoff_duration_s = grasp.number("liftoff_duration_s");
  g.move_duration_s = grasp.number("move_duration_s");
  g.descend_duration_s = grasp.number("descend_duration_s");
  g.closure = grasp.number("closure");
  g.close_s = grasp.number("close_s");
  g.lift_height_m = grasp.number("lift_height_m");
  g.lift_duration_s = grasp.number("lift_duration_s");
  g.hold_s = grasp.number("hold_s");
  g.place_speed_m_s = grasp.number("place_speed_m_s");
  g.open_s = grasp.number("open_s");
  return g.enabled;
}

// The values of one step of kind s.kind, from its section p (a sequence's step or a shorthand's section).
void read_step_values(const Section& p, TaskStep& s) {
  switch (s.kind) {
    case StepKind::move:
      s.position_ws_m = vec<3>(p, "position_ws_m");
      s.heading_rad = p.number("heading_rad");
      s.duration_s = p.number("duration_s");
      s.settle_s = p.number("settle_s");
      break;
    case StepKind::contact:
      s.force_N = p.number("force_N");
      s.ramp_s = p.number("ramp_s");
      s.detect_N = p.number("detect_N");
      s.timeout_s = p.number("timeout_s");
      s.integral_limit_m_s2 = p.number("integral_limit_m_s2");
      s.settle_s = p.number("settle_s");
      break;
    case StepKind::press:
      s.force_N = p.number("force_N");
      s.ramp_s = p.number("ramp_s");
      s.hold_s = p.number("hold_s");
      break;
    case StepKind::drag:
      s.force_N = p.number("force_N");
      s.settle_s = p.number("settle_s");
      s.displacement_ws_m = vec<2>(p, "displacement_ws_m");
      s.duration_s = p.number("duration_s");
      s.hold_s = p.number("hold_s");
      break;
    case StepKind::release:
      s.force_N = p.number("force_N");
      s.ramp_s = p.number("ramp_s");
      break;
    case StepKind::retreat:
      s.height_m = p.number("height_m");
      s.duration_s = p.number("duration_s");
      break;
    case StepKind::hand:
      s.closure = p.number("closure");
      s.duration_s = p.number("duration_s");
      break;
    case StepKind::grasp:
      break;
  }
}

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
    if (s.kind == StepKind::contact) s.surface_z_ws_m = p.number("surface_z_ws_m");
    if (s.kind == StepKind::drag) s.ramp_s = p.number("ramp_s");
    read_step_values(p, s);
    // A grasp switched off (task.steps[i].grasp.enabled: false) is left out: the drag alone.
    if (s.kind == StepKind::grasp && !read_grasp(p, task.grasp)) continue;
    task.steps.push_back(s);
    keys.push_back(p.reader().path());
  }
}

// The press and drag shorthands: the approach to the pre-contact pose, the contact, the set points or the drag,
// the release, the grasp (a drag's, when enabled) and the retreat.
void read_shorthand(const Section& t, bool press, task::ContactTaskConfig& task, std::vector<std::string>& keys) {
  const auto add = [&](StepKind kind, const Section& p, const std::string& key) {
    TaskStep s;
    s.kind = kind;
    read_step_values(p, s);
    task.steps.push_back(s);
    keys.push_back(key);
    return &task.steps.back();
  };
  const Vector3 contact_point = vec<3>(t, "contact_point_ws_m");
  TaskStep approach;
  approach.position_ws_m =
      Vector3(contact_point.x(), contact_point.y(), contact_point.z() + t.number("hover_height_m"));
  approach.heading_rad = t.number("hand_heading_rad");
  approach.duration_s = t.number("approach_duration_s");
  approach.settle_s = t.number("approach_settle_s");
  task.steps.push_back(approach);
  keys.emplace_back("task.contact_point_ws_m");
  add(StepKind::contact, t.section("contact"), "task.contact")->surface_z_ws_m = contact_point.z();
  if (press) {
    const std::vector<io::ConfigReader> setpoints = t.list("setpoints");
    for (std::size_t i = 0; i < setpoints.size(); ++i)
      add(StepKind::press, Section(setpoints[i], detail::kPress), "task.setpoints[" + std::to_string(i) + "]");
  } else {
    const Section drag = t.section("drag", detail::kDrag);
    add(StepKind::drag, drag, "task.drag")->ramp_s = drag.number("force_ramp_s");
  }
  add(StepKind::release, t.section("release"), "task.release");
  if (!press && read_grasp(t.section("grasp", detail::kDrag), task.grasp)) {
    task.steps.push_back(TaskStep{.kind = StepKind::grasp});
    keys.emplace_back("task.grasp");
  }
  add(StepKind::retreat, t.section("retreat"), "task.retreat");
}

}  // namespace

void read_task(const Section& t, task::ContactTaskConfig& task, std::vector<std::string>& step_keys) {
  task.steps.clear();
  step_keys.clear();
  task.grasp.enabled = false;
  const std::string kind = t.choice("kind");
  task.contact_detect_s = t.number("contact_detect_s");
  if (kind == "sequence")
    read_sequence(t, task, step_keys);
  else
    read_shorthand(t, kind == "press", task, step_keys);
}

}  // namespace hfpc::app
