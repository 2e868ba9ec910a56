// SPDX-License-Identifier: Apache-2.0
#pragma once
// Small text helpers shared by the configuration reader's files (config.cpp, config_override.cpp). Internal to io.
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace hfpc::io::config_text {

/// "parent.key" (or "key" at the top).
inline std::string join_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

/// "a, b, c".
inline std::string list_text(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

/// The keys of a YAML map, in file order.
inline std::vector<std::string> map_keys(const YAML::Node& node) {
  std::vector<std::string> keys;
  for (const auto& entry : node) keys.push_back(entry.first.as<std::string>());
  return keys;
}

}  // namespace hfpc::io::config_text
