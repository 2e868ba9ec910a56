// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot and hand descriptions the tests and benchmarks use, named once.
#include <string>

#include "model/robot_model.hpp"

namespace hfpc::test {

/// The LWR4+ URDF of the source tree.
inline std::string lwr_urdf_path() { return std::string(HFPC_SOURCE_DIR) + "/models/lwr4plus.urdf"; }

/// The model parsed from it, once per process.
inline const model::RobotModel& lwr_model() {
  static const model::RobotModel model = model::RobotModel::from_urdf_file(lwr_urdf_path());
  return model;
}

/// The Pisa/IIT SoftHand description of the source tree.
inline std::string softhand_path() { return std::string(HFPC_SOURCE_DIR) + "/models/softhand.xml"; }

}  // namespace hfpc::test
