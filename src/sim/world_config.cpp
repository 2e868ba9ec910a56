// SPDX-License-Identifier: Apache-2.0
#include "sim/world_config.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "model/enum_names.hpp"
#include "model/require.hpp"

namespace hfpc::sim {
namespace {

constexpr Require require{"sim::WorldConfig"};
constexpr std::array<EnumName<ObjectKind>, 4> kObjectKindNames{{{ObjectKind::none, "none"},
                                                                {ObjectKind::button, "button"},
                                                                {ObjectKind::banana, "banana"},
                                                                {ObjectKind::ruler, "ruler"}}};
constexpr std::array<EnumName<PlantProfile>, 2> kPlantProfileNames{
    {{PlantProfile::realistic, "realistic"}, {PlantProfile::ideal, "ideal"}}};
void positive(const std::string& name, double value) {
  require(std::isfinite(value) && value > 0.0, name, "finite and > 0", value);
}
void non_negative(const std::string& name, double value) {
  require(std::isfinite(value) && value >= 0.0, name, "finite and >= 0", value);
}
void finite(const std::string& name, double value) { require(std::isfinite(value), name, "finite", value); }
void finite3(const std::string& name, const Vector3& v) {
  for (int i = 0; i < 3; ++i) finite(name + "[" + std::to_string(i) + "]", v[i]);
}
template <int N>
void each_within(const Bound& bound, const std::string& name, const Eigen::Matrix<double, N, 1>& v) {
  for (int i = 0; i < N; ++i) require(bound, name + "[" + std::to_string(i) + "]", v[i]);
}
void pose(const std::string& name, const TablePose& p) {
  require(TablePose::kPosition, name + ".x_ws_m", p.x_ws_m);
  require(TablePose::kPosition, name + ".y_ws_m", p.y_ws_m);
  require(TablePose::kYaw, name + ".yaw_rad", p.yaw_rad);
}

}  // namespace

ObjectKind object_kind_from_string(const std::string& name) {
  return enum_from_name(kObjectKindNames, name, "sim::WorldConfig", "object");
}

const char* to_string(ObjectKind kind) { return enum_name(kObjectKindNames, kind); }

PlantProfile plant_profile_from_string(const std::string& name) {
  return enum_from_name(kPlantProfileNames, name, "sim::WorldConfig", "plant.profile");
}

const char* to_string(PlantProfile profile) { return enum_name(kPlantProfileNames, profile, "realistic"); }

WorldConfig WorldConfig::effective() const {
  WorldConfig out = *this;
  out.plant.joint_coulomb_Nm *= plant.joint_friction_scale;
  out.plant.joint_viscous_Nms_per_rad *= plant.joint_friction_scale;
  out.plant.joint_friction_scale = 1.0;
  if (plant.profile == PlantProfile::realistic) return out;
  PlantConfig& p = out.plant;
  p.inertials_urdf_path.clear();
  p.joint_coulomb_Nm.setZero();
  p.joint_viscous_Nms_per_rad.setZero();
  p.stiction_factor = 1.0;
  p.krc_payload_error_kg = 0.0;
  p.command_delay_cycles = 0;
  p.torque_time_constant_s = 0.0;
  p.timestamp_jitter_s = 0.0;
  p.lost_datagram_probability = 0.0;
  p.joint_position_resolution_rad = kIdealJointResolution_rad;
  p.joint_torque_noise_sigma_Nm = 0.0;
  p.joint_torque_offset_Nm = 0.0;
  out.ft.sample_rate_Hz = 0.0;
  out.ft.latency_s = 0.0;
  out.ft.force_drift_N_per_sqrt_s = 0.0;
  out.ft.torque_drift_Nm_per_sqrt_s = 0.0;
  return out;
}

std::string WorldConfig::resolved_softhand_path() const {
  const std::filesystem::path hand = softhand_path;
  if (hand.empty() || hand.is_absolute()) return hand.string();
  return (std::filesystem::path(urdf_path).parent_path() / hand).string();
}

int WorldConfig::substeps() const { return static_cast<int>(std::lround(control_period_s / physics_timestep_s)); }

namespace {

void validate_plant(const PlantConfig& plant, double control_period_s) {
  using P = PlantConfig;
  each_within(P::kJointCoulomb, "plant.joint_coulomb_Nm", plant.joint_coulomb_Nm);
  require(P::kJointFrictionScale, "plant.joint_friction_scale", plant.joint_friction_scale);
  each_within(P::kJointViscous, "plant.joint_viscous_Nms_per_rad", plant.joint_viscous_Nms_per_rad);
  require(P::kStictionFactor, "plant.stiction_factor", plant.stiction_factor);
  require(P::kStictionVelocity, "plant.stiction_velocity_rad_s", plant.stiction_velocity_rad_s);
  require(P::kKrcPayloadError, "plant.krc_payload_error_kg", plant.krc_payload_error_kg);
  require(P::kCommandDelayCycles, "plant.command_delay_cycles", plant.command_delay_cycles);
  require(P::kTorqueTimeConstant, "plant.torque_time_constant_s", plant.torque_time_constant_s);
  require(P::kTimestampJitter, "plant.timestamp_jitter_s", plant.timestamp_jitter_s);
  require(plant.timestamp_jitter_s <= 0.25 * control_period_s, "plant.timestamp_jitter_s",
          "at most control_period_s / 4", plant.timestamp_jitter_s);
  require(P::kLostDatagramProbability, "plant.lost_datagram_probability", plant.lost_datagram_probability);
  require(P::kJointPositionResolution, "plant.joint_position_resolution_rad", plant.joint_position_resolution_rad);
  require(P::kJointTorqueNoiseSigma, "plant.joint_torque_noise_sigma_Nm", plant.joint_torque_noise_sigma_Nm);
  require(P::kJointTorqueOffset, "plant.joint_torque_offset_Nm", plant.joint_torque_offset_Nm);
}

void validate_table_and_pad(const TableConfig& table, const PadConfig& pad) {
  finite3("table.p_ws_b_m", table.p_ws_b_m);
  require(TableConfig::kHeightOffset, "table.height_offset_m", table.height_offset_m);
  require(TableConfig::kEdgeX, "table.edge_x_ws_m", table.edge_x_ws_m);
  require(table.p_ws_b_m.x() + table.edge_x_ws_m < table.robot_side_x_b_m, "table.edge_x_ws_m",
          "the edge (in {b}) below table.robot_side_x_b_m", table.edge_x_ws_m);
  require(std::isfinite(table.robot_side_x_b_m) && table.robot_side_x_b_m <= -0.12, "table.robot_side_x_b_m",
          "<= -0.12 m (clear of the robot base)", table.robot_side_x_b_m);
  positive("table.width_y_m", table.width_y_m);
  positive("table.thickness_m", table.thickness_m);
  require(TableConfig::kFriction, "table.friction", table.friction);

  require(PadConfig::kStiffness, "pad.stiffness_N_m", pad.stiffness_N_m);
  require(PadConfig::kDamping, "pad.damping_N_s_m", pad.damping_N_s_m);
  require(PadConfig::kMass, "pad.mass_kg", pad.mass_kg);
  positive("pad.half_thickness_m", pad.half_thickness_m);
  positive("pad.half_width_m", pad.half_width_m);
  positive("pad.half_length_m", pad.half_length_m);
  positive("pad.travel_m", pad.travel_m);
  require(PadConfig::kFriction, "pad.friction", pad.friction);
}

void validate_objects(const ButtonConfig& button, const BananaConfig& banana, const RulerConfig& ruler) {
  pose("button.pose", button.pose);
  positive("button.base_radius_m", button.base_radius_m);
  positive("button.base_height_m", button.base_height_m);
  positive("button.head_radius_m", button.head_radius_m);
  positive("button.head_height_m", button.head_height_m);
  positive("button.head_mass_kg", button.head_mass_kg);
  require(ButtonConfig::kSpringStiffness, "button.spring_stiffness_N_m", button.spring_stiffness_N_m);
  require(ButtonConfig::kSpringPreload, "button.spring_preload_N", button.spring_preload_N);
  non_negative("button.damping_N_s_m", button.damping_N_s_m);
  require(ButtonConfig::kTravel, "button.travel_m", button.travel_m);
  require(ButtonConfig::kFriction, "button.friction", button.friction);

  pose("banana.pose", banana.pose);
  require(BananaConfig::kMass, "banana.mass_kg", banana.mass_kg);
  require(BananaConfig::kLength, "banana.length_m", banana.length_m);
  require(BananaConfig::kRadius, "banana.radius_m", banana.radius_m);
  non_negative("banana.curvature_sag_m", banana.curvature_sag_m);
  require(BananaConfig::kFriction, "banana.friction", banana.friction);

  pose("ruler.pose", ruler.pose);
  require(RulerConfig::kMass, "ruler.mass_kg", ruler.mass_kg);
  require(RulerConfig::kLength, "ruler.length_m", ruler.length_m);
  require(RulerConfig::kWidth, "ruler.width_m", ruler.width_m);
  require(RulerConfig::kThickness, "ruler.thickness_m", ruler.thickness_m);
  require(RulerConfig::kFriction, "ruler.friction", ruler.friction);
}

void validate_ft(const FtSensorConfig& ft, double physics_timestep_s) {
  each_within(FtSensorConfig::kForceNoiseSigma, "ft.force_noise_sigma_N", ft.force_noise_sigma_N);
  each_within(FtSensorConfig::kTorqueNoiseSigma, "ft.torque_noise_sigma_Nm", ft.torque_noise_sigma_Nm);
  require(FtSensorConfig::kFilterCutoff, "ft.filter_cutoff_Hz", ft.filter_cutoff_Hz);
  require(ft.filter_cutoff_Hz < 0.25 / physics_timestep_s, "ft.filter_cutoff_Hz", "below a quarter of the physics rate",
          ft.filter_cutoff_Hz);
  for (int i = 0; i < 3; ++i) {
    positive("ft.force_resolution_N[" + std::to_string(i) + "]", ft.force_resolution_N[i]);
    positive("ft.torque_resolution_Nm[" + std::to_string(i) + "]", ft.torque_resolution_Nm[i]);
  }
  require(FtSensorConfig::kForceDrift, "ft.force_drift_N_per_sqrt_s", ft.force_drift_N_per_sqrt_s);
  non_negative("ft.torque_drift_Nm_per_sqrt_s", ft.torque_drift_Nm_per_sqrt_s);
  require(std::isfinite(ft.sample_rate_Hz) && ft.sample_rate_Hz <= 1.0 / physics_timestep_s, "ft.sample_rate_Hz",
          "finite and at most the physics rate (<= 0: every physics step)", ft.sample_rate_Hz);
  require(FtSensorConfig::kLatency, "ft.latency_s", ft.latency_s);
  require(ft.latency_s <= FtSensorConfig::kMaxLatencySteps * physics_timestep_s, "ft.latency_s",
          "at most 127 physics steps", ft.latency_s);
}

}  // namespace

void WorldConfig::validate() const {
  // The ranges are the Bound constants of world_config.hpp, which the scenario declarations take too; the
  // rules between fields follow each.
  require(kPhysicsTimestep, "physics_timestep_s", physics_timestep_s);
  require(std::isfinite(control_period_s) && control_period_s >= physics_timestep_s && control_period_s <= 0.1,
          "control_period_s", "[physics_timestep_s, 0.1] s", control_period_s);
  const double ratio = control_period_s / physics_timestep_s;
  require(link_geometry || !self_collision, "self_collision", "false without link_geometry (nothing to collide)", 1.0);
  require(std::abs(ratio - std::round(ratio)) < 1e-9 * ratio, "control_period_s",
          "a whole multiple of physics_timestep_s", control_period_s);
  validate_plant(plant, control_period_s);
  validate_table_and_pad(table, pad);
  validate_objects(button, banana, ruler);
  validate_ft(ft, physics_timestep_s);

  require(MismatchConfig::kLinkMassScale, "mismatch.link_mass_scale", mismatch.link_mass_scale);
  require(MismatchConfig::kPayloadMass, "mismatch.payload_mass_kg", mismatch.payload_mass_kg);
  require(mismatch.payload_mass_kg < 0.0 ? mismatch.payload_mass_kg == -1.0 : mismatch.payload_mass_kg > pad.mass_kg,
          "mismatch.payload_mass_kg", "-1 (as the URDF) or > pad.mass_kg", mismatch.payload_mass_kg);
  each_within(MismatchConfig::kPayloadCom, "mismatch.payload_com_s_m", mismatch.payload_com_s_m);

  faults.validate(control_period_s);

  require(kContactTimeconst, "contact_timeconst_s", contact_timeconst_s);
  require(contact_timeconst_s >= 2.0 * physics_timestep_s, "contact_timeconst_s", ">= 2 physics steps",
          contact_timeconst_s);
  require(kContactDampratio, "contact_dampratio", contact_dampratio);
  require(kContactSolimp, "contact_solimp_dmin", contact_solimp_dmin);
  require(kContactSolimp, "contact_solimp_dmax", contact_solimp_dmax);
  require(contact_solimp_dmax >= contact_solimp_dmin, "contact_solimp_dmax", ">= contact_solimp_dmin",
          contact_solimp_dmax);
}

}  // namespace hfpc::sim
