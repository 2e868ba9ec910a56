// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the scenario loader (app::load_scenario) on arbitrary file contents.
#include <cstddef>
#include <cstdint>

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = hfpc::fuzz::write_input_file(data, size, "scenario", ".yaml");
  hfpc::fuzz::expect_only<hfpc::io::ConfigError>([&] { hfpc::app::load_scenario(path, {}, robot_model()); });
  return 0;
}
