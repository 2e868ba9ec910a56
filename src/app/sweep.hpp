// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc sweep`: Monte Carlo runs of one scenario with some keys drawn uniformly in given ranges (issue 7).
// Each run is an independent `hfpc run` process (posix_spawn of /proc/self/exe), so the same jobs can go to a
// cluster scheduler; the sweep collects every run's summary.json into sweep.csv and sweep.json.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
}

namespace hfpc::app {

/// One `--vary KEY=LO:HI`.
struct VaryRange {
  std::string key;
  double lo = 0.0;
  double hi = 0.0;
  bool integer = false;  ///< the key only takes integers: draws are whole numbers in [lo, hi]
};

struct SweepOptions {
  std::filesystem::path scenario_file;
  int runs = 20;
  std::vector<std::string> vary;                          ///< KEY=LO:HI
  int jobs = 0;                                           ///< 0: one per core
  std::uint64_t seed = 1;                                 ///< draws and per-run sensor seeds (seed + run index)
  std::optional<std::filesystem::path> out_dir;           ///< default runs/sweep_<scenario name>
  std::string controller = "hybrid";                      ///< hybrid | report | position
  std::vector<std::string> overrides;                     ///< --set KEY=VALUE, applied to every run
  std::optional<std::filesystem::path> calibration_file;  ///< default: calibrate once first
  std::string log = "decimate:10";                        ///< each run's log.csv: none | decimate:N | full
  bool quiet = false;
};

/// Parses "KEY=LO:HI" (finite numbers, LO <= HI). Throws io::ConfigError naming the argument.
VaryRange parse_vary(std::string_view text);

/// The values of one run, drawn uniformly from the ranges with a generator seeded by (seed, run index), so
/// any run can be reproduced alone. Values are rounded to 6 significant digits (what is passed to the run).
std::vector<double> draw_values(const std::vector<VaryRange>& ranges, std::uint64_t seed, int run_index);

/// Registers the `sweep` subcommand on app, filling options.
CLI::App* add_sweep_command(CLI::App& app, SweepOptions& options);

/// Exit codes: 0 every run finished (see sweep.json), 1 some run failed or the calibration failed, 2 bad input
/// (nothing run or written). Throws io::ConfigError on bad input.
int run_sweep(const SweepOptions& options);

}  // namespace hfpc::app
