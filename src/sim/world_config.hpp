// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every parameter of the simulated world (issue 3), with units in the names and documented defaults.
// Plain data: a scenario fills it, validate() checks it, SimulatedRobot builds the world from it. The ranges
// validate() checks are the Bound constants next to each field; the scenario keys' declarations take the same ones
// (app/scenario_params_world.cpp), so a file and a C++ caller are refused alike.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model/arm_description.hpp"
#include "model/bound.hpp"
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
  static constexpr Bound kPosition{.lo = -1.0, .hi = 1.0, .unit = "m"};  ///< x_ws_m and y_ws_m
  static constexpr Bound kYaw{.lo = -3.1416, .hi = 3.1416, .unit = "rad"};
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
  static constexpr Bound kHeightOffset{.lo = -0.05, .hi = 0.05, .unit = "m"};
  static constexpr Bound kEdgeX{.lo = -1.0, .hi = 0.0, .unit = "m"};
  static constexpr Bound kFriction{.lo = 0.0, .hi = 2.0};
};

/// The soft palm: a light pad on a passive slide joint along the palm normal +x_ee (report §4.3.1).
struct PadConfig {
  /// false: the pad is welded to the hand (no extra dof; used by the inertia cross-check).
  bool compliant = true;
  double stiffness_N_m = 1500.0;
  double damping_N_s_m = 6.0;
  double mass_kg = 0.01;  ///< taken out of the hand's mass, so hand + pad = the URDF hand
  double half_thickness_m = 0.005;
  double half_width_m = 0.03;    ///< along y_ee
  double half_length_m = 0.045;  ///< along z_ee (the hand's long axis)
  double travel_m = 0.02;        ///< compression stop
  double friction = 1.0;
  static constexpr Bound kStiffness{.lo = 50.0, .hi = 1e5, .unit = "N/m"};
  static constexpr Bound kDamping{.lo = 0.0, .hi = 1000.0, .unit = "N s/m"};
  static constexpr Bound kMass{.lo = 0.001, .hi = 0.1, .hi_open = true, .unit = "kg"};
  static constexpr Bound kFriction{.lo = 0.0, .hi = 3.0};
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
  static constexpr Bound kSpringStiffness{.lo = 1.0, .hi = 1e5, .unit = "N/m"};
  static constexpr Bound kSpringPreload{.lo = 0.0, .hi = 50.0, .unit = "N"};
  static constexpr Bound kTravel{.lo = 0.0005, .hi = 0.05, .unit = "m"};
  static constexpr Bound kFriction{.lo = 0.0, .hi = 3.0};
};

struct BananaConfig {
  TablePose pose;
  double mass_kg = 0.15;
  double length_m = 0.18;  ///< chord of the arc
  double radius_m = 0.018;
  double curvature_sag_m = 0.03;  ///< height of the arc above its chord (in the table plane)
  double friction = 0.8;
  static constexpr Bound kMass{.lo = 0.001, .hi = 5.0, .unit = "kg"};
  static constexpr Bound kLength{.lo = 0.02, .hi = 0.5, .unit = "m"};
  static constexpr Bound kRadius{.lo = 0.003, .hi = 0.1, .unit = "m"};
  static constexpr Bound kFriction{.lo = 0.0, .hi = 3.0};
};

struct RulerConfig {
  TablePose pose = {-0.08, 0.0, 0.0};  ///< spans x_ws -0.23..0.07: a 15 cm drag to -x_ws makes it stick out
  double mass_kg = 0.03;
  double length_m = 0.30;
  double width_m = 0.03;
  double thickness_m = 0.003;
  double friction = 0.5;
  static constexpr Bound kMass{.lo = 0.001, .hi = 5.0, .unit = "kg"};
  static constexpr Bound kLength{.lo = 0.02, .hi = 1.0, .unit = "m"};
  static constexpr Bound kWidth{.lo = 0.005, .hi = 0.2, .unit = "m"};
  static constexpr Bound kThickness{.lo = 0.0005, .hi = 0.05, .unit = "m"};
  static constexpr Bound kFriction{.lo = 0.0, .hi = 3.0};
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
  static constexpr Bound kForceNoiseSigma{.lo = 0.0, .hi = 10.0, .unit = "N"};   ///< each axis
  static constexpr Bound kTorqueNoiseSigma{.lo = 0.0, .hi = 1.0, .unit = "Nm"};  ///< each axis
  static constexpr Bound kFilterCutoff{.lo = 0.0, .hi = 500.0, .unit = "Hz"};    ///< 0: off
  static constexpr Bound kForceDrift{.lo = 0.0, .hi = 1.0, .unit = "N/sqrt(s)"};
  static constexpr Bound kLatency{.lo = 0.0, .hi = 0.01, .unit = "s"};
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
  static constexpr Bound kJointCoulomb{.lo = 0.0, .hi = 20.0, .unit = "Nm"};        ///< each joint
  static constexpr Bound kJointViscous{.lo = 0.0, .hi = 20.0, .unit = "Nm s/rad"};  ///< each joint
  static constexpr Bound kJointFrictionScale{.lo = 0.0, .hi = 10.0, .unit = "x both friction vectors"};
  static constexpr Bound kStictionFactor{.lo = 1.0, .hi = 3.0, .unit = "x Coulomb"};
  static constexpr Bound kStictionVelocity{.lo = 1e-4, .hi = 1.0, .unit = "rad/s"};
  static constexpr Bound kKrcPayloadError{.lo = -0.5, .hi = 0.5, .unit = "kg"};
  static constexpr Bound kCommandDelayCycles{.lo = 0.0, .hi = kMaxCommandDelayCycles};
  static constexpr Bound kTorqueTimeConstant{.lo = 0.0, .hi = 0.05, .unit = "s"};
  static constexpr Bound kTimestampJitter{.lo = 0.0, .hi = 0.001, .unit = "s"};  ///< also <= control period / 4
  static constexpr Bound kLostDatagramProbability{.lo = 0.0, .hi = 0.5};
  static constexpr Bound kJointPositionResolution{.lo = 0.0, .hi = 1e-3, .unit = "rad"};
  static constexpr Bound kJointTorqueNoiseSigma{.lo = 0.0, .hi = 5.0, .unit = "Nm"};
  static constexpr Bound kJointTorqueOffset{.lo = -5.0, .hi = 5.0, .unit = "Nm"};
};

/// The world may differ from what the controller (and the KRC) believe.
struct MismatchConfig {
  /// Scales mass and rotational inertia of links 1..7 (arm bodies) in the true world.
  double link_mass_scale = 1.0;
  /// True hand (payload past S) mass; < 0 means "as in the URDF".
  double payload_mass_kg = -1.0;
  /// True hand CoM in {s}, used only when payload_mass_kg >= 0.
  Vector3 payload_com_s_m = Vector3(0.0032, 0.0028, 0.112);
  static constexpr Bound kLinkMassScale{.lo = 0.5, .hi = 2.0};
  /// Also -1 exactly, or above the pad's mass.
  static constexpr Bound kPayloadMass{.lo = -1.0, .hi = 5.0, .unit = "kg (-1: as in the URDF)"};
  static constexpr Bound kPayloadCom{.lo = -0.5, .hi = 0.5, .unit = "m"};  ///< each axis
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
  static constexpr Bound kPhysicsTimestep{.lo = 1e-4, .hi = 0.002, .unit = "s"};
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
  static constexpr Bound kContactTimeconst{.lo = 1e-4, .hi = 0.1, .unit = "s"};  ///< also >= 2 physics steps
  static constexpr Bound kContactDampratio{.lo = 0.1, .hi = 10.0};
  static constexpr Bound kContactSolimp{.lo = 0.0, .hi = 0.9999, .lo_open = true};  ///< dmin, and dmax >= dmin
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
