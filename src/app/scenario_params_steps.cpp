// SPDX-License-Identifier: Apache-2.0
// The declarations of a sequence's steps, task.steps[] (scenario_params.hpp, docs/tasks.md): each step is a map of
// one key, its kind, holding that kind's parameters; a table, exempt from
// the function length rule.
#include <deque>
#include <string>

#include "app/scenario_keys.hpp"
#include "app/scenario_params.hpp"

namespace hfpc::app::detail {
namespace {

// A grasp step's keys are task.grasp's (one declaration each): the same specs under task.steps[].grasp.
std::vector<ScenarioKey> grasp_step_params(const std::vector<ScenarioKey>& task) {
  static std::deque<std::string> paths;  // the specs' paths point into it for the program's life
  std::vector<ScenarioKey> grasp;
  constexpr std::string_view kPrefix = "task.grasp.";
  for (const ScenarioKey& key : task) {
    if (key.spec.path.substr(0, kPrefix.size()) != kPrefix) continue;
    if (paths.size() < grasp.size() + 1)
      paths.push_back("task.steps[].grasp." + std::string(key.spec.path.substr(kPrefix.size())));
    ScenarioKey copy = key;
    copy.spec.path = paths[grasp.size()];
    copy.spec.when = kSequence;
    grasp.push_back(copy);
  }
  return grasp;
}

}  // namespace

std::vector<ScenarioKey> step_params(const std::vector<ScenarioKey>& task) {
  using T = io::ParamType;
  std::vector<ScenarioKey> steps = {
      {{.path = "task.steps",
        .type = T::list,
        .doc = "the steps in order, each a map of one key: move, contact, press, drag, release, retreat, hand or grasp "
               "(docs/tasks.md); the first a move, the last a retreat",
        .size = 64,
        .min_size = 2,
        .when = kSequence}},
      {.spec = {.path = "task.steps[].move.position_ws_m",
                .type = T::vector,
                .lo = -1.0,
                .hi = 1.0,
                .unit = "m",
                .doc = "move: the palm centre E to here, in {ws}",
                .size = 3,
                .when = kSequence},
       .step = HFPC_STEP(position_ws_m)},
      {.spec = {.path = "task.steps[].move.heading_rad",
                .lo = -3.1416,
                .hi = 3.1416,
                .unit = "rad",
                .doc = "move: palm down at this heading, ZYZ (psi, pi/2, 0)",
                .when = kSequence},
       .step = HFPC_STEP(heading_rad)},
      {.spec = {.path = "task.steps[].move.duration_s",
                .lo = 0.1,
                .hi = 60.0,
                .unit = "s",
                .doc = "move: a quintic, joint-space for the first move (the approach), Cartesian with every DoF "
                       "position-controlled for a later one",
                .when = kSequence},
       .step = HFPC_STEP(duration_s)},
      {.spec = {.path = "task.steps[].move.settle_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "move: wait after it",
                .when = kSequence},
       .step = HFPC_STEP(settle_s)},
      {.spec = {.path = "task.steps[].contact.force_N",
                .lo = 0.1,
                .hi = 20.0,
                .unit = "N",
                .doc = "contact: z force-controlled at this reference until the touch",
                .when = kSequence},
       .step = HFPC_STEP(force_N)},
      {.spec = {.path = "task.steps[].contact.ramp_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "contact: cubic ramp to it",
                .when = kSequence},
       .step = HFPC_STEP(ramp_s)},
      {.spec = {.path = "task.steps[].contact.detect_N",
                .lo = 0.05,
                .hi = 20.0,
                .unit = "N",
                .doc = "contact: compensated force that counts as the touch; also below the step's force_N",
                .when = kSequence},
       .step = HFPC_STEP(detect_N)},
      {.spec = {.path = "task.steps[].contact.timeout_s",
                .lo = 0.1,
                .hi = 60.0,
                .unit = "s",
                .doc = "contact: no touch by then: safe stop",
                .when = kSequence},
       .step = HFPC_STEP(timeout_s)},
      {.spec = {.path = "task.steps[].contact.integral_limit_m_s2",
                .lo = 0.0,
                .hi = 100.0,
                .unit = "m/s^2",
                .doc = "contact: force-integral clamp until the touch",
                .when = kSequence},
       .step = HFPC_STEP(integral_limit_m_s2)},
      {.spec = {.path = "task.steps[].contact.settle_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "contact: hold after it",
                .when = kSequence},
       .step = HFPC_STEP(settle_s)},
      {.spec = {.path = "task.steps[].contact.surface_z_ws_m",
                .lo = -1.0,
                .hi = 1.0,
                .unit = "m",
                .doc = "contact: believed height of the surface in {ws} (the surface error is from it; the position "
                       "baseline presses below it)",
                .when = kSequence},
       .step = HFPC_STEP(surface_z_ws_m)},
      {.spec = {.path = "task.steps[].press.force_N",
                .lo = 0.1,
                .hi = 20.0,
                .unit = "N",
                .doc = "press: pressing force",
                .when = kSequence},
       .step = HFPC_STEP(force_N)},
      {.spec = {.path = "task.steps[].press.ramp_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "press: cubic ramp to it",
                .when = kSequence},
       .step = HFPC_STEP(ramp_s)},
      {.spec = {.path = "task.steps[].press.hold_s",
                .lo = 0.1,
                .hi = 60.0,
                .unit = "s",
                .doc = "press: hold; its force window from the ramp's end + 0.5 s",
                .when = kSequence},
       .step = HFPC_STEP(hold_s)},
      {.spec = {.path = "task.steps[].drag.force_N",
                .lo = 0.1,
                .hi = 20.0,
                .unit = "N",
                .doc = "drag: pressing force",
                .when = kSequence},
       .step = HFPC_STEP(force_N)},
      {.spec = {.path = "task.steps[].drag.ramp_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "drag: cubic ramp to it",
                .when = kSequence},
       .step = HFPC_STEP(ramp_s)},
      {.spec = {.path = "task.steps[].drag.settle_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "drag: hold before moving",
                .when = kSequence},
       .step = HFPC_STEP(settle_s)},
      {.spec =
           {.path = "task.steps[].drag.displacement_ws_m",
            .type = T::vector,
            .lo = -0.5,
            .hi = 0.5,
            .unit = "m",
            .doc =
                "drag: quintic x/y motion of the palm in {ws}, z force-controlled (the force window); length <= 0.5 m, "
                "ending on the table",
            .size = 2,
            .when = kSequence},
       .step = HFPC_STEP(displacement_ws_m)},
      {.spec = {.path = "task.steps[].drag.duration_s",
                .lo = 0.1,
                .hi = 60.0,
                .unit = "s",
                .doc = "drag: motion time",
                .when = kSequence},
       .step = HFPC_STEP(duration_s)},
      {.spec = {.path = "task.steps[].drag.hold_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "drag: hold after the motion",
                .when = kSequence},
       .step = HFPC_STEP(hold_s)},
      {.spec = {.path = "task.steps[].release.force_N",
                .lo = 0.0,
                .hi = 20.0,
                .unit = "N",
                .doc = "release: ramp the force down to this",
                .when = kSequence},
       .step = HFPC_STEP(force_N)},
      {.spec = {.path = "task.steps[].release.ramp_s",
                .lo = 0.0,
                .hi = 10.0,
                .unit = "s",
                .doc = "release: its ramp",
                .when = kSequence},
       .step = HFPC_STEP(ramp_s)},
      {.spec = {.path = "task.steps[].retreat.height_m",
                .lo = 0.01,
                .hi = 0.5,
                .unit = "m",
                .doc = "retreat: lift under position control (the last step's is also the safe stop's)",
                .when = kSequence},
       .step = HFPC_STEP(height_m)},
      {.spec = {.path = "task.steps[].retreat.duration_s",
                .lo = 0.1,
                .hi = 10.0,
                .unit = "s",
                .doc = "retreat: lift time",
                .when = kSequence},
       .step = HFPC_STEP(duration_s)},
      {.spec =
           {.path = "task.steps[].hand.closure",
            .lo = 0.0,
            .hi = 1.0,
            .doc =
                "hand: the SoftHand's motor reference from here on (0 open, 1 closed); needs world.hand.model softhand",
            .when = kSequence},
       .step = HFPC_STEP(closure)},
      {.spec = {.path = "task.steps[].hand.duration_s",
                .lo = 0.1,
                .hi = 30.0,
                .unit = "s",
                .doc = "hand: wait this long (the hand closes in about 1 s), the arm's references unchanged",
                .when = kSequence},
       .step = HFPC_STEP(duration_s)},
  };
  for (const ScenarioKey& key : grasp_step_params(task)) steps.push_back(key);
  return steps;
}

}  // namespace hfpc::app::detail
