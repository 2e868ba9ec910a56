// SPDX-License-Identifier: Apache-2.0
#pragma once
// `hfpc config`: the scenario declarations as a JSON Schema (--schema) or as docs/config.md (--markdown), or a
// scenario checked and printed with its --set overrides applied (--dump).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace hfpc::app {

struct ConfigOptions {
  bool schema = false;
  bool markdown = false;
  std::string dump_file;
  std::vector<std::string> overrides;
};

CLI::App* add_config_command(CLI::App& app, ConfigOptions& options);

/// Exit code 0; io::ConfigError (exit code 2) for a scenario that does not load.
int run_config_command(const ConfigOptions& options, std::ostream& out);

/// The scenario file with the overrides applied, as YAML, after it loaded and passed every check.
std::string resolved_scenario_yaml(const std::string& file, const std::vector<std::string>& overrides);

/// The same without the checks (for a scenario already loaded with these overrides).
std::string scenario_yaml_with_overrides(const std::filesystem::path& file, const std::vector<std::string>& overrides);

}  // namespace hfpc::app
