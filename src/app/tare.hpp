// SPDX-License-Identifier: Apache-2.0
#pragma once
// The F/T tare before a task whose payload comes from a calibration file: with the hand still and free, the
// offsets are the mean reading minus the payload's own weight terms (report 4.2, 4.3).
#include "control/approach_controller.hpp"
#include "model/robot_interface.hpp"
#include "model/robot_model.hpp"
#include "sensing/payload.hpp"

namespace hfpc::app {

inline constexpr int kTareSamples = 100;

/// Holds the present configuration under the approach controller for kTareSamples cycles through the control loop
/// and returns payload with its force and torque offsets replaced by the tared ones.
sensing::PayloadParameters tare_payload_offsets(RobotInterface& robot, const model::RobotModel& model,
                                                const control::ApproachControllerConfig& approach,
                                                const std::string& sensor_frame, sensing::PayloadParameters payload);

}  // namespace hfpc::app
