// SPDX-License-Identifier: Apache-2.0
#pragma once
// The task section of a scenario file: a sequence of steps (task.kind: sequence), or one of the shorthands press
// and drag, which the reader expands to the same list of steps (docs/tasks.md), so that every task runs through
// the one phase machine of task::ContactTask.
#include <string>
#include <vector>

#include "app/scenario_params.hpp"
#include "task/contact_task.hpp"

namespace hfpc::app {

/// Reads task.* into task.steps and task.grasp; step_keys: the YAML key each step was read from.
void read_task(const DeclaredReader& t, task::ContactTaskConfig& task, std::vector<std::string>& step_keys);

}  // namespace hfpc::app
