// SPDX-License-Identifier: Apache-2.0
#pragma once
// The allowed range of one configuration value, written once next to the struct that holds the value: its
// validate() checks it (hfpc::Require), and the scenario key's declaration (app/scenario_params_*.cpp) takes its
// bounds and unit from the same constant, so a file and a C++ caller are refused at the same place.
#include <sstream>
#include <string>
#include <string_view>

namespace hfpc {

struct Bound {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  ///< lo itself is excluded
  bool hi_open = false;  ///< hi itself is excluded
  std::string_view unit = {};

  /// Finite and within [lo, hi] (an open end excluded).
  constexpr bool contains(double value) const {
    const bool above_lo = lo_open ? value > lo : value >= lo;
    const bool below_hi = hi_open ? value < hi : value <= hi;
    return value == value && value - value == 0.0 && above_lo && below_hi;
  }

  /// "[lo, hi] unit", with "(" or ")" at an open end; numbers as an ostream prints them (1e-05, 0.002).
  std::string text() const {
    std::ostringstream out;
    out << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    if (!unit.empty()) out << " " << unit;
    return out.str();
  }
};

}  // namespace hfpc
