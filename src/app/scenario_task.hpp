// SPDX-License-Identifier: Apache-2.0
#pragma once
// The task section of a scenario file: a sequence of steps (task.kind: sequence), or one of the shorthands press
// and drag, which the reader expands to the same list of steps (docs/tasks.md), so that every task runs through
// the one phase machine of task::ContactTask.
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "app/scenario_params.hpp"
#include "task/contact_task.hpp"

namespace hfpc::app {

/// Reads task.steps, or expands the shorthand (s.task_kind, s.shorthand_approach and the shorthand's sections), into
/// s.task.steps and s.task.grasp; s.task_step_keys: the YAML key each step was read from. read_declared_keys() has
/// read the task section's own keys.
void read_task(const DeclaredReader& t, Scenario& s);

}  // namespace hfpc::app
