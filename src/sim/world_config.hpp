// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every parameter of the simulated world (issue 3), with units in the names and documented defaults.
// Plain data: a scenario fills it, validate() checks it, SimulatedRobot builds the world from it.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model/arm_description.hpp"
#include "model/types.hpp"
#include "sim/fault_injection.hpp"

namespace hfpc::sim {

enum class ObjectKind { none, button, banana, ruler };

/// Parse "none" | "button" | "banana" | "ruler"; throws std::invalid_argument naming the allowed values.
ObjectKind object_kind_from_string(const std::string& name);
const char* to_string(ObjectKind kind);

/// Planar pose of an object on the table, in {ws}: position of its base/centre on the table top, yaw about z_ws.
struct TablePose {
  double x_ws_m = 0.0;
  double y_ws_m = 0.0;
  double yaw_rad = 0.0;
};

struct TableConfig {
  /// The table frame {ws} as the controller believes it: origin p_ws in {b}; the believed top is z_ws = 0.
  Vector3 p_ws_b_m = Vector3(-0.7, 0.0, 0.075);
  /// True top height minus believed top height (model mismatch), m.
  double height_offset_m = 0.0;
  /// The far straight edge (parallel to y), as an x coordinate in {ws}; objects dragged past it stick out.
  double edge_x_ws_m = -0.25;
  /// The robot-side end of the top, as an x coordinate in {b} (keep it clear of the base).
  double robot_side_x_b_m = -0.2;
  double width_y_m = 1.2;
  double thickness_m = 0.04;
  double friction = 0.6;
};

/// The soft palm: a light pad on a passive slide joint along the palm normal +x_ee (report §4.3.1).
struct PadConfig {
  /// false: the pad is welded to the hand (no extra dof; used by the inertia cross-check).
  bool compliant = true;
  double stiffness_N_m = 1500.0;
  double damping_N_s_m = 6.0;
  double mass_kg = 0.01;  ///< taken out of the hand's mass, so hand + pad = the URDF hand
  /// mass_kg must stay below this (the scenario declaration's bound too: app/scenario_params.cpp).
  static constexpr double kMaxMass_kg = 0.1;
  double half_thickness_m = 0.005;
  double half_width_m = 0.03;    ///< along y_ee
  double half_length_m = 0.045;  ///< along z_ee (the hand's long axis)
  double travel_m = 0.02;        ///< compression stop
  double friction = 1.0;
};

struct ButtonConfig {
  TablePose pose;
  double base_radius_m = 0.035;
  double base_height_m = 0.04;
  double head_radius_m = 0.025;
  double head_height_m = 0.015;
  double head_mass_kg = 0.02;
  double spring_stiffness_N_m = 300.0;
  double spring_preload_N = 1.0;
  double damping_N_s_m = 2.0;
  double travel_m = 0.006;
  double friction = 1.0;
};

struct BananaConfig {
  TablePose pose;
  double mass_kg = 0.15;
  double length_m = 0.18;  ///< chord of the arc
  double radius_m = 0.018;
  double curvature_sag_m = 0.03;  ///< height of the arc above its chord (in the table plane)
  double friction = 0.8;
};

struct RulerConfig {
  TablePose pose = {-0.08, 0.0, 0.0};  ///< spans x_ws -0.23..0.07: a 15 cm drag to -x_ws makes it stick out
  double mass_kg = 0.03;
  double length_m = 0.30;
  double width_m = 0.03;
  double thickness_m = 0.003;
  double friction = 0.5;
};

/// ATI Mini45 SI-145-5 (datasheet). Noise on raw samples at the physics rate, then the built-in filter.
struct FtSensorConfig {
  Vector3 force_noise_sigma_N = Vector3(0.02, 0.02, 0.05);
  Vector3 torque_noise_sigma_Nm = Vector3(0.0005, 0.0005, 0.0003);
  /// Built-in low-pass: 2nd-order Butterworth at the physics rate; <= 0 disables it.
  double filter_cutoff_Hz = 8.0;
  /// Quantise the output to the SI-145-5 resolution (1/16 N, 1/752 Nm, 1/1504 Nm). Off by default: it hides
  /// errors below 0.03 N (half the SI-145-5 force resolution).
  bool quantise = false;
  Vector3 force_resolution_N = Vector3::Constant(1.0 / 16.0);
  Vector3 torque_resolution_Nm = Vector3(1.0 / 752.0, 1.0 / 752.0, 1.0 / 1504.0);
  /// Slow zero drift, a random walk: standard deviation growth per sqrt(second).
  double force_drift_N_per_sqrt_s = 0.0;
  double torque_drift_Nm_per_sqrt_s = 0.0;
  /// The stream as the controller receives it (a Net F/T box over UDP): the filtered output sampled at this
  /// rate and held between samples; <= 0: every physics step (no hold).
  double sample_rate_Hz = 0.0;
  /// Transport latency of each sample, s (a whole number of physics steps, rounded).
  double latency_s = 0.0;
  static constexpr int kMaxLatencySteps = 127;
};

/// How the simulated arm differs from a perfect twin of the controller's model (docs/sim.md lists every effect
/// with its default, range and source). `realistic` applies the values below; `ideal` switches every one off.
enum class PlantProfile { ideal, realistic };
PlantProfile plant_profile_from_string(const std::string& name);
const char* to_string(PlantProfile profile);

struct PlantConfig {
  PlantProfile profile = PlantProfile::realistic;
  /// URDF of the plant's inertials and of the KRC's own dynamic model (a relative path is taken from the folder
  /// of the controller's URDF; model::ArmDescription::plant_urdf_path); empty: the controller's URDF.
  std::string inertials_urdf_path;
  /// Residual joint friction after the KRC's own friction compensation: Coulomb (Nm) and viscous (Nm s/rad),
  /// acting against the joint motion on the torque the robot applies.
  JointVector joint_coulomb_Nm = (JointVector() << 0.5, 0.5, 0.4, 0.4, 0.3, 0.2, 0.2).finished();
  JointVector joint_viscous_Nms_per_rad = JointVector::Constant(0.3);
  /// Scales joint_coulomb_Nm and joint_viscous_Nms_per_rad on every joint (one key for a sweep to draw).
  double joint_friction_scale = 1.0;
  /// Stiction: the break-away torque is stiction_factor x Coulomb at rest, blending to Coulomb above
  /// stiction_velocity_rad_s (exp(-(v / v_s)^2)).
  double stiction_factor = 1.2;
  double stiction_velocity_rad_s = 0.01;
  /// The hand really is this much heavier than the load data the KRC compensates (kg).
  double krc_payload_error_kg = 0.065;
  /// FRI transport: the command answering the measurement of cycle k acts from cycle k + delay.
  int command_delay_cycles = 1;
  /// Inner joint-torque loop: first-order lag of the applied torque, s; 0: none.
  double torque_time_constant_s = 0.001;
  /// Time stamp jitter (uniform in +-jitter) and lost command datagrams (the robot keeps the last command).
  double timestamp_jitter_s = 1e-4;
  double lost_datagram_probability = 1e-3;
  /// Joint position quantum of q_msr, rad.
  double joint_position_resolution_rad = 1e-5;
  /// Measured joint torque: Gaussian noise and a constant offset per joint (alternating sign), Nm.
  double joint_torque_noise_sigma_Nm = 0.05;
  double joint_torque_offset_Nm = 0.1;
  static constexpr int kMaxCommandDelayCycles = 5;
};

/// The world may differ from what the controller (and the KRC) believe.
struct MismatchConfig {
  /// Scales mass and rotational inertia of links 1..7 (arm bodies) in the true world.
  double link_mass_scale = 1.0;
  /// True hand (payload past S) mass; < 0 means "as in the URDF".
  double payload_mass_kg = -1.0;
  /// True hand CoM in {s}, used only when payload_mass_kg >= 0.
  Vector3 payload_com_s_m = Vector3(0.0032, 0.0028, 0.112);
};

struct WorldConfig {
  /// The arm's URDF (model::ArmDescription::urdf_path; no default: every arm has its own); a relative path is
  /// resolved by the caller's cwd.
  std::string urdf_path;
  /// The SoftHand's fingers (models/softhand.xml, sim/softhand.hpp) at the palm, a relative path taken from the
  /// URDF's folder; "": the rigid hand without fingers (the hand body and its pad only, as before issue 12).
  std::string softhand_path;
  /// softhand_path as a file name ("" when there are no fingers).
  std::string resolved_softhand_path() const;
  double physics_timestep_s = 0.001;
  /// The longest physics step validate() accepts (the scenario declaration's bound too: app/scenario_params.cpp).
  static constexpr double kMaxPhysicsTimestep_s = 0.002;
  double control_period_s = 0.003;  ///< must be a whole multiple of the physics step
  std::uint64_t seed = 1;
  /// The arm behind FRI (friction, the KRC's own model and load data, timing, joint sensing).
  PlantConfig plant;
  TableConfig table;
  PadConfig pad;
  ObjectKind object = ObjectKind::none;
  ButtonConfig button;
  BananaConfig banana;
  RulerConfig ruler;
  FtSensorConfig ft;
  MismatchConfig mismatch;
  /// Injected faults (issue 7), all off by default.
  FaultConfig faults;
  /// Contact softness of table and objects (MuJoCo solref time constant and damping ratio; solimp dmin dmax).
  double contact_timeconst_s = 0.004;
  double contact_dampratio = 1.0;
  double contact_solimp_dmin = 0.95;
  double contact_solimp_dmax = 0.99;
  /// Collisions between non-adjacent arm bodies (links, wrist, sensor, hand); the arm always collides with the
  /// table and the objects. Off here (the unit tests' worlds); the scenarios switch it on (docs/sim.md: about 1 %
  /// of a run).
  bool self_collision = false;
  /// The arm's collision capsules (issue 17). false: the arm is visual only, as before issue 17, and the link
  /// clearance reads kLinkClearanceRange_m; bench/sim times both side by side.
  bool link_geometry = true;
  /// The arm (an arm file's fields, model::ArmDescription): the frames of the sensor centre S (the hand body
  /// starts there) and of the palm centre E, the pose at construction, the collision capsules (none by default),
  /// the body pairs that are no self-collision contacts, and the drawing.
  std::string sensor_frame = model::kDefaultSensorFrame;
  std::string contact_frame = model::kDefaultContactFrame;
  JointVector home_q_rad = JointVector::Zero();
  model::LinkCapsules link_capsules{};
  std::vector<std::pair<std::string, std::string>> self_collision_exclude;
  model::ArmVisual visual;
  /// Number of physics steps per control cycle (valid after validate()).
  int substeps() const;
  /// The world as simulated: with plant.profile ideal every plant effect off, the F/T stream delivered at every
  /// physics step without latency or drift, q quantised at kIdealJointResolution_rad (a perfect twin).
  WorldConfig effective() const;
  static constexpr double kIdealJointResolution_rad = 1e-6;
  /// Throws std::invalid_argument naming the parameter and its allowed range.
  void validate() const;
};

}  // namespace hfpc::sim
