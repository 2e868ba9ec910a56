// SPDX-License-Identifier: Apache-2.0
#include "app/model_check.hpp"

#include <iomanip>
#include <ostream>

#include "app/arm_file.hpp"
#include "app/data_dir.hpp"
#include "model/kinematics.hpp"
#include "model/zyz.hpp"

namespace hfpc::app {

int run_model_check(const std::filesystem::path& urdf, std::ostream& out) {
  // No --urdf: the default arm's description (app/data_dir.hpp).
  const std::filesystem::path urdf_path = urdf.empty() ? load_arm_file(default_arm_path()).arm.urdf_path : urdf;
  const model::RobotModel robot = model::RobotModel::from_urdf_file(urdf_path);
  model::RobotData data(robot);
  // Any URDF: the middle of every joint's range, a pose inside the limits of every arm.
  const JointVector q = 0.5 * (robot.limits().position_min_rad + robot.limits().position_max_rad);
  model::forward_kinematics(robot, data, q);
  out << std::fixed << std::setprecision(4);
  out << "robot description: " << robot.source() << "\n\njoints (limits: position rad, velocity rad/s, torque Nm)\n";
  const model::JointLimits& lim = robot.limits();
  for (int j = 0; j < kNumJoints; ++j)
    out << "  " << std::setw(10) << robot.joint_names()[static_cast<std::size_t>(j)] << "  [" << std::setw(8)
        << lim.position_min_rad[j] << ", " << std::setw(7) << lim.position_max_rad[j] << "]  " << std::setw(7)
        << lim.velocity_max_rad_s[j] << "  " << std::setw(7) << lim.torque_max_Nm[j] << "\n";
  out << "\nbodies (mass kg, CoM m in body frame)\n";
  double total = 0.0;
  for (int b = 0; b < kNumJoints; ++b) {
    const model::BodyInertia& in = robot.body_inertia(b);
    total += in.mass_kg;
    out << "  " << std::setw(8) << robot.body_names()[static_cast<std::size_t>(b)] << "  " << std::setw(7) << in.mass_kg
        << "  (" << in.com_m.transpose() << ")\n";
  }
  out << "  moving mass " << total << " kg\n";
  if (robot.has_frame(model::kDefaultSensorFrame)) {
    const model::BodyInertia hand = robot.inertia_past_frame(robot.frame_id(model::kDefaultSensorFrame));
    out << "  carried by the F/T sensor: " << hand.mass_kg << " kg, CoM (" << hand.com_m.transpose() << ") m in {s}\n";
  }
  out << "\nframes at q = [" << q.transpose() << "] rad (position m in {b}, ZYZ rad)\n";
  for (std::size_t f = 0; f < robot.frames().size(); ++f) {
    const Pose T = model::frame_pose(robot, data, static_cast<model::FrameId>(f));
    out << "  " << std::setw(10) << robot.frames()[f].name << "  p = (" << std::setw(7) << T.translation().transpose()
        << ")  zyz = (" << model::rotation_to_zyz(T.linear()).transpose() << ")\n";
  }
  out << "\njoint-space inertia B(q) (kg m^2)\n"
      << std::setprecision(5) << model::compute_mass_matrix(robot, data) << "\n";
  out << "\ngravity torques G(q) (Nm): " << std::setprecision(3) << model::compute_gravity(robot, data).transpose()
      << "\n";
  return 0;
}

}  // namespace hfpc::app
