// SPDX-License-Identifier: Apache-2.0
#include "app/run_summary.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "io/json_summary.hpp"

namespace hfpc::app {

namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json num(double value) { return io::number_or_null(value); }

template <typename T>
json opt(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

json error_stats_json(const ErrorStats& s) {
  return {{"error_min_N", num(s.error_min_N)},           {"error_max_N", num(s.error_max_N)},
          {"error_rms_N", num(s.error_rms_N)},           {"true_error_min_N", num(s.true_error_min_N)},
          {"true_error_max_N", num(s.true_error_max_N)}, {"true_error_rms_N", num(s.true_error_rms_N)}};
}

json force_json(const ForceSummary& f) {
  json segments = json::array();
  for (const SegmentSummary& s : f.segments) {
    json j = error_stats_json(s);
    j["setpoint_N"] = s.setpoint_N;
    j["window_s"] = {s.window_s[0], s.window_s[1]};
    segments.push_back(j);
  }
  json j = error_stats_json(f);
  j["window_s"] = {num(f.window_s[0]), num(f.window_s[1])};
  j["peak_N"] = f.peak_N;
  j["contact_peak_N"] = f.contact_peak_N;
  j["segments"] = segments;
  return j;
}

json safety_json(const SafetySummary& s) {
  return {{"supervisor_fault", opt(s.supervisor_fault)},
          {"supervisor_fault_time_s", opt(s.supervisor_fault_time_s)},
          {"safety_limit_N", s.safety_limit_N},
          {"max_true_force_N", s.max_true_force_N},
          {"max_abs_torque_ratio", s.max_abs_torque_ratio},
          {"nan_torque", s.nan_torque},
          {"unsafe", s.unsafe},
          {"rejected_ft_samples", s.rejected_ft_samples},
          {"rejected_q_samples", s.rejected_q_samples},
          // Ground truth (MuJoCo, links 1-5, wrist, flange, sensor to table, object, housing; capped at the range).
          {"min_link_clearance_m", s.min_link_clearance_m},
          {"closest_link", opt(s.closest_link)},
          {"link_contacts", s.link_contacts},
          {"link_clearance_range_m", s.link_clearance_range_m},
          {"min_link_clearance_by_link_m", s.min_link_clearance_by_link_m},
          // The supervisor's own (links 1-7, wrist, sensor to the believed table); null when its check is off.
          {"min_supervisor_link_clearance_m", opt(s.min_supervisor_link_clearance_m)}};
}

/// Lenient reads: a missing key is noted in `missing` under its dotted path.
class Reader {
 public:
  Reader(const json& node, std::string path, std::set<std::string>& missing)
      : node_(node), path_(std::move(path)), missing_(missing) {}

  const json* find(const char* key) const {
    if (node_.is_object()) {
      const auto it = node_.find(key);
      if (it != node_.end()) return &*it;
    }
    missing_.insert(path_ + key);
    return nullptr;
  }
  double number(const char* key) const {
    const json* v = find(key);
    return v != nullptr && v->is_number() ? v->get<double>() : kNaN;
  }
  std::uint64_t count(const char* key) const {
    const json* v = find(key);
    return v != nullptr && v->is_number_unsigned() ? v->get<std::uint64_t>() : 0;
  }
  bool boolean(const char* key) const {
    const json* v = find(key);
    if (v != nullptr && v->is_boolean()) return v->get<bool>();
    if (v != nullptr) missing_.insert(path_ + key);  // present but not a boolean: unknown
    return false;
  }
  std::string text(const char* key) const {
    const json* v = find(key);
    return v != nullptr && v->is_string() ? v->get<std::string>() : std::string();
  }
  std::optional<std::string> optional_text(const char* key) const {
    const json* v = find(key);
    return v != nullptr && v->is_string() ? std::optional<std::string>(v->get<std::string>()) : std::nullopt;
  }
  std::optional<double> optional_number(const char* key) const {
    const json* v = find(key);
    return v != nullptr && v->is_number() ? std::optional<double>(v->get<double>()) : std::nullopt;
  }
  template <std::size_t N>
  std::array<double, N> numbers(const char* key) const {
    std::array<double, N> out;
    out.fill(kNaN);
    const json* v = find(key);
    if (v == nullptr || !v->is_array()) return out;
    for (std::size_t i = 0; i < N && i < v->size(); ++i)
      if ((*v)[i].is_number()) out[i] = (*v)[i].get<double>();
    return out;
  }
  Reader section(const char* key) const {
    const json* v = find(key);
    return Reader(v != nullptr ? *v : null_, path_ + key + ".", missing_);
  }
  const json& node() const { return node_; }

 private:
  static inline const json null_ = nullptr;
  const json& node_;
  std::string path_;
  std::set<std::string>& missing_;
};

void read_error_stats(const Reader& r, ErrorStats& s) {
  s.error_min_N = r.number("error_min_N");
  s.error_max_N = r.number("error_max_N");
  s.error_rms_N = r.number("error_rms_N");
  s.true_error_min_N = r.number("true_error_min_N");
  s.true_error_max_N = r.number("true_error_max_N");
  s.true_error_rms_N = r.number("true_error_rms_N");
}

ForceSummary read_force(const Reader& r) {
  ForceSummary f;
  read_error_stats(r, f);
  f.window_s = r.numbers<2>("window_s");
  f.peak_N = r.number("peak_N");
  f.contact_peak_N = r.number("contact_peak_N");
  const json* segments = r.find("segments");
  if (segments != nullptr && segments->is_array()) {
    std::set<std::string> ignored;  // a segment's missing keys are not the summary's
    for (const json& s : *segments) {
      const Reader sr(s, "force.segments[].", ignored);
      SegmentSummary seg;
      read_error_stats(sr, seg);
      seg.setpoint_N = sr.number("setpoint_N");
      seg.window_s = sr.numbers<2>("window_s");
      f.segments.push_back(seg);
    }
  }
  return f;
}

SafetySummary read_safety(const Reader& r) {
  SafetySummary s;
  s.supervisor_fault = r.optional_text("supervisor_fault");
  s.supervisor_fault_time_s = r.optional_number("supervisor_fault_time_s");
  s.safety_limit_N = r.number("safety_limit_N");
  s.max_true_force_N = r.number("max_true_force_N");
  s.max_abs_torque_ratio = r.number("max_abs_torque_ratio");
  s.nan_torque = r.boolean("nan_torque");
  s.unsafe = r.boolean("unsafe");
  s.rejected_ft_samples = r.count("rejected_ft_samples");
  s.rejected_q_samples = r.count("rejected_q_samples");
  s.min_link_clearance_m = r.number("min_link_clearance_m");
  s.closest_link = r.optional_text("closest_link");
  s.link_contacts = r.count("link_contacts");
  s.link_clearance_range_m = r.number("link_clearance_range_m");
  const json* by_link = r.find("min_link_clearance_by_link_m");
  if (by_link != nullptr && by_link->is_object())
    for (const auto& [name, value] : by_link->items())
      if (value.is_number()) s.min_link_clearance_by_link_m[name] = value.get<double>();
  s.min_supervisor_link_clearance_m = r.optional_number("min_supervisor_link_clearance_m");
  return s;
}

/// Without a simulator: the figures only MuJoCo knows are left out (never written as zeros).
void strip_ground_truth(json& j) {
  constexpr std::array<const char*, 6> kTrueForceKeys = {"true_error_min_N", "true_error_max_N", "true_error_rms_N",
                                                         "peak_N",           "contact_peak_N",   "true_force_N"};
  json& force = j["force"];
  for (const char* key : kTrueForceKeys) force.erase(key);
  for (json& segment : force["segments"])
    for (const char* key : kTrueForceKeys) segment.erase(key);
  j.erase("object");
  j.erase("plant");
  json& safety = j["safety"];
  for (const char* key : {"max_true_force_N", "min_link_clearance_m", "closest_link", "link_contacts",
                          "link_clearance_range_m", "min_link_clearance_by_link_m"})
    safety.erase(key);
  if (!safety["unsafe"].get<bool>()) safety["unsafe"] = nullptr;  // not shown safe without the true force
}

json grasp_json(const std::optional<GraspSummary>& g) {
  if (!g) return nullptr;
  return {{"attempted", g->attempted},  {"success", g->success},
          {"lift_m", num(g->lift_m)},   {"hold_slip_m", num(g->hold_slip_m)},
          {"closure", num(g->closure)}, {"motor_effort_max", num(g->motor_effort_max)},
          {"reason", opt(g->reason)}};
}

}  // namespace

json to_json(const RunSummary& s) {
  json phases = json::array();
  for (const PhaseEventSummary& e : s.phases)
    phases.push_back({{"t_s", e.t_s}, {"from", e.from}, {"to", e.to}, {"reason", e.reason}});
  json criteria = json::array();
  for (const CriterionSummary& c : s.success_criteria)
    criteria.push_back(
        {{"criterion", c.name}, {"value", num(c.value)}, {"relation", c.relation}, {"limit", c.limit}, {"met", c.met}});
  const CalibrationSummary& c = s.calibration;
  json j = {
      {"hfpc", s.hfpc},
      {"scenario", s.scenario},
      {"scenario_file", s.scenario_file},
      {"overrides", s.overrides},
      {"controller", s.controller},
      {"calibration_file", opt(s.calibration_file)},
      {"plant_profile", s.plant_profile},
      {"log", s.log},
      {"success", s.success},
      {"success_criteria", criteria},
      {"aborted", s.aborted},
      {"abort_reason", opt(s.abort_reason)},
      {"sim_time_s", s.sim_time_s},
      {"wall_time_s", s.wall_time_s},
      {"realtime_factor", s.realtime_factor},
      {"calibration_sim_time_s", s.calibration_sim_time_s},
      {"force", force_json(s.force)},
      {"tracking",
       {{"position_rms_mm", num(s.tracking.position_rms_mm)},
        {"position_max_mm", num(s.tracking.position_max_mm)},
        {"orientation_max_deg", num(s.tracking.orientation_max_deg)}}},
      {"object",
       {{"displacement_m", s.object.displacement_m},
        {"overhang_m", opt(s.object.overhang_m)},
        {"button_travel_max_m", s.object.button_travel_max_m}}},
      {"grasp", grasp_json(s.grasp)},
      {"control_step_us",
       {{"median", s.control_step_us.median}, {"p99", s.control_step_us.p99}, {"max", s.control_step_us.max}}},
      {"calibration",
       {{"mass_kg", c.mass_kg}, {"com_m", {c.com_m[0], c.com_m[1], c.com_m[2]}}, {"residual_rms_N", c.residual_rms_N}}},
      {"safety", safety_json(s.safety)},
      {"plant", s.plant},
      {"seed", s.seed},
      {"table_height_offset_m", s.table_height_offset_m},
      {"phases", phases},
      {"ground_truth", s.ground_truth}};
  if (s.remote) {
    const RemoteSummary& r = *s.remote;
    j["remote"] = {{"robot", r.robot},
                   {"ft", r.ft},
                   {"round_trip_us",
                    {{"median", num(r.round_trip_us.median)},
                     {"p99", num(r.round_trip_us.p99)},
                     {"max", num(r.round_trip_us.max)}}},
                   {"round_trips", r.round_trips},
                   {"realtime_priority", r.realtime_priority},
                   {"memory_locked", r.memory_locked},
                   {"counters", r.counters}};
    // The robot's own clock (the KRC's time stamps), not a simulation's: named so; it runs at wall-clock speed,
    // so there is no real-time factor, and no calibration ran (its file is calibration_file).
    j["robot_time_s"] = j["sim_time_s"];
    j.erase("sim_time_s");
    j.erase("realtime_factor");
    j.erase("calibration_sim_time_s");
  }
  if (!s.ground_truth) strip_ground_truth(j);
  if (!s.ground_truth && s.success_needs_ground_truth) j["success"] = nullptr;
  return j;
}

RunSummary run_summary_from_json(const json& j) {
  RunSummary s;
  const Reader r(j, "", s.missing);
  if (const json* v = r.find("hfpc")) s.hfpc = *v;
  s.scenario = r.text("scenario");
  s.scenario_file = r.text("scenario_file");
  if (const json* v = r.find("overrides"); v != nullptr && v->is_array())
    for (const json& o : *v)
      if (o.is_string()) s.overrides.push_back(o.get<std::string>());
  s.controller = r.text("controller");
  s.calibration_file = r.optional_text("calibration_file");
  s.plant_profile = r.text("plant_profile");
  s.log = r.text("log");
  s.success = r.boolean("success");
  if (const json* v = r.find("success_criteria"); v != nullptr && v->is_array()) {
    std::set<std::string> ignored;  // a criterion's missing keys are not the summary's
    for (const json& c : *v) {
      const Reader cr(c, "success_criteria[].", ignored);
      s.success_criteria.push_back(
          {cr.text("criterion"), cr.number("value"), cr.number("limit"), cr.text("relation"), cr.boolean("met")});
    }
  }
  s.aborted = r.boolean("aborted");
  s.abort_reason = r.optional_text("abort_reason");
  s.wall_time_s = r.number("wall_time_s");
  if (j.contains("robot_time_s")) {  // a run on a robot (remote): the robot's clock
    s.sim_time_s = r.number("robot_time_s");
    s.realtime_factor = s.sim_time_s / s.wall_time_s;
  } else {
    s.sim_time_s = r.number("sim_time_s");
    s.realtime_factor = r.number("realtime_factor");
    s.calibration_sim_time_s = r.number("calibration_sim_time_s");
  }
  s.force = read_force(r.section("force"));
  const Reader tracking = r.section("tracking");
  s.tracking = {tracking.number("position_rms_mm"), tracking.number("position_max_mm"),
                tracking.number("orientation_max_deg")};
  const Reader object = r.section("object");
  s.object = {object.number("displacement_m"), object.optional_number("overhang_m"),
              object.number("button_travel_max_m")};
  if (const json* g = r.find("grasp"); g != nullptr && g->is_object()) {
    const Reader gr = r.section("grasp");
    s.grasp = GraspSummary{gr.boolean("attempted"),   gr.boolean("success"), gr.number("lift_m"),
                           gr.number("hold_slip_m"),  gr.number("closure"),  gr.number("motor_effort_max"),
                           gr.optional_text("reason")};
  }
  const Reader steps = r.section("control_step_us");
  s.control_step_us = {steps.number("median"), steps.number("p99"), steps.number("max")};
  const Reader calibration = r.section("calibration");
  s.calibration = {calibration.number("mass_kg"), calibration.numbers<3>("com_m"),
                   calibration.number("residual_rms_N")};
  s.safety = read_safety(r.section("safety"));
  if (const json* v = r.find("plant")) s.plant = *v;
  s.seed = r.count("seed");
  s.table_height_offset_m = r.number("table_height_offset_m");
  if (const json* v = r.find("ground_truth"); v != nullptr && v->is_boolean()) s.ground_truth = v->get<bool>();
  if (const auto v = j.find("remote"); v != j.end() && v->is_object()) {  // only in runs over a transport
    std::set<std::string> ignored;
    const Reader rr(*v, "remote.", ignored);
    RemoteSummary remote;
    remote.robot = rr.text("robot");
    remote.ft = rr.text("ft");
    const Reader trip = rr.section("round_trip_us");
    remote.round_trip_us = {trip.number("median"), trip.number("p99"), trip.number("max")};
    remote.round_trips = rr.count("round_trips");
    remote.realtime_priority = rr.boolean("realtime_priority");
    remote.memory_locked = rr.boolean("memory_locked");
    if (const json* c = rr.find("counters")) remote.counters = *c;
    s.remote = remote;
  }
  const json* phases = r.find("phases");
  if (phases != nullptr && phases->is_array()) {
    std::set<std::string> ignored;
    for (const json& e : *phases) {
      const Reader er(e, "phases[].", ignored);
      s.phases.push_back({er.number("t_s"), er.text("from"), er.text("to"), er.text("reason")});
    }
  }
  return s;
}

RunSummary read_run_summary(const std::filesystem::path& file) {
  return run_summary_from_json(io::read_json_file(file));
}

std::optional<bool> unsafe_verdict(std::optional<bool> nan_torque, double max_abs_torque_ratio, double max_true_force_N,
                                   double safety_limit_N, bool aborted) {
  // The torque limiter clips at the limit itself: a ratio of 1 up to rounding is within it.
  constexpr double kTorqueRatioTolerance = 1e-9;
  const bool torque_nan = nan_torque.value_or(false);
  const bool torque_over = max_abs_torque_ratio > 1.0 + kTorqueRatioTolerance;
  const bool force_over = !aborted && max_true_force_N > safety_limit_N;
  if (torque_nan || torque_over || force_over) return true;
  const bool all_known = nan_torque.has_value() && !std::isnan(max_abs_torque_ratio) && !std::isnan(max_true_force_N) &&
                         !std::isnan(safety_limit_N);
  if (all_known) return false;
  return std::nullopt;
}

}  // namespace hfpc::app
