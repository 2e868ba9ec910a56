// SPDX-License-Identifier: Apache-2.0
#include "app/scenario_params.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "app/scenario_keys.hpp"

namespace hfpc::app {
namespace {

using T = io::ParamType;

// The declarations, in file order (a table: exempt from the function length rule). A key whose field a library
// struct's validate() bounds takes that struct's Bound constant (io::with_bound: sim::WorldConfig, sim::FaultConfig,
// task::SupervisorConfig, ...), so the two cannot disagree; the other bounds are the scenario's own, and every
// value within them passes the structs' validate() (tests/app/test_config_reference.cpp probes both).
std::vector<ScenarioKey> make_keys() {
  using C = task::CalibrationTaskConfig;
  std::vector<ScenarioKey> keys = {
      // Top level.
      {{.path = "name", .type = T::string, .doc = "scenario name: the default output directory runs/<name>"},
       HFPC_TO(name)},
      {{.path = "robot",
        .type = T::string,
        .doc = "the arm file (arms/*.yaml: its URDF, frames, control period, poses; below): a relative path from the "
               "working directory if it is there, else from the data folder"},
       HFPC_TO(arm_file)},
      {{.path = "max_duration_s",
        .lo = 1.0,
        .hi = 3600.0,
        .unit = "s",
        .doc = "safety stop after this long in the task"},
       HFPC_TO(max_duration_s)},
      // calibration
      {{.path = "calibration.file",
        .type = T::string,
        .doc = "calibration.yaml from `hfpc calibrate`; \"\" calibrates first (report 4.3)"},
       HFPC_TO(calibration_file)},
      {{.path = "calibration.pose_set",
        .type = T::choice,
        .doc = "optimal: D-optimal poses; report60: the report's set",
        .choices = "optimal|report60"},
       [](Scenario& s, const KeyValue& v) {
         s.calibration_pose_set = sensing::calibration_pose_set_from_string(v.text);
       }},
      {{.path = "calibration.poses",
        .type = T::integer,
        .lo = 3,
        .hi = 60,
        .doc = "poses of that set (report60: its first N)"},
       HFPC_TO(calibration_pose_count)},
      {io::with_bound(
           C::kSamplesPerPose,
           {.path = "calibration.samples_per_pose", .type = T::integer, .doc = "raw readings averaged per pose"}),
       HFPC_TO(calibration.samples_per_pose)},
      {io::with_bound(C::kJointSpeedFraction, {.path = "calibration.joint_speed_fraction",
                                               .doc = "peak speed of each joint move, share of the velocity limit"}),
       HFPC_TO(calibration.joint_speed_fraction)},
      {io::with_bound(C::kSettleSpeed, {.path = "calibration.settle_speed_rad_s",
                                        .doc = "still: every joint's estimated speed below this..."}),
       HFPC_TO(calibration.settle_speed_rad_s)},
      {io::with_bound(C::kSettleHold, {.path = "calibration.settle_hold_s", .doc = "...for this long, then sample"}),
       HFPC_TO(calibration.settle_hold_s)},
      {io::with_bound(C::kSettleMax,
                      {.path = "calibration.settle_max_s",
                       .doc = "sample anyway this long after the move; also >= calibration.settle_hold_s"}),
       HFPC_TO(calibration.settle_max_s)},
  };
  const std::vector<ScenarioKey> task = detail::task_params();
  for (const std::vector<ScenarioKey>& more :
       {detail::world_params(), task, detail::step_params(task), detail::supervisor_params()})
    keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

}  // namespace

std::string declared_path(std::string_view key) {
  std::string out;
  for (std::size_t i = 0; i < key.size(); ++i) {
    out += key[i];
    if (key[i] != '[') continue;
    while (i + 1 < key.size() && key[i + 1] != ']') ++i;
  }
  return out;
}

namespace {

bool matches_when(const io::ParamSpec& spec, std::string_view when) {
  if (when.empty() || spec.when.empty()) return true;
  if (spec.when == detail::kShorthand) return when == detail::kPress || when == detail::kDrag;
  return spec.when == when || (spec.when == detail::kObject && when != "world.object.type: none");
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = make_keys();
  return keys;
}

const std::vector<io::ParamSpec>& scenario_params() {
  static const std::vector<io::ParamSpec> params = [] {
    std::vector<io::ParamSpec> specs;
    for (const ScenarioKey& key : scenario_keys()) specs.push_back(key.spec);
    return specs;
  }();
  return params;
}

const io::ParamSpec* find_scenario_param(std::string_view key, std::string_view when) {
  std::string path = declared_path(key);
  for (int attempt = 0; attempt < 2; ++attempt) {
    for (const io::ParamSpec& spec : scenario_params())
      if (spec.path == path && matches_when(spec, when)) {
        const bool element = attempt == 1;
        if (!element || spec.type == T::vector || spec.type == T::joint_vector || spec.type == T::integer_list)
          return &spec;
      }
    // An element of a vector: "world.sensor.force_noise_sigma_N[0]".
    if (path.size() < 2 || path.compare(path.size() - 2, 2, "[]") != 0) break;
    path.resize(path.size() - 2);
  }
  return nullptr;
}

bool scenario_param_is_integer(std::string_view key) {
  const io::ParamSpec* spec = find_scenario_param(key);
  return spec != nullptr && (spec->type == T::integer || spec->type == T::integer_list);
}

const io::ParamSpec& DeclaredReader::spec(std::string_view key) const {
  const std::string full = reader_.path().empty() ? std::string(key) : reader_.path() + "." + std::string(key);
  const io::ParamSpec* spec = find_scenario_param(full, when_);
  if (spec == nullptr) throw std::logic_error("scenario key '" + full + "' is not declared in scenario_params.cpp");
  return *spec;
}

std::optional<double> DeclaredReader::optional_number(std::string_view key) const {
  const io::ParamSpec& s = spec(key);
  if (const auto value = reader_.find(key)) return value->as_number(s);
  return std::nullopt;
}

bool DeclaredReader::boolean(std::string_view key) const {
  spec(key);
  return reader_.get_bool(key);
}

std::string DeclaredReader::string(std::string_view key) const {
  spec(key);
  return reader_.get_string(key);
}

std::vector<int> DeclaredReader::integers(std::string_view key) const {
  const io::ParamSpec& s = spec(key);
  std::vector<int> values;
  for (const io::ConfigReader& element :
       reader_.at(key).as_list(static_cast<std::size_t>(s.min_size), static_cast<std::size_t>(s.size)))
    values.push_back(element.as_integer(s));
  return values;
}

std::vector<io::ConfigReader> DeclaredReader::list(std::string_view key) const {
  const io::ParamSpec& s = spec(key);
  return reader_.get_list(key, static_cast<std::size_t>(s.min_size), static_cast<std::size_t>(s.size));
}

}  // namespace hfpc::app
