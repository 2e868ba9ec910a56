// SPDX-License-Identifier: Apache-2.0
// The scene's part of the MJCF: options, lights, camera, floor, table and the object on it.
#include "sim/mjcf_builder.hpp"
#include "sim/mjcf_parts.hpp"

namespace hfpc::sim::mjcf_detail {

namespace {

Vector3 on_table_b(const WorldConfig& config, const TablePose& pose, double height_above_top_m) {
  const TableConfig& t = config.table;
  return Vector3(t.p_ws_b_m.x() + pose.x_ws_m, t.p_ws_b_m.y() + pose.y_ws_m,
                 t.p_ws_b_m.z() + t.height_offset_m + height_above_top_m);
}

}  // namespace

void emit_header(Xml& xml, const WorldConfig& config) {
  auto& o = xml.out();
  const Vector3 g(0.0, 0.0, -9.81);
  o << "<mujoco model=\"hfpc_world\">\n"
       "<compiler angle=\"radian\" inertiafromgeom=\"auto\" boundmass=\"0\" boundinertia=\"0\"/>\n"
       "<option timestep=\""
    << config.physics_timestep_s << "\" gravity=\"";
  xml.vec(g);
  // Elliptic friction cones with impratio 10: with pyramidal cones the soft friction constraints let a dragged
  // ruler creep 3 cm behind the palm over 15 cm; elliptic cones with a high impratio hold it (docs/sim.md).
  o << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\"/>\n"
       "<size njmax=\"600\" nconmax=\"150\"/>\n"
       "<visual><global offwidth=\"1280\" offheight=\"960\"/><quality shadowsize=\"2048\"/></visual>\n"
       "<default><geom solref=\""
    << config.contact_timeconst_s << ' ' << config.contact_dampratio << "\" solimp=\"" << config.contact_solimp_dmin
    << ' ' << config.contact_solimp_dmax
    << " 0.001\" condim=\"3\"/>"
       "<joint solreflimit=\""
    << 2.0 * config.physics_timestep_s
    << " 1\"/></default>\n"
       "<worldbody>\n"
       "<light name=\"key\" pos=\"-0.3 -0.8 2.0\" dir=\"0.1 0.4 -1\" diffuse=\"0.8 0.8 0.8\" castshadow=\"true\"/>\n"
       "<light name=\"fill\" pos=\"0.5 1.0 1.5\" dir=\"-0.3 -0.5 -1\" diffuse=\"0.4 0.4 0.4\" castshadow=\"false\"/>\n"
       "<geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" pos=\"0 0 -0.75\" rgba=\"0.35 0.4 0.45 1\"/>\n";
  // Named camera looking at the table from the side.
  const Vector3 cam_pos(-0.35, -1.7, 0.85);
  const Vector3 target(-0.55, 0.0, 0.15);
  const Vector3 z_cam = (cam_pos - target).normalized();
  const Vector3 x_cam = Vector3::UnitZ().cross(z_cam).normalized();
  const Vector3 y_cam = z_cam.cross(x_cam);
  o << "<camera name=\"" << mjcf_names::camera << "\" pos=\"";
  xml.vec(cam_pos);
  o << "\" xyaxes=\"";
  xml.vec(x_cam);
  o << ' ';
  xml.vec(y_cam);
  o << "\" fovy=\"50\"/>\n";
  // Table: top at z_b = p_ws.z + offset, from the robot side to the straight far edge at x_ws = edge_x_ws_m.
  const TableConfig& t = config.table;
  const double top_z = t.p_ws_b_m.z() + t.height_offset_m;
  const double far_x = t.p_ws_b_m.x() + t.edge_x_ws_m;
  const double near_x = t.robot_side_x_b_m;
  o << "<geom name=\"" << mjcf_names::table_geom << "\" type=\"box\" size=\"" << 0.5 * (near_x - far_x) << ' '
    << 0.5 * t.width_y_m << ' ' << 0.5 * t.thickness_m << "\"" << kObstacleCollision << " pos=\""
    << 0.5 * (near_x + far_x) << ' ' << t.p_ws_b_m.y() << ' ' << top_z - 0.5 * t.thickness_m << "\" friction=\""
    << t.friction << " 0.005 0.0001\" rgba=\"0.75 0.65 0.5 1\"/>\n";
}

void emit_grasp_camera(Xml& xml, const WorldConfig& config) {
  auto& o = xml.out();
  // The grasp's camera (issue 12): 10 cm out from the table's edge, 30 cm to the side, 3 cm above the table, always
  // aimed at the palm: the lifted object, the pad above it and the fingers below it fill the frame.
  const Vector3 edge_b(config.table.p_ws_b_m.x() + config.table.edge_x_ws_m, config.table.p_ws_b_m.y(),
                       config.table.p_ws_b_m.z() + config.table.height_offset_m);
  o << "<camera name=\"" << mjcf_names::grasp_camera << "\" mode=\"targetbody\" target=\"" << mjcf_names::pad_body
    << "\" pos=\"";
  xml.vec(edge_b + Vector3(-0.10, -0.30, 0.03));
  o << "\" fovy=\"45\"/>\n";
}

void emit_object(Xml& xml, const WorldConfig& config) {
  auto& o = xml.out();
  switch (config.object) {
    case ObjectKind::none:
      return;
    case ObjectKind::button: {
      const ButtonConfig& b = config.button;
      o << "<body name=\"button_base\" pos=\"";
      xml.vec(on_table_b(config, b.pose, 0.0));
      o << "\" euler=\"0 0 " << b.pose.yaw_rad << "\">\n"
        << "<geom type=\"cylinder\"" << kObstacleCollision << " size=\"" << b.base_radius_m << ' '
        << 0.5 * b.base_height_m << "\" pos=\"0 0 " << 0.5 * b.base_height_m << "\" rgba=\"0.9 0.8 0.1 1\" friction=\""
        << b.friction << " 0.005 0.0001\"/>\n"
        << "<body name=\"" << mjcf_names::object_body << "\" pos=\"0 0 " << b.base_height_m + 0.5 * b.head_height_m
        << "\">\n"
        // Slide along z; q in [-travel, 0]; the spring rests above the top stop, giving the preload.
        << "<joint name=\"" << mjcf_names::button_joint << "\" type=\"slide\" axis=\"0 0 1\" limited=\"true\" range=\""
        << -b.travel_m << " 0\" stiffness=\"" << b.spring_stiffness_N_m << "\" springref=\""
        << b.spring_preload_N / b.spring_stiffness_N_m << "\" damping=\"" << b.damping_N_s_m << "\"/>\n"
        << "<geom type=\"cylinder\"" << kObstacleCollision << " size=\"" << b.head_radius_m << ' '
        << 0.5 * b.head_height_m << "\" mass=\"" << b.head_mass_kg << "\" rgba=\"0.85 0.1 0.1 1\" friction=\""
        << b.friction << " 0.005 0.0001\"/>\n"
        << "</body>\n</body>\n";
      return;
    }
    case ObjectKind::banana: {
      const BananaConfig& b = config.banana;
      o << "<body name=\"" << mjcf_names::object_body << "\" pos=\"";
      xml.vec(on_table_b(config, b.pose, b.radius_m));
      o << "\" euler=\"0 0 " << b.pose.yaw_rad << "\">\n<freejoint name=\"object_free\"/>\n";
      // Three capsules along a circular arc in the table plane: chord along x, sag towards +y.
      const double half = 0.5 * b.length_m;
      const Vector3 p0(-half, 0.0, 0.0), p1(-half / 3.0, b.curvature_sag_m, 0.0),
          p2(half / 3.0, b.curvature_sag_m, 0.0), p3(half, 0.0, 0.0);
      const Vector3 pts[4] = {p0, p1, p2, p3};
      const Vector3 centroid = (p0 + p1 + p2 + p3) / 4.0;
      for (int i = 0; i < 3; ++i) {
        o << "<geom type=\"capsule\"" << kObstacleCollision << " size=\"" << b.radius_m << "\" fromto=\"";
        xml.vec(pts[i] - centroid);
        o << ' ';
        xml.vec(pts[i + 1] - centroid);
        o << "\" mass=\"" << b.mass_kg / 3.0 << "\" friction=\"" << b.friction
          << " 0.005 0.0001\" rgba=\"0.95 0.85 0.2 1\"/>\n";
      }
      o << "</body>\n";
      return;
    }
    case ObjectKind::ruler: {
      const RulerConfig& r = config.ruler;
      o << "<body name=\"" << mjcf_names::object_body << "\" pos=\"";
      xml.vec(on_table_b(config, r.pose, 0.5 * r.thickness_m));
      o << "\" euler=\"0 0 " << r.pose.yaw_rad << "\">\n<freejoint name=\"object_free\"/>\n"
        << "<geom type=\"box\"" << kObstacleCollision << " size=\"" << 0.5 * r.length_m << ' ' << 0.5 * r.width_m << ' '
        << 0.5 * r.thickness_m << "\" mass=\"" << r.mass_kg << "\" friction=\"" << r.friction
        << " 0.005 0.0001\" rgba=\"0.2 0.5 0.9 1\"/>\n</body>\n";
      return;
    }
  }
}

}  // namespace hfpc::sim::mjcf_detail
