// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot and hand descriptions the tests and benchmarks use, named once.
#include <string>
#include <utility>
#include <vector>

#include "model/arm_description.hpp"
#include "model/collision_geometry.hpp"
#include "model/robot_model.hpp"

namespace hfpc::test {

/// The LWR4+ URDF of the source tree.
inline std::string lwr_urdf_path() { return std::string(HFPC_SOURCE_DIR) + "/models/lwr4plus.urdf"; }
/// Its identified inertials, the simulated arm's (arms/lwr4plus.yaml: plant_urdf).
inline std::string lwr_plant_urdf_path() { return std::string(HFPC_SOURCE_DIR) + "/models/lwr4plus_identified.urdf"; }
/// A seed of sim::palm_down_configuration that converges for palm-down poses over the table near {ws} (x_ws, y_ws
/// within about +-0.15 m, z_ws up to 0.2 m) on the LWR4+: elbow up, wrist bent down. With yaw 0 the pose needs a6
/// near -2.5 rad (a6 = pi is out of range).
inline JointVector lwr_palm_down_seed() { return (JointVector() << 0.6, 1.3, -0.75, -1.8, 0.3, -1.2, -2.5).finished(); }
/// Its arm file.
inline std::string lwr_arm_path() { return std::string(HFPC_SOURCE_DIR) + "/arms/lwr4plus.yaml"; }

/// The Panda's URDF of the source tree (arms/panda.yaml).
inline std::string panda_urdf_path() { return std::string(HFPC_SOURCE_DIR) + "/models/panda.urdf"; }
inline const JointVector& panda_ready_q_rad() {
  static const JointVector q = (JointVector() << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785).finished();
  return q;
}

/// The model parsed from it, once per process.
inline const model::RobotModel& lwr_model() {
  static const model::RobotModel model = model::RobotModel::from_urdf_file(lwr_urdf_path());
  return model;
}

/// The LWR4+'s collision capsules and self-collision exclusions as arms/lwr4plus.yaml gives them, for the tests
/// that build a world or a supervisor without the arm file (tests/app/test_arm_file.cpp checks they agree).
inline const model::LinkCapsules& lwr_link_capsules() {
  using model::CapsuleRole;
  static const model::LinkCapsules capsules = {{
      {"link_1", "link_1", Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.06, 0.2), 0.07, CapsuleRole::arm},
      {"link_2", "link_2", Vector3(0.0, -0.06, 0.0), Vector3(0.0, 0.0, 0.2), 0.07, CapsuleRole::arm},
      {"link_3", "link_3", Vector3(0.0, 0.0, 0.0), Vector3(0.0, -0.06, 0.2), 0.07, CapsuleRole::arm},
      {"link_4", "link_4", Vector3(0.0, 0.06, 0.0), Vector3(0.0, 0.0, 0.2), 0.07, CapsuleRole::arm},
      {"link_5", "link_5", Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.04, 0.19), 0.07, CapsuleRole::arm},
      {"wrist", "link_6", Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.0, 0.038), 0.04, CapsuleRole::arm},
      {"flange", "link_7", Vector3(0.0, 0.0, -0.015), Vector3(0.0, 0.0, 0.015), 0.04, CapsuleRole::arm},
      {"ft_sensor", "ft_sensor", Vector3(0.0, 0.0, -0.0185), Vector3(0.0, 0.0, -0.0225), 0.0225, CapsuleRole::arm},
      {"hand", "ft_sensor", Vector3(0.0, 0.0, 0.035), Vector3(0.0, 0.0, 0.119), 0.035, CapsuleRole::hand},
  }};
  return capsules;
}
inline std::vector<std::pair<std::string, std::string>> lwr_self_collision_exclude() {
  return {{"link_5", "link_7"}, {"link_6", "ft_sensor"}};
}

/// The LWR4+'s calibration grid and its home as arms/lwr4plus.yaml gives them (calibration.*), for the tests that
/// plan a calibration without the arm file (tests/app/test_arm_file.cpp checks they agree).
inline const model::CalibrationPoseGrid& lwr_calibration_pose_grid() {
  static const model::CalibrationPoseGrid grid = [] {
    model::CalibrationPoseGrid g;
    g.home_q_rad << 0.0, 0.0, 0.0, 0.9, 0.0, -0.9, 0.0;  // upper arm vertical, the hand hanging free
    g.centre_rad.setZero();
    g.step_rad << 0.0, 0.0, 0.0, 0.3, 0.6, 0.3, 0.6;
    g.steps = {0, 0, 0, 4, 4, 6, 4};
    return g;
  }();
  return grid;
}

/// The Pisa/IIT SoftHand description of the source tree.
inline std::string softhand_path() { return std::string(HFPC_SOURCE_DIR) + "/models/softhand.xml"; }

}  // namespace hfpc::test
