#include "sim/world_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hfpc::sim {
namespace {

void require(bool ok, const std::string& name, const std::string& allowed, double value) {
  if (!ok) {
    std::ostringstream msg;
    msg << "sim::WorldConfig: " << name << " = " << value << " is invalid; allowed: " << allowed;
    throw std::invalid_argument(msg.str());
  }
}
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
void non_negative3(const std::string& name, const Vector3& v) {
  for (int i = 0; i < 3; ++i) non_negative(name + "[" + std::to_string(i) + "]", v[i]);
}
void pose(const std::string& name, const TablePose& p) {
  finite(name + ".x_ws_m", p.x_ws_m);
  finite(name + ".y_ws_m", p.y_ws_m);
  finite(name + ".yaw_rad", p.yaw_rad);
}

}  // namespace

ObjectKind object_kind_from_string(const std::string& name) {
  if (name == "none") return ObjectKind::none;
  if (name == "button") return ObjectKind::button;
  if (name == "banana") return ObjectKind::banana;
  if (name == "ruler") return ObjectKind::ruler;
  throw std::invalid_argument("sim::WorldConfig: object = \"" + name +
                              "\" is unknown; allowed: none, button, banana, ruler");
}

const char* to_string(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::none:
      return "none";
    case ObjectKind::button:
      return "button";
    case ObjectKind::banana:
      return "banana";
    case ObjectKind::ruler:
      return "ruler";
  }
  return "unknown";
}

int WorldConfig::substeps() const { return static_cast<int>(std::lround(control_period_s / physics_timestep_s)); }

void WorldConfig::validate() const {
  require(std::isfinite(physics_timestep_s) && physics_timestep_s >= 1e-5 && physics_timestep_s <= 0.002,
          "physics_timestep_s", "[1e-5, 0.002] s", physics_timestep_s);
  require(std::isfinite(control_period_s) && control_period_s >= physics_timestep_s && control_period_s <= 0.1,
          "control_period_s", "[physics_timestep_s, 0.1] s", control_period_s);
  const double ratio = control_period_s / physics_timestep_s;
  require(std::abs(ratio - std::round(ratio)) < 1e-9 * ratio, "control_period_s",
          "a whole multiple of physics_timestep_s", control_period_s);
  non_negative("encoder_resolution_rad", encoder_resolution_rad);

  finite3("table.p_ws_b_m", table.p_ws_b_m);
  finite("table.height_offset_m", table.height_offset_m);
  require(std::isfinite(table.edge_x_ws_m) && table.p_ws_b_m.x() + table.edge_x_ws_m < table.robot_side_x_b_m,
          "table.edge_x_ws_m", "finite, and the edge (in {b}) below table.robot_side_x_b_m", table.edge_x_ws_m);
  require(std::isfinite(table.robot_side_x_b_m) && table.robot_side_x_b_m <= -0.12, "table.robot_side_x_b_m",
          "<= -0.12 m (clear of the robot base)", table.robot_side_x_b_m);
  positive("table.width_y_m", table.width_y_m);
  positive("table.thickness_m", table.thickness_m);
  non_negative("table.friction", table.friction);

  positive("pad.stiffness_N_m", pad.stiffness_N_m);
  non_negative("pad.damping_N_s_m", pad.damping_N_s_m);
  require(std::isfinite(pad.mass_kg) && pad.mass_kg > 0.0 && pad.mass_kg < 0.1, "pad.mass_kg", "(0, 0.1) kg",
          pad.mass_kg);
  positive("pad.half_thickness_m", pad.half_thickness_m);
  positive("pad.half_width_m", pad.half_width_m);
  positive("pad.half_length_m", pad.half_length_m);
  positive("pad.travel_m", pad.travel_m);
  non_negative("pad.friction", pad.friction);

  pose("button.pose", button.pose);
  positive("button.base_radius_m", button.base_radius_m);
  positive("button.base_height_m", button.base_height_m);
  positive("button.head_radius_m", button.head_radius_m);
  positive("button.head_height_m", button.head_height_m);
  positive("button.head_mass_kg", button.head_mass_kg);
  positive("button.spring_stiffness_N_m", button.spring_stiffness_N_m);
  non_negative("button.spring_preload_N", button.spring_preload_N);
  non_negative("button.damping_N_s_m", button.damping_N_s_m);
  positive("button.travel_m", button.travel_m);
  non_negative("button.friction", button.friction);

  pose("banana.pose", banana.pose);
  positive("banana.mass_kg", banana.mass_kg);
  positive("banana.length_m", banana.length_m);
  positive("banana.radius_m", banana.radius_m);
  non_negative("banana.curvature_sag_m", banana.curvature_sag_m);
  non_negative("banana.friction", banana.friction);

  pose("ruler.pose", ruler.pose);
  positive("ruler.mass_kg", ruler.mass_kg);
  positive("ruler.length_m", ruler.length_m);
  positive("ruler.width_m", ruler.width_m);
  positive("ruler.thickness_m", ruler.thickness_m);
  non_negative("ruler.friction", ruler.friction);

  non_negative3("ft.force_noise_sigma_N", ft.force_noise_sigma_N);
  non_negative3("ft.torque_noise_sigma_Nm", ft.torque_noise_sigma_Nm);
  require(std::isfinite(ft.filter_cutoff_Hz) && ft.filter_cutoff_Hz < 0.25 / physics_timestep_s, "ft.filter_cutoff_Hz",
          "finite and below a quarter of the physics rate (<= 0 disables)", ft.filter_cutoff_Hz);
  for (int i = 0; i < 3; ++i) {
    positive("ft.force_resolution_N[" + std::to_string(i) + "]", ft.force_resolution_N[i]);
    positive("ft.torque_resolution_Nm[" + std::to_string(i) + "]", ft.torque_resolution_Nm[i]);
  }
  non_negative("ft.force_drift_N_per_sqrt_s", ft.force_drift_N_per_sqrt_s);
  non_negative("ft.torque_drift_Nm_per_sqrt_s", ft.torque_drift_Nm_per_sqrt_s);

  require(std::isfinite(mismatch.link_mass_scale) && mismatch.link_mass_scale > 0.0 && mismatch.link_mass_scale <= 10.0,
          "mismatch.link_mass_scale", "(0, 10]", mismatch.link_mass_scale);
  require(
      std::isfinite(mismatch.payload_mass_kg) &&
          (mismatch.payload_mass_kg < 0.0 ? mismatch.payload_mass_kg == -1.0 : mismatch.payload_mass_kg > pad.mass_kg),
      "mismatch.payload_mass_kg", "-1 (as the URDF) or > pad.mass_kg", mismatch.payload_mass_kg);
  finite3("mismatch.payload_com_s_m", mismatch.payload_com_s_m);

  faults.validate(control_period_s);

  require(std::isfinite(contact_timeconst_s) && contact_timeconst_s >= 2.0 * physics_timestep_s, "contact_timeconst_s",
          ">= 2 physics steps", contact_timeconst_s);
  positive("contact_dampratio", contact_dampratio);
  require(std::isfinite(contact_solimp_dmin) && contact_solimp_dmin > 0.0 && contact_solimp_dmin < 1.0,
          "contact_solimp_dmin", "(0, 1)", contact_solimp_dmin);
  require(std::isfinite(contact_solimp_dmax) && contact_solimp_dmax >= contact_solimp_dmin && contact_solimp_dmax < 1.0,
          "contact_solimp_dmax", "[contact_solimp_dmin, 1)", contact_solimp_dmax);
}

}  // namespace hfpc::sim
