// SPDX-License-Identifier: Apache-2.0
#include "app/run_log.hpp"

#include <charconv>
#include <stdexcept>
#include <string>

#include "io/config.hpp"

namespace hfpc::app {

std::string RunLogMode::text() const {
  if (every_n_cycles == 0) return "none";
  if (every_n_cycles == 1) return "full";
  return "decimate:" + std::to_string(every_n_cycles);
}

RunLogMode parse_run_log_mode(std::string_view text, std::string_view option) {
  if (text == "none") return {0};
  if (text == "full") return {1};
  constexpr std::string_view kDecimate = "decimate:";
  constexpr int kMaxEvery = 1000000;
  if (text.substr(0, kDecimate.size()) == kDecimate) {
    const std::string_view digits = text.substr(kDecimate.size());
    int every = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), every);
    if (error == std::errc() && end == digits.data() + digits.size() && every >= 1 && every <= kMaxEvery)
      return {every};
  }
  throw io::ConfigError(std::string(option) + ": '" + std::string(text) +
                        "' is invalid; allowed: none, full or decimate:N with N in [1, 1000000]");
}

std::vector<io::CsvColumn> run_log_columns(bool ground_truth) {
  constexpr std::array<const char*, 6> kPoseNames = {"x_ws", "y_ws", "z_ws", "psi", "theta", "phi"};
  constexpr std::array<const char*, 6> kPoseUnits = {"m", "m", "m", "rad", "rad", "rad"};
  constexpr std::array<const char*, 6> kWrenchNames = {"fx_ws", "fy_ws", "fz_ws", "tx_ws", "ty_ws", "tz_ws"};
  constexpr std::array<const char*, 6> kWrenchUnits = {"N", "N", "N", "Nm", "Nm", "Nm"};
  constexpr std::size_t kPhaseChars = 16;  // the longest phase name, with room
  std::vector<io::CsvColumn> columns;
  for (std::size_t entry = 0; entry < kRunLogColumnSpecs.size(); ++entry) {
    const RunLogColumnSpec& spec = kRunLogColumnSpecs[entry];
    if (!ground_truth && is_ground_truth(static_cast<RunLogColumn>(entry))) continue;
    const std::string name = spec.name;
    switch (spec.shape) {
      case ColumnShape::one:
        columns.push_back({name, spec.unit});
        break;
      case ColumnShape::text:
        columns.push_back({name, spec.unit, true, kPhaseChars});
        break;
      case ColumnShape::joints:
        for (int j = 1; j <= kNumJoints; ++j) columns.push_back({name + std::to_string(j), spec.unit});
        break;
      case ColumnShape::pose:
        for (std::size_t k = 0; k < 6; ++k) columns.push_back({name + kPoseNames[k], kPoseUnits[k]});
        break;
      case ColumnShape::wrench:
        for (std::size_t k = 0; k < 6; ++k) columns.push_back({name + kWrenchNames[k], kWrenchUnits[k]});
        break;
    }
  }
  return columns;
}

RunLog::RunLog(std::filesystem::path path, bool ground_truth)
    : ground_truth_(ground_truth), writer_(std::move(path), run_log_columns(ground_truth)) {
  constexpr RunLogColumn kLast = RunLogColumn::tau_dob;
  static_assert(!is_ground_truth(kLast), "the last entry is in every log");
  if (writer_.num_columns() != column<kLast>() + csv_width(kLast))
    throw std::logic_error("run log: the column list and its expansion disagree");
}

}  // namespace hfpc::app
