// SPDX-License-Identifier: Apache-2.0
#pragma once
// The steps of a task (`task.kind: sequence`, docs/tasks.md): ContactTask runs a list of them in order. The press
// and drag kinds are shorthands that the scenario reader expands to such a list (app/scenario_task.cpp), so every
// task runs through the same phase machine. Each step maps to one Phase (report section 1.2): the first move is the
// joint-space approach, a contact step the touch, press and drag steps the task, then release, grasp, retreat.
// Forces are magnitudes pressed onto the surface (positive = pushing down); poses are of the palm E in {ws}.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/types.hpp"
#include "task/phase.hpp"

namespace hfpc::task {

enum class StepKind : std::uint8_t { move, contact, press, drag, release, retreat, hand, grasp };

/// "move", "contact", ... (the YAML key of the step).
const char* to_string(StepKind kind);

/// One step. Only the fields of its kind are used (listed per kind); the rest keep their defaults.
struct TaskStep {
  StepKind kind = StepKind::move;
  /// move: E to position_ws_m, palm down at heading_rad (ZYZ (heading, pi/2, 0)), a quintic over duration_s, then
  /// settle_s. The first step is a move: the joint-space approach from the start configuration (report section 5);
  /// a later move is a Cartesian one with every DoF position-controlled.
  Vector3 position_ws_m = Vector3::Zero();
  double heading_rad = 0.0;
  double duration_s = 1.0;  ///< move, drag (the motion), retreat, hand
  double settle_s = 0.0;    ///< move: after the motion; contact: after the touch; drag: before the motion
  /// contact: z force-controlled, a cubic ramp to force_N over ramp_s until the compensated force is at least
  /// detect_N for ContactTaskConfig::contact_detect_s, then settle_s; no touch by timeout_s: safe stop.
  /// press: a cubic ramp to force_N over ramp_s, then hold_s. drag: a ramp to force_N over ramp_s, settle_s, the x/y
  /// quintic of displacement_ws_m over duration_s, hold_s. release: a ramp to force_N over ramp_s.
  double force_N = 1.0;
  double ramp_s = 0.0;
  double hold_s = 0.0;
  double detect_N = 0.5;
  double timeout_s = 5.0;
  /// contact: the force integral's clamp until the touch (about 1 N at Lambda_z 1.2 kg: enough to push through a
  /// hand lighter than its load data or through joint stiction without a large bump at the touch).
  double integral_limit_m_s2 = 0.8;
  /// contact: the believed height of the surface in {ws}: the surface error is measured from it, and the position
  /// baseline presses to depths below it.
  double surface_z_ws_m = 0.0;
  Eigen::Vector2d displacement_ws_m = Eigen::Vector2d::Zero();  ///< drag
  double height_m = 0.08;                                       ///< retreat: lift under position control
  double closure = 0.0;  ///< hand: the motor reference (0 open .. 1 closed), held from this step on
};

/// The phase a step runs in (index: its place in the list; the first move is the approach).
Phase phase_of(const TaskStep& step, std::size_t index);

/// A step out of order: which one, and the rule it breaks.
class StepOrderError : public std::invalid_argument {
 public:
  StepOrderError(std::size_t index, const std::string& rule);
  std::size_t index() const { return index_; }
  const std::string& rule() const { return rule_; }

 private:
  std::size_t index_;
  std::string rule_;
};

/// The order and values of a step list. The first step is a move and the last a retreat (also the safe stop's);
/// press, drag and release follow a contact step with no move, grasp or retreat between; a later move and a hand
/// step follow a contact step (the hybrid controller starts there); a grasp comes right after a release, once.
/// Throws StepOrderError on the order, std::invalid_argument naming "steps[i].field" on a value.
void validate_steps(const std::vector<TaskStep>& steps);

/// The planned duration of a step (the same timings ContactTask waits for; a contact counted at its force ramp,
/// a grasp's guarded place whole). grasp_s: the grasp's, from GraspConfig.
double planned_duration_s(const TaskStep& step, bool position_mode, double baseline_press_duration_s, double grasp_s);

}  // namespace hfpc::task
