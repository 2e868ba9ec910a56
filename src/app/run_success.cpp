// SPDX-License-Identifier: Apache-2.0
#include "app/run_success.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hfpc::app {

namespace {

std::string window_name(const SegmentSummary& segment, std::size_t index, std::size_t count) {
  char text[64];
  if (count == 1)
    std::snprintf(text, sizeof text, "force window (%.3g N)", segment.setpoint_N);
  else
    std::snprintf(text, sizeof text, "force segment %zu (%.3g N)", index + 1, segment.setpoint_N);
  return text;
}

}  // namespace

bool SuccessVerdict::success() const {
  return !criteria.empty() &&
         std::all_of(criteria.begin(), criteria.end(), [](const CriterionSummary& c) { return c.met; });
}

bool needs_ground_truth(const SuccessCriteria& criteria) {
  return criteria.overhang_min_m || criteria.displacement_min_m || criteria.button_travel_min_m;
}

SuccessVerdict judge_success(const SuccessCriteria& criteria, const RunSummary& summary, bool task_completed) {
  SuccessVerdict verdict;
  // A NaN value (a figure that could not be computed) never meets its limit.
  const auto at_most = [&](std::string name, double value, double limit) {
    verdict.criteria.push_back({std::move(name), value, limit, "<=", value <= limit});
  };
  const auto at_least = [&](std::string name, double value, double limit) {
    verdict.criteria.push_back({std::move(name), value, limit, ">=", value >= limit});
  };
  const std::vector<SegmentSummary>& segments = summary.force.segments;
  verdict.criteria.push_back({"task completed without a safe stop", task_completed ? 1.0 : 0.0, 1.0,
                              ">=", task_completed && !summary.aborted});
  at_least("force windows", static_cast<double>(segments.size()), 1.0);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const SegmentSummary& s = segments[i];
    const std::string name = window_name(s, i, segments.size());
    const double max_abs = std::isnan(s.error_min_N) || std::isnan(s.error_max_N)
                               ? NAN
                               : std::max(std::abs(s.error_min_N), std::abs(s.error_max_N));
    at_most(name + ": max |error| [N]", max_abs, criteria.force_error_max_N);
    at_most(name + ": RMS error [N]", s.error_rms_N, criteria.force_error_rms_max_N);
  }
  if (summary.grasp) at_least("grasp: lifted, held and put back", summary.grasp->success ? 1.0 : 0.0, 1.0);
  // The object criteria need the simulator's ground truth; on a real robot they are not judged (summary.json's
  // "success" is then null, and the exit code says what could be judged).
  if (!summary.ground_truth) return verdict;
  if (criteria.overhang_min_m)
    at_least("overhang [m]", summary.object.overhang_m.value_or(NAN), *criteria.overhang_min_m);
  if (criteria.displacement_min_m)
    at_least("object displacement [m]", summary.object.displacement_m, *criteria.displacement_min_m);
  if (criteria.button_travel_min_m)
    at_least("button travel [m]", summary.object.button_travel_max_m, *criteria.button_travel_min_m);
  return verdict;
}

}  // namespace hfpc::app
