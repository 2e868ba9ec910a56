// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whether a run succeeded: every criterion of the scenario's `success` section against what the run left in its
// summary, in one function (judge_success) that a further criterion joins with one more `check(...)` line. The
// verdict lists every criterion with its value and limit; summary.json records it under "success_criteria".
#include <string>
#include <vector>

#include "app/run_summary.hpp"
#include "app/scenario.hpp"

namespace hfpc::app {

struct SuccessVerdict {
  std::vector<CriterionSummary> criteria;
  /// Every criterion met (and at least one judged).
  bool success() const;
};

/// The run's outcome against the scenario's criteria: the task completed without a safe stop and with its force
/// windows; each window (press: every set point's hold, drag: the drag) within success.force_error_max_N and
/// success.force_error_rms_max_N of its set point (set point - measured, the compensated F/T the task controls on);
/// then the object criteria the scenario sets (overhang, displacement, button travel).
/// Whether a criterion of the scenario is on the object (overhang, displacement, button travel): those need the
/// simulator's ground truth, and judge_success leaves them out without it.
bool needs_ground_truth(const SuccessCriteria& criteria);

SuccessVerdict judge_success(const SuccessCriteria& criteria, const RunSummary& summary, bool task_completed);

}  // namespace hfpc::app
