// SPDX-License-Identifier: Apache-2.0
#pragma once
// The MJCF text of the simulated world, generated from the parsed URDF (the one robot description) and a
// WorldConfig: arm bodies with hinge joints, the hand as its own body past the F/T site at S, the soft palm pad,
// the table, the selected object, lights and a named camera.
#include <string>

#include "model/robot_model.hpp"
#include "sim/world_config.hpp"

struct mjModel_;

namespace hfpc::sim {

/// Names used in the generated MJCF (bodies, joints, sites, sensors, camera).
namespace mjcf_names {
inline constexpr const char* hand_body = "hand_side";  ///< the body that starts at S: the hand side of the sensor
inline constexpr const char* ft_site = "ft_site";
inline constexpr const char* palm_site = "palm_centre";  ///< E
inline constexpr const char* pad_body = "palm_pad";
inline constexpr const char* pad_joint = "palm_pad_slide";
inline constexpr const char* pad_geom = "palm_pad";
inline constexpr const char* force_sensor = "ft_force";
inline constexpr const char* torque_sensor = "ft_torque";
inline constexpr const char* table_geom = "table_top";
inline constexpr const char* object_body = "object";
inline constexpr const char* button_joint = "button_slide";
inline constexpr const char* camera = "overview";
inline constexpr const char* grasp_camera = "grasp";       ///< beside the table's edge, aimed at the palm (issue 12)
inline constexpr const char* finger_prefix = "softhand_";  ///< every finger body, joint and geom
inline constexpr const char* hand_tendon = "softhand_synergy";
inline constexpr const char* hand_motor = "softhand_motor";
}  // namespace mjcf_names

/// How far out the link clearance (model::LinkCapsule::measured(), to the table, the objects and the button
/// housing) is measured, with MuJoCo's narrow-phase functions (mjCOLLISIONFUNC) at this margin once per control
/// cycle; clearances beyond it read as this value. 4 cm: the checks need clearances below 3-4 cm exactly.
inline constexpr double kLinkClearanceRange_m = 0.04;

/// Inertia of `total` with `part` removed (both in one frame): the inverse of model::combine.
model::BodyInertia subtract(const model::BodyInertia& total, const model::BodyInertia& part);

/// MJCF of the world; reads config.urdf_path. Throws std::runtime_error naming the file on URDF problems.
std::string build_world_mjcf(const WorldConfig& config);
/// The same scene (table, lights, camera) without robot and objects: a reference picture for render tests.
std::string build_empty_scene_mjcf(const WorldConfig& config);
/// Load MJCF text with mj_loadXML (through a temporary file); throws std::runtime_error with MuJoCo's message.
mjModel_* load_mjcf_string(const std::string& xml);

}  // namespace hfpc::sim
