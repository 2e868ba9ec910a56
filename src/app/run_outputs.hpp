// SPDX-License-Identifier: Apache-2.0
#pragma once
// What `hfpc run` makes of the records of its loop: the force and tracking metrics of summary.json, the plant echo,
// the figures and the console table.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run_summary.hpp"
#include "app/scenario.hpp"
#include "app/scenario_cycle.hpp"
#include "io/figures.hpp"
#include "sim/world_config.hpp"
#include "task/contact_task.hpp"

namespace hfpc::app {

struct RunMetrics {
  ForceSummary force;
  TrackingSummary tracking;
};

/// Segments' times count from the start of the task, like the records'.
RunMetrics compute_metrics(const std::vector<CycleRecord>& records, const std::vector<task::ForceSegment>& segments);

/// The plant as simulated (profile applied): what summary.json echoes under "plant".
nlohmann::json plant_json(const sim::WorldConfig& effective);

/// The phases as shaded intervals of the figures, from time 0 to t_end (times from the start of the task).
std::vector<io::ShadedInterval> phase_intervals(const std::vector<task::PhaseEvent>& events, double t_end);
/// tracking.png's time axis: the task phase (drag or set points), or the whole run when it never got there.
io::TimeRange tracking_time_range(const std::vector<task::PhaseEvent>& events, double t_end);

/// force.png and tracking.png from log.csv (gnuplot); a figure that cannot be drawn is reported unless quiet.
/// ground_truth false: the log has no true-force columns, the figure no such lines.
void render_figures(const std::filesystem::path& dir, const Scenario& scenario,
                    const std::vector<task::PhaseEvent>& events, double t_end, bool quiet, bool ground_truth = true);

/// The summary table on stdout.
void print_run_table(const RunSummary& summary, const std::filesystem::path& out_dir);

}  // namespace hfpc::app
