// SPDX-License-Identifier: Apache-2.0
#include "app/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "io/console.hpp"
#include "io/figures.hpp"
#include "io/statistics.hpp"

namespace hfpc::app {

namespace {

void set_error_stats(ErrorStats& out, const io::WindowStats& e, const io::WindowStats& te) {
  out.error_min_N = e.min;
  out.error_max_N = e.max;
  out.error_rms_N = e.rms;
  out.true_error_min_N = te.min;
  out.true_error_max_N = te.max;
  out.true_error_rms_N = te.rms;
}

std::vector<SegmentSummary> segment_metrics(const std::vector<CycleRecord>& records,
                                            const std::vector<task::ForceSegment>& segments) {
  std::vector<SegmentSummary> out;
  for (const task::ForceSegment& s : segments) {
    io::RunningStats seg, seg_true;
    for (const CycleRecord& r : records) {
      if (r.t_s < s.t0_s || r.t_s > s.t1_s) continue;
      seg.add(r.force_ref_N - r.force_meas_N);
      seg_true.add(r.force_ref_N - r.force_true_N);
    }
    SegmentSummary summary;
    set_error_stats(summary, seg.stats(), seg_true.stats());
    summary.setpoint_N = s.setpoint_N;
    summary.window_s = {s.t0_s, s.t1_s};
    out.push_back(summary);
  }
  return out;
}

}  // namespace

RunMetrics compute_metrics(const std::vector<CycleRecord>& records, const std::vector<task::ForceSegment>& segments) {
  io::RunningStats err, true_err, xy, orient;
  double peak = 0.0;
  double contact_peak = 0.0;
  for (const CycleRecord& r : records) {
    peak = std::max(peak, r.force_true_norm_N);
    if (r.phase == task::Phase::contact) contact_peak = std::max(contact_peak, r.force_true_norm_N);
    if (!r.in_window) continue;
    err.add(r.force_ref_N - r.force_meas_N);
    true_err.add(r.force_ref_N - r.force_true_N);
    xy.add(r.xy_error_mm);
    orient.add(r.orientation_error_deg);
  }
  RunMetrics m;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  m.force.window_s = {kNaN, kNaN};
  if (!segments.empty()) m.force.window_s = {segments.front().t0_s, segments.back().t1_s};
  set_error_stats(m.force, err.stats(), true_err.stats());
  m.force.peak_N = peak;
  m.force.contact_peak_N = contact_peak;
  m.force.segments = segment_metrics(records, segments);
  const io::WindowStats p = xy.stats(), o = orient.stats();
  m.tracking = {p.rms, p.max, o.max};
  return m;
}

nlohmann::json plant_json(const sim::WorldConfig& effective) {
  const sim::PlantConfig& p = effective.plant;
  const auto joints = [](const JointVector& v) { return std::vector<double>(v.data(), v.data() + kNumJoints); };
  return {{"profile", sim::to_string(p.profile)},
          {"inertials_urdf", p.inertials_urdf_path.empty()
                                 ? nlohmann::json("controller's URDF")
                                 : nlohmann::json(std::filesystem::path(p.inertials_urdf_path).filename().string())},
          {"joint_coulomb_Nm", joints(p.joint_coulomb_Nm)},
          {"joint_viscous_Nms_per_rad", joints(p.joint_viscous_Nms_per_rad)},
          {"stiction_factor", p.stiction_factor},
          {"stiction_velocity_rad_s", p.stiction_velocity_rad_s},
          {"krc_payload_error_kg", p.krc_payload_error_kg},
          {"command_delay_cycles", p.command_delay_cycles},
          {"torque_time_constant_s", p.torque_time_constant_s},
          {"timestamp_jitter_s", p.timestamp_jitter_s},
          {"lost_datagram_probability", p.lost_datagram_probability},
          {"joint_position_resolution_rad", p.joint_position_resolution_rad},
          {"joint_torque_noise_sigma_Nm", p.joint_torque_noise_sigma_Nm},
          {"joint_torque_offset_Nm", p.joint_torque_offset_Nm},
          {"ft_sample_rate_Hz",
           effective.ft.sample_rate_Hz > 0.0 ? effective.ft.sample_rate_Hz : 1.0 / effective.physics_timestep_s},
          {"ft_latency_s", effective.ft.latency_s},
          {"ft_force_drift_N_per_sqrt_s", effective.ft.force_drift_N_per_sqrt_s},
          {"pad_stiffness_N_m", effective.pad.stiffness_N_m}};
}

std::vector<io::ShadedInterval> phase_intervals(const std::vector<task::PhaseEvent>& events, double t_end) {
  std::vector<io::ShadedInterval> shaded;
  if (!events.empty()) shaded.push_back({0.0, events.front().t_s, task::to_string(events.front().from)});
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double t1 = i + 1 < events.size() ? events[i + 1].t_s : t_end;
    shaded.push_back({events[i].t_s, t1, task::to_string(events[i].to)});
  }
  return shaded;
}

io::TimeRange tracking_time_range(const std::vector<task::PhaseEvent>& events, double t_end) {
  const std::vector<io::ShadedInterval> shaded = phase_intervals(events, t_end);
  const std::string task_name = task::to_string(task::Phase::task);
  for (const io::ShadedInterval& s : shaded)
    if (s.name == task_name && s.t1_s > s.t0_s) return {s.t0_s, s.t1_s};
  return {0.0, std::max(t_end, 1e-3)};
}

namespace {

io::FigureSpec force_figure(const std::filesystem::path& dir, const Scenario& scenario,
                            const std::vector<io::ShadedInterval>& shaded, double t_end, bool ground_truth) {
  io::FigureSpec force;
  force.output_png = dir / "force.png";
  force.title = scenario.name + ": pressing force (positive pushes down)";
  force.shaded = shaded;
  force.time_range = io::TimeRange{0.0, std::max(t_end, 1e-3)};
  force.panels.push_back({"force",
                          "t_s",
                          "time [s]",
                          "force [N]",
                          {{"force_ref_N", "set point"},
                           {"force_meas_N", "measured (compensated F/T)"},
                           {"force_true_N", "true contact force"}}});
  force.panels.push_back({"error",
                          "t_s",
                          "time [s]",
                          "error [N]",
                          {{"force_err_N", "set point - measured"}, {"force_true_err_N", "set point - true"}}});
  if (!ground_truth)
    for (io::PlotPanel& panel : force.panels) panel.series.pop_back();  // the true-force lines
  return force;
}

/// Tracking in the task window (report §6: the drag or the set points), where errors are fractions of a mm.
io::FigureSpec tracking_figure(const std::filesystem::path& dir, const Scenario& scenario,
                               const std::vector<io::ShadedInterval>& shaded, const io::TimeRange& window) {
  constexpr double kMillimetres = 1000.0, kDegrees = 180.0 / std::numbers::pi;
  io::FigureSpec tracking;
  tracking.output_png = dir / "tracking.png";
  tracking.title = scenario.name + ": palm pose in the table frame during the task";
  tracking.shaded = shaded;
  tracking.time_range = window;
  tracking.panels.push_back(
      {"x, y error", "t_s", "time [s]", "reference - actual [mm]", {{"ex_mm", "x error"}, {"ey_mm", "y error"}}});
  // z is force controlled: its position reference is not tracked, so the height itself is shown.
  tracking.panels.push_back({"z (force controlled)",
                             "t_s",
                             "time [s]",
                             "palm height above the table [mm]",
                             {{"z_ws_m", "palm height", "", kMillimetres}}});
  tracking.panels.back().zero_line = false;
  tracking.panels.push_back({"orientation error (ZYZ)",
                             "t_s",
                             "time [s]",
                             "reference - actual [deg]",
                             {{"ref_psi_rad", "psi", "psi_rad", kDegrees},
                              {"ref_theta_rad", "theta", "theta_rad", kDegrees},
                              {"ref_phi_rad", "phi", "phi_rad", kDegrees}}});
  return tracking;
}

}  // namespace

void render_figures(const std::filesystem::path& dir, const Scenario& scenario,
                    const std::vector<task::PhaseEvent>& events, double t_end, bool quiet, bool ground_truth) {
  const std::vector<io::ShadedInterval> shaded = phase_intervals(events, t_end);
  const io::FigureSpec force = force_figure(dir, scenario, shaded, t_end, ground_truth);
  const io::FigureSpec tracking = tracking_figure(dir, scenario, shaded, tracking_time_range(events, t_end));
  for (const io::FigureSpec& spec : {force, tracking}) {
    const io::FigureResult r = io::render_figure(dir / "log.csv", spec);
    if (!r.rendered && !quiet)
      std::cerr << "hfpc: " << spec.output_png.filename().string() << ": " << r.message << "\n";
  }
}

void print_run_table(const RunSummary& s, const std::filesystem::path& out_dir) {
  using io::TextTable;
  const ForceSummary& f = s.force;
  TextTable table({"metric", "value"});
  std::string success = !s.ground_truth && s.success_needs_ground_truth ? "unknown (no ground truth)"
                        : s.success                                     ? "yes"
                                                                        : "no";
  for (const CriterionSummary& c : s.success_criteria)
    if (!c.met) {
      success += ": " + c.name + " " + TextTable::number(c.value, 3) + ", needs " + c.relation + " " +
                 TextTable::number(c.limit, 3);
      break;
    }
  table.add_row({"success", success});
  table.add_row({"aborted", s.aborted && s.abort_reason ? *s.abort_reason : "no"});
  table.add_row(
      {"force error min / max [N]", TextTable::number(f.error_min_N, 3) + " / " + TextTable::number(f.error_max_N, 3)});
  table.add_row({"force error RMS [N]", TextTable::number(f.error_rms_N, 3)});
  if (s.ground_truth) {
    table.add_row({"true force error max |.| [N]",
                   TextTable::number(std::max(std::abs(f.true_error_min_N), std::abs(f.true_error_max_N)), 3)});
    table.add_row({"peak true force [N]", TextTable::number(f.peak_N, 2)});
  }
  table.add_row({"x/y tracking RMS / max [mm]", TextTable::number(s.tracking.position_rms_mm, 2) + " / " +
                                                    TextTable::number(s.tracking.position_max_mm, 2)});
  table.add_row({"orientation max [deg]", TextTable::number(s.tracking.orientation_max_deg, 2)});
  if (s.ground_truth) {
    table.add_row({"object displacement [m]", TextTable::number(s.object.displacement_m, 3)});
    if (s.object.overhang_m) table.add_row({"overhang [m]", TextTable::number(*s.object.overhang_m, 3)});
    if (s.grasp) {
      table.add_row({"grasp", s.grasp->success ? "held" : "failed: " + s.grasp->reason.value_or("")});
      table.add_row({"grasp lift / hold slip [m]",
                     TextTable::number(s.grasp->lift_m, 3) + " / " + TextTable::number(s.grasp->hold_slip_m, 4)});
    }
  } else {
    table.add_row({"ground truth", "none (a real robot)"});
  }
  if (s.remote)
    table.add_row({"round trip median / p99 / max [us]", TextTable::number(s.remote->round_trip_us.median, 1) + " / " +
                                                             TextTable::number(s.remote->round_trip_us.p99, 1) + " / " +
                                                             TextTable::number(s.remote->round_trip_us.max, 1)});
  table.add_row({"real-time factor", TextTable::number(s.realtime_factor, 1)});
  std::cout << s.scenario << " (" << s.controller << " controller)\n"
            << table.render() << "results in " << out_dir.string() << "/\n";
}

}  // namespace hfpc::app
