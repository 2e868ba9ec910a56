// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulated world put into a state recorded in log.csv, for re-rendering a finished run (`hfpc replay`): the arm's
// joint positions, the object's pose on the table, the button's travel and the pad's compression. Positions only;
// the hand's fingers (not logged) stay open. Configuration-time tool; not for the control loop.
#include <optional>

#include "model/types.hpp"
#include "sim/simulated_robot.hpp"

namespace hfpc::sim {

/// The object as log.csv has it: position in {ws} and the yaw of its x axis about z_ws.
struct LoggedObjectPose {
  Vector3 p_ws_m = Vector3::Zero();
  double yaw_rad = 0.0;
};

struct LoggedState {
  JointVector q_rad = JointVector::Zero();
  std::optional<LoggedObjectPose> object;  ///< unset: the object stays where the world puts it
  double button_travel_m = 0.0;
  double pad_compression_m = 0.0;
};

/// Resets robot to state.q_rad (SimulatedRobot::reset), places the object, the button and the pad, and runs
/// mj_forward so that positions and contacts are those of the state. The object is taken as lying flat (its
/// roll and pitch are not logged).
void show_logged_state(SimulatedRobot& robot, const LoggedState& state);

/// The world position of the palm site E (where a following camera looks).
Vector3 palm_position_world_m(const SimulatedRobot& robot);

}  // namespace hfpc::sim
