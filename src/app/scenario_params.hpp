// SPDX-License-Identifier: Apache-2.0
#pragma once
// The declaration of every scenario key (scenarios/*.yaml): its YAML path, type, bounds, unit and doc, written
// once. The scenario reader (scenario.cpp), its bound checks and messages, `hfpc config --schema`, docs/config.md
// and the sweep's whole-number keys are all derived from this table.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/config.hpp"

namespace hfpc::app {

struct ScenarioKey;  // scenario_keys.hpp: a declaration and its setter

/// Every declared scenario key, in file order. List elements are written "[]" in the path.
const std::vector<io::ParamSpec>& scenario_params();

/// The declaration of a concrete key ("task.setpoints[2].force_N", "world.sensor.force_noise_sigma_N[0]"), under
/// the variant `when` if the key has several (world.object.* by object type); nullptr if the key is not declared.
/// An element of a vector or an integer list resolves to the vector's declaration.
const io::ParamSpec* find_scenario_param(std::string_view key, std::string_view when = {});

/// The declared path of a concrete key: "task.setpoints[3].force_N" -> "task.setpoints[].force_N".
std::string declared_path(std::string_view key);

/// Whether a concrete key takes only whole numbers (an integer, or an element of an integer list).
bool scenario_param_is_integer(std::string_view key);

/// Reads declared keys of one section: the bounds, unit and messages come from the declaration.
class DeclaredReader {
 public:
  explicit DeclaredReader(io::ConfigReader reader, std::string_view when = {})
      : reader_(std::move(reader)), when_(when) {}
  const io::ConfigReader& reader() const { return reader_; }
  DeclaredReader section(std::string_view key, std::string_view when = {}) const {
    return DeclaredReader(reader_.section(key), when);
  }
  const io::ParamSpec& spec(std::string_view key) const;
  double number(std::string_view key) const { return reader_.at(key).as_number(spec(key)); }
  std::optional<double> optional_number(std::string_view key) const;
  int integer(std::string_view key) const { return reader_.at(key).as_integer(spec(key)); }
  bool boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::string choice(std::string_view key) const { return reader_.at(key).as_choice(spec(key)); }
  std::vector<double> numbers(std::string_view key) const { return reader_.at(key).as_numbers(spec(key)); }
  std::vector<int> integers(std::string_view key) const;
  std::vector<io::ConfigReader> list(std::string_view key) const;

 private:
  io::ConfigReader reader_;
  std::string when_;
};

namespace detail {
// The conditions of keys present only in one variant, and the parts of the table (scenario_params_*.cpp).
inline constexpr std::string_view kObject = "world.object.type: button, banana or ruler";
inline constexpr std::string_view kButton = "world.object.type: button";
inline constexpr std::string_view kBanana = "world.object.type: banana";
inline constexpr std::string_view kRuler = "world.object.type: ruler";
inline constexpr std::string_view kPress = "task.kind: press";
inline constexpr std::string_view kDrag = "task.kind: drag";
inline constexpr std::string_view kShorthand = "task.kind: press or drag";
inline constexpr std::string_view kSequence = "task.kind: sequence";
std::vector<ScenarioKey> world_params();
std::vector<ScenarioKey> task_params();
/// task.steps[]; a grasp step's keys are task_params()'s task.grasp.* (scenario_params_steps.cpp).
std::vector<ScenarioKey> step_params(const std::vector<ScenarioKey>& task);
std::vector<ScenarioKey> supervisor_params();
}  // namespace detail

/// docs/config.md: one table per section, generated from the declarations.
std::string scenario_params_markdown();
/// A JSON Schema (draft 2020-12) of a scenario file, generated from the declarations.
std::string scenario_params_json_schema();

}  // namespace hfpc::app
