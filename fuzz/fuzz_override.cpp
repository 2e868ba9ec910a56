// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: --set overrides (io::apply_override) on the shipped drag_ruler scenario, followed by the
// full scenario reader, so a value replaced with the wrong shape or type goes through every typed check.
// Input: one KEY=VALUE override per line.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "app/scenario.hpp"
#include "fuzz_support.hpp"
#include "io/config.hpp"
#include "model/robot_model.hpp"

namespace {

const hfpc::model::RobotModel& robot_model() {
  static const hfpc::model::RobotModel model =
      hfpc::model::RobotModel::from_urdf_file(HFPC_SOURCE_DIR "/models/lwr4plus.urdf");
  return model;
}

std::vector<std::string> split_lines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> overrides = split_lines(std::string_view(reinterpret_cast<const char*>(data), size));
  // The override parser alone, on a parsed document.
  hfpc::fuzz::expect_only<hfpc::io::ConfigError>([&] {
    hfpc::io::ConfigDocument doc = hfpc::io::load_config_file(HFPC_SOURCE_DIR "/scenarios/drag_ruler.yaml");
    hfpc::io::apply_overrides(doc, overrides);
  });
  // The same overrides through the scenario loader.
  hfpc::fuzz::expect_only<hfpc::io::ConfigError>(
      [&] { hfpc::app::load_scenario(HFPC_SOURCE_DIR "/scenarios/drag_ruler.yaml", overrides, robot_model()); });
  return 0;
}
