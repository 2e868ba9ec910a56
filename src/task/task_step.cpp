// SPDX-License-Identifier: Apache-2.0
#include "task/task_step.hpp"

#include <cmath>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::task {
namespace {

constexpr Require require{"task::ContactTaskConfig"};

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

constexpr std::array<EnumName<StepKind>, 8> kStepNames{{{StepKind::move, "move"},
                                                        {StepKind::contact, "contact"},
                                                        {StepKind::press, "press"},
                                                        {StepKind::drag, "drag"},
                                                        {StepKind::release, "release"},
                                                        {StepKind::retreat, "retreat"},
                                                        {StepKind::hand, "hand"},
                                                        {StepKind::grasp, "grasp"}}};

// The values of one step, by kind.
void validate_values(const TaskStep& s, const std::string& f) {
  const bool force_step = s.kind == StepKind::contact || s.kind == StepKind::press || s.kind == StepKind::drag;
  if (force_step) require(positive(s.force_N) && s.force_N <= 20.0, f + "force_N", "in (0, 20] N", s.force_N);
  if (force_step || s.kind == StepKind::release) require(non_negative(s.ramp_s), f + "ramp_s", ">= 0 s", s.ramp_s);
  switch (s.kind) {
    case StepKind::move:
      require(s.position_ws_m.allFinite(), f + "position_ws_m", "finite");
      require(std::isfinite(s.heading_rad), f + "heading_rad", "finite");
      require(positive(s.duration_s), f + "duration_s", "> 0 s", s.duration_s);
      require(non_negative(s.settle_s), f + "settle_s", ">= 0 s", s.settle_s);
      break;
    case StepKind::contact:
      require(positive(s.detect_N) && s.detect_N < s.force_N, f + "detect_N", "in (0, force_N) N", s.detect_N);
      require(positive(s.timeout_s), f + "timeout_s", "> 0 s", s.timeout_s);
      require(non_negative(s.integral_limit_m_s2), f + "integral_limit_m_s2", ">= 0 m/s^2");
      require(std::isfinite(s.surface_z_ws_m), f + "surface_z_ws_m", "finite");
      require(non_negative(s.settle_s), f + "settle_s", ">= 0 s", s.settle_s);
      break;
    case StepKind::press:
      require(positive(s.hold_s), f + "hold_s", "> 0 s", s.hold_s);
      break;
    case StepKind::drag:
      require(non_negative(s.settle_s), f + "settle_s", ">= 0 s", s.settle_s);
      require(s.displacement_ws_m.allFinite() && s.displacement_ws_m.norm() <= 0.5, f + "displacement_ws_m",
              "finite with a length <= 0.5 m");
      require(positive(s.duration_s), f + "duration_s", "> 0 s", s.duration_s);
      require(non_negative(s.hold_s), f + "hold_s", ">= 0 s", s.hold_s);
      break;
    case StepKind::release:
      require(non_negative(s.force_N), f + "force_N", ">= 0 N", s.force_N);
      break;
    case StepKind::retreat:
      require(positive(s.height_m) && s.height_m <= 0.5, f + "height_m", "in (0, 0.5] m", s.height_m);
      require(positive(s.duration_s), f + "duration_s", "> 0 s", s.duration_s);
      break;
    case StepKind::hand:
      require(s.closure >= 0.0 && s.closure <= 1.0, f + "closure", "in [0, 1]", s.closure);
      require(positive(s.duration_s), f + "duration_s", "> 0 s", s.duration_s);
      break;
    case StepKind::grasp:
      break;
  }
}

}  // namespace

const char* to_string(StepKind kind) { return enum_name(kStepNames, kind); }

Phase phase_of(const TaskStep& step, std::size_t index) {
  switch (step.kind) {
    case StepKind::move:
      return index == 0 ? Phase::approach : Phase::move;
    case StepKind::contact:
      return Phase::contact;
    case StepKind::press:
    case StepKind::drag:
      return Phase::task;
    case StepKind::release:
      return Phase::release;
    case StepKind::retreat:
      return Phase::retreat;
    case StepKind::hand:
      return Phase::hand;
    case StepKind::grasp:
      return Phase::grasp;
  }
  return Phase::task;
}

StepOrderError::StepOrderError(std::size_t index, const std::string& rule)
    : std::invalid_argument("task::ContactTaskConfig: steps[" + std::to_string(index) + "]: " + rule),
      index_(index),
      rule_(rule) {}

void validate_steps(const std::vector<TaskStep>& steps) {
  const auto order = [](bool ok, std::size_t index, const std::string& rule) {
    if (!ok) throw StepOrderError(index, rule);
  };
  order(!steps.empty() && steps.front().kind == StepKind::move, 0, "the first step must be a move (the approach)");
  order(steps.back().kind == StepKind::retreat, steps.size() - 1,
        "the last step must be a retreat (also the safe stop's)");
  bool in_contact = false;
  bool touched = false;
  bool grasped = false;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const TaskStep& s = steps[i];
    validate_values(s, "steps[" + std::to_string(i) + "].");
    const std::string kind = to_string(s.kind);
    // The hybrid controller takes over at the first contact: later moves and hand steps run under it.
    const bool needs_hybrid = (s.kind == StepKind::move && i > 0) || s.kind == StepKind::hand;
    order(!needs_hybrid || touched, i, "a " + kind + " step must come after a contact step");
    const bool needs_contact = s.kind == StepKind::press || s.kind == StepKind::drag || s.kind == StepKind::release;
    order(!needs_contact || in_contact, i,
          "a " + kind + " step must follow a contact step with no move, grasp or retreat between");
    if (s.kind == StepKind::grasp) {
      order(steps[i - 1].kind == StepKind::release, i, "a grasp step must come right after a release");
      order(!grasped, i, "only one grasp step");
      grasped = true;
    }
    if (s.kind == StepKind::contact) in_contact = touched = true;
    if (s.kind == StepKind::move || s.kind == StepKind::grasp || s.kind == StepKind::retreat) in_contact = false;
  }
}

double planned_duration_s(const TaskStep& s, bool position_mode, double baseline_press_duration_s, double grasp_s) {
  switch (s.kind) {
    case StepKind::move:
      return s.duration_s + s.settle_s;
    case StepKind::contact:
      // Position mode presses along a quintic; the force-controlled modes wait for contact, then settle.
      return (position_mode ? baseline_press_duration_s : s.ramp_s) + s.settle_s;
    case StepKind::press:
      return s.ramp_s + s.hold_s;
    case StepKind::drag:
      return s.ramp_s + s.settle_s + s.duration_s + s.hold_s;
    case StepKind::release:
      return s.ramp_s;
    case StepKind::retreat:
    case StepKind::hand:
      return s.duration_s;
    case StepKind::grasp:
      return grasp_s;
  }
  return 0.0;
}

}  // namespace hfpc::task
