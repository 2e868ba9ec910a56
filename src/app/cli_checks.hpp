// SPDX-License-Identifier: Apache-2.0
#pragma once
// Checks of command-line options that stand for a scenario key: the bounds come from the key's declaration
// (scenario_params.cpp), so `--seed -1` is refused like `world.seed: -1` (exit 2), never wrapped around.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string_view>

#include "app/scenario_params.hpp"

namespace hfpc::app {

/// CLI11's range check with the declared bounds of a scenario key (closed ends).
inline CLI::Validator declared_range(std::string_view key) {
  const io::ParamSpec* spec = find_scenario_param(key);
  if (spec == nullptr) return CLI::Validator();
  if (spec->type == io::ParamType::integer)  // whole numbers in the message: "0 to 2147483647"
    return CLI::Range(static_cast<std::int64_t>(spec->lo), static_cast<std::int64_t>(spec->hi));
  return CLI::Range(spec->lo, spec->hi);
}

/// The bounds of world.seed, for every command's --seed.
inline CLI::Validator seed_range() { return declared_range("world.seed"); }

}  // namespace hfpc::app
