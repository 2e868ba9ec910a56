// SPDX-License-Identifier: Apache-2.0
#pragma once
// What one cycle of the robot interface carries (KUKA FRI 1.0 (friComm.h), joint-impedance mode with K = 0,
// D = 0): the measurement the controller may use and the command it sends back. Real robot and simulator alike.
//
// Wrench sign conventions used throughout hfpc (report sections 3.1 and 4):
//  - ft_raw_s, the sensor reading: the wrench the hand (tool side) exerts on the sensor, reference point S, axes
//    {s}, plus the software offset of the last bias command (report 4.2: f_m = -f_s + f_sw_off). A still hand
//    hanging in free space before any bias reads f = m g_s (its weight, in sensor axes).
//  - the compensated contact wrench (sensing layer): what the environment exerts on the hand, f_c (report eq. 19),
//    at S in {s}. Pressing the palm down on a table gives f_c pointing up, +z_ws.
//  - w_S of report eqs. 9 and 18: what the hand exerts on the environment, w_S = -[f_c; tau_c at S], base axes.
//  - force set points are magnitudes pressed onto the surface (positive = pushing down); inside the controller the
//    report's F_z,ws (hand on environment along z_ws) is then -setpoint.
#include <cstdint>
#include <limits>

#include "model/types.hpp"

namespace hfpc {

/// Sent by the robot every cycle: only what a real LWR4+ with an ATI Mini45 gives.
struct RobotMeasurement {
  std::uint64_t cycle = 0;                       ///< cycle counter (sendSeqCount)
  double time_s = 0.0;                           ///< time stamp of the measurement
  JointVector q_msr_rad = JointVector::Zero();   ///< measured joint positions (encoder-quantised)
  JointVector tau_msr_Nm = JointVector::Zero();  ///< measured joint torques
  Wrench ft_raw_s = Wrench::Zero();              ///< raw F/T reading [f; tau] in the sensor frame {s}, N and Nm
  /// The mean of the F/T records the sensor delivered during the last cycle (ft_raw_s is the last of them), same
  /// frame and units: a boxcar over the cycle against what the stream carries above half the control rate. NaN
  /// where the robot interface does not provide it; ft_raw_s when one record or none arrived.
  Wrench ft_cycle_mean_s = Wrench::Constant(std::numeric_limits<double>::quiet_NaN());
  bool torque_saturated = false;  ///< the last command was clipped at a joint torque limit
  bool joint_limit_hit = false;   ///< a joint sits on its hard stop
  /// The robot applies the commanded torque (FRI: command mode with link quality >= BAD); the simulator always.
  bool torque_accepted = true;
  /// The hand's motor (Pisa/IIT SoftHand, one motor): its position as closure, 0 open .. 1 closed (the free
  /// hand's full closure), and its torque. Both 0 on a hand without a motor.
  double hand_closure = 0.0;
  double hand_motor_torque_Nm = 0.0;
};

/// Sent back by the controller: the additional joint torque tau_FRI (gravity is compensated by the robot).
struct RobotCommand {
  JointVector tau_add_Nm = JointVector::Zero();
  /// The hand motor's position reference, 0 open .. 1 closed; the hand rate-limits it and limits its current.
  double hand_closure = 0.0;
};

}  // namespace hfpc
