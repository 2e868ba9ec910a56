// SPDX-License-Identifier: Apache-2.0
#include "sim/mjcf_builder.hpp"

#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <urdf_parser/urdf_parser.h>

#include "model/collision_geometry.hpp"
#include "sim/softhand.hpp"

namespace hfpc::sim {
namespace {

constexpr const char* kSensorLink = "ft_sensor";
constexpr const char* kPalmLink = "palm";

struct Hinge {
  std::string name;
  Vector3 axis = Vector3::UnitZ();
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double viscous_Nms_per_rad = 0.0;
  double breakaway_Nm = 0.0;
};

struct SiteSpec {
  std::string name;
  Pose T_body_site = Pose::Identity();
};

/// One MuJoCo body: a URDF link on a joint with every link fixed to it merged in.
struct BodySpec {
  std::string name;
  Pose T_parent_body = Pose::Identity();
  bool has_hinge = false;
  Hinge hinge;
  model::BodyInertia inertia;
  std::vector<SiteSpec> sites;
  std::vector<Vector3> child_origins;  ///< for the visual capsules
  std::vector<std::unique_ptr<BodySpec>> children;
};

Pose to_pose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  T.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return T;
}

model::BodyInertia link_inertia(const urdf::Link& link) {
  model::BodyInertia out;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  const Pose T_link_com = to_pose(in.origin);
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.mass_kg = in.mass;
  out.com_m = T_link_com.translation();
  out.inertia_com_kgm2 = T_link_com.linear() * I * T_link_com.linear().transpose();
  return out;
}

void visit(const urdf::ModelInterface& urdf_model, const urdf::Link& link, BodySpec& body, const Pose& T_body_link,
           const std::string& source) {
  body.inertia = model::combine(body.inertia, model::transform(link_inertia(link), T_body_link));
  if (link.name != body.name) body.sites.push_back({link.name, T_body_link});
  for (const auto& joint : link.child_joints) {
    const auto child = urdf_model.getLink(joint->child_link_name);
    if (!child) throw std::runtime_error(source + ": joint '" + joint->name + "' names a missing child link");
    const Pose T_body_child = T_body_link * to_pose(joint->parent_to_joint_origin_transform);
    const bool hinge = joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS;
    if (joint->type != urdf::Joint::FIXED && !hinge)
      throw std::runtime_error(source + ": joint '" + joint->name + "' has a type the simulator does not support");
    if (hinge || child->name == kSensorLink) {
      auto child_body = std::make_unique<BodySpec>();
      child_body->name = child->name;
      child_body->T_parent_body = T_body_child;
      if (hinge) {
        child_body->has_hinge = true;
        child_body->hinge.name = joint->name;
        child_body->hinge.axis = Vector3(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
        if (!joint->limits) throw std::runtime_error(source + ": joint '" + joint->name + "' has no <limit>");
        child_body->hinge.lower_rad = joint->limits->lower;
        child_body->hinge.upper_rad = joint->limits->upper;
      }
      body.child_origins.push_back(T_body_child.translation());
      visit(urdf_model, *child, *child_body, Pose::Identity(), source);
      body.children.push_back(std::move(child_body));
    } else {
      visit(urdf_model, *child, body, T_body_child, source);
    }
  }
}

BodySpec* find_body(BodySpec& root, const std::string& name) {
  if (root.name == name) return &root;
  for (auto& c : root.children)
    if (BodySpec* found = find_body(*c, name)) return found;
  return nullptr;
}

void scale_hinged(BodySpec& body, double scale) {
  if (body.has_hinge) {
    body.inertia.mass_kg *= scale;
    body.inertia.inertia_com_kgm2 *= scale;
  }
  for (auto& c : body.children) scale_hinged(*c, scale);
}

/// The plant's residual friction on the hinges in chain order (the arm's joints a1..a6, e1 as in the URDF).
void set_joint_friction(BodySpec& body, const PlantConfig& plant, int& next_joint, const std::string& source) {
  if (body.has_hinge) {
    if (next_joint >= kNumJoints) throw std::runtime_error(source + ": has more than 7 hinge joints");
    body.hinge.viscous_Nms_per_rad = plant.joint_viscous_Nms_per_rad[next_joint];
    body.hinge.breakaway_Nm = plant.stiction_factor * plant.joint_coulomb_Nm[next_joint];
    ++next_joint;
  }
  for (auto& c : body.children) set_joint_friction(*c, plant, next_joint, source);
}

class Xml {
 public:
  Xml() { out_.precision(17); }
  std::ostringstream& out() { return out_; }
  void vec(const Vector3& v) { out_ << v.x() << ' ' << v.y() << ' ' << v.z(); }
  void pose_attrs(const Pose& T) {
    const Eigen::Quaterniond q(T.linear());
    out_ << " pos=\"";
    vec(T.translation());
    out_ << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << '"';
  }
  void inertial(const model::BodyInertia& in) {
    const Matrix3& I = in.inertia_com_kgm2;
    out_ << "<inertial pos=\"";
    vec(in.com_m);
    out_ << "\" mass=\"" << in.mass_kg << "\" fullinertia=\"" << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' '
         << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
  }

 private:
  std::ostringstream out_;
};

/// Visual-only capsule from a to b (contype 0: drawn, never collides).
void visual_capsule(Xml& xml, const Vector3& a, const Vector3& b, double radius, const char* rgba) {
  if ((b - a).norm() < 1e-6) return;
  xml.out() << "<geom type=\"capsule\" contype=\"0\" conaffinity=\"0\" group=\"1\" size=\"" << radius << "\" fromto=\"";
  xml.vec(a);
  xml.out() << ' ';
  xml.vec(b);
  xml.out() << "\" rgba=\"" << rgba << "\"/>\n";
}

/// Collision bits. Bit 0: the ordinary world (pad, table, objects, floor). Bit 1: the arm's collision capsules,
/// which only the obstacles (table, objects, button housing: conaffinity 11) accept, so MuJoCo never pairs a
/// capsule with the pad, the floor or another capsule. Bit 2: self-collision (capsules accept capsules). Bit 3:
/// the SoftHand's fingers, which touch only the obstacles (not the pad, the floor, the arm or each other).
constexpr const char* kObstacleCollision = " contype=\"1\" conaffinity=\"11\"";
constexpr const char* kFingerCollision = " contype=\"8\" conaffinity=\"0\"";

/// The collision capsules fixed to URDF link `link` (whose frame is T_body_link in the body): contype 2 (6 with
/// self-collision), conaffinity 0 (4 with self-collision), no margin: MuJoCo's collision detection pairs them
/// with an obstacle only when they touch. Their clearance is measured once per control cycle with MuJoCo's
/// narrow phase (SimulatedRobot, kLinkClearanceRange_m), not in every physics step.
void collision_capsules(Xml& xml, const std::string& link, const Pose& T_body_link, const WorldConfig& config) {
  if (!config.link_geometry) return;
  for (const model::LinkCapsule& c : model::lwr4plus_link_capsules()) {
    if (link != c.link) continue;
    xml.out() << "<geom name=\"" << c.name << "\" type=\"capsule\" contype=\"" << (config.self_collision ? 6 : 2)
              << "\" conaffinity=\"" << (config.self_collision ? 4 : 0) << "\" group=\"2\" size=\"" << c.radius_m
              << "\" fromto=\"";
    xml.vec(T_body_link * c.a_link_m);
    xml.out() << ' ';
    xml.vec(T_body_link * c.b_link_m);
    xml.out() << "\" rgba=\"0.95 0.55 0.1 0.35\"/>\n";
  }
}

/// The pad box (outer surface at x = 0) in the pad body's frame, which sits at E.
model::BodyInertia pad_inertia_in_pad(const PadConfig& pad) {
  model::BodyInertia in;
  in.mass_kg = pad.mass_kg;
  in.com_m = Vector3(-pad.half_thickness_m, 0.0, 0.0);
  const double a = pad.half_thickness_m, b = pad.half_width_m, c = pad.half_length_m;
  in.inertia_com_kgm2 = (pad.mass_kg / 3.0) * Vector3(b * b + c * c, a * a + c * c, a * a + b * b).asDiagonal();
  return in;
}

void emit_pad(Xml& xml, const WorldConfig& config, const Pose& T_hand_palm) {
  const PadConfig& pad = config.pad;
  auto& o = xml.out();
  o << "<body name=\"" << mjcf_names::pad_body << '"';
  xml.pose_attrs(T_hand_palm);
  o << ">\n";
  if (pad.compliant) {
    // The pad moves along the palm normal +x_ee; q < 0 is compression. Spring rest at q = 0 (report: soft hand).
    o << "<joint name=\"" << mjcf_names::pad_joint << "\" type=\"slide\" axis=\"1 0 0\" limited=\"true\" range=\""
      << -pad.travel_m << ' ' << pad.travel_m << "\" stiffness=\"" << pad.stiffness_N_m << "\" damping=\""
      << pad.damping_N_s_m << "\" springref=\"0\" armature=\"0\"/>\n";
  }
  const double a = pad.half_thickness_m, b = pad.half_width_m, c = pad.half_length_m;
  xml.inertial(pad_inertia_in_pad(pad));
  // Outer surface at x = 0, i.e. on E while the pad is relaxed.
  o << "<geom name=\"" << mjcf_names::pad_geom << "\" type=\"box\" size=\"" << a << ' ' << b << ' ' << c << "\" pos=\""
    << -a << " 0 0\" friction=\"" << pad.friction << " 0.005 0.0001\" rgba=\"0.9 0.5 0.3 1\"/>\n";
  o << "</body>\n";
}

/// The SoftHand's fingers (models/softhand.xml) fixed to the hand body at E: one body per joint, hinge at its
/// origin, a capsule segment along its x axis, the joint's spring E (rest open) and the tendon's coefficient R.
void emit_fingers(Xml& xml, const SoftHandModel& hand, const Pose& T_hand_palm) {
  auto& o = xml.out();
  for (const SoftHandFinger& f : hand.fingers) {
    Pose T_parent_body = Pose::Identity();
    T_parent_body.translation() = f.root_ee_m;
    T_parent_body.linear() = f.R_ee_finger;
    T_parent_body = T_hand_palm * T_parent_body;
    for (const SoftHandJoint& j : f.joints) {
      const std::string name = std::string(mjcf_names::finger_prefix) + j.name;
      o << "<body name=\"" << name << '"';
      xml.pose_attrs(T_parent_body);
      o << ">\n<joint name=\"" << name << "\" type=\"hinge\" axis=\""
        << (j.kind == FingerJointKind::abduction ? "0 0 -1" : "0 1 0") << "\" limited=\"true\" range=\"" << j.lower_rad
        << ' ' << j.upper_rad << "\" stiffness=\"" << j.stiffness_Nm_per_rad << "\" springref=\"0\" damping=\""
        << hand.damping_Nms_per_rad << "\" armature=\"" << hand.armature_kgm2 << "\"/>\n";
      xml.inertial(hand.segment_inertia(j));
      o << "<geom name=\"" << name << "\" type=\"capsule\"" << kFingerCollision << " group=\"1\" size=\""
        << hand.radius_m << "\" fromto=\"0 0 0 " << j.length_m << " 0 0\" friction=\"" << hand.friction
        << " 0.005 0.0001\" rgba=\"0.25 0.25 0.28 1\"/>\n";
      T_parent_body = Pose::Identity();
      T_parent_body.translation() = Vector3(j.length_m, 0.0, 0.0);
    }
    for (std::size_t k = 0; k < f.joints.size(); ++k) o << "</body>\n";
  }
}

/// The synergy: a fixed tendon L = R' q and the motor, a position servo on L with its torque limit (the current
/// limit); it only pulls, the springs open the hand. ctrl is the reference length, closure x L_closed.
void emit_synergy(Xml& xml, const SoftHandModel& hand) {
  auto& o = xml.out();
  o << "<tendon>\n<fixed name=\"" << mjcf_names::hand_tendon << "\">\n";
  for (int i = 0; i < hand.num_joints(); ++i)
    o << "<joint joint=\"" << mjcf_names::finger_prefix << hand.joint(i).name << "\" coef=\"" << hand.joint(i).reduction
      << "\"/>\n";
  const SoftHandMotor& m = hand.motor;
  o << "</fixed>\n</tendon>\n<actuator>\n<general name=\"" << mjcf_names::hand_motor << "\" tendon=\""
    << mjcf_names::hand_tendon << "\" gaintype=\"fixed\" gainprm=\"" << m.servo_gain_Nm_per_rad
    << "\" biastype=\"affine\" biasprm=\"0 " << -m.servo_gain_Nm_per_rad << ' ' << -m.servo_damping_Nms_per_rad
    << "\" ctrllimited=\"true\" ctrlrange=\"0 " << hand.closed_tendon_length_rad()
    << "\" forcelimited=\"true\" forcerange=\"0 " << m.tendon_torque_limit_Nm << "\"/>\n</actuator>\n";
}

void emit_body(Xml& xml, const BodySpec& body, const WorldConfig& config, bool is_root, const SoftHandModel* hand) {
  auto& o = xml.out();
  o << "<body name=\"" << body.name << '"';
  xml.pose_attrs(body.T_parent_body);
  o << ">\n";
  if (body.has_hinge) {
    o << "<joint name=\"" << body.hinge.name << "\" type=\"hinge\" axis=\"";
    xml.vec(body.hinge.axis);
    // Residual joint friction (docs/sim.md): viscous as MuJoCo joint damping (implicit in the Euler integrator),
    // Coulomb with stiction as a frictionloss constraint whose level SimulatedRobot sets every physics step; a
    // hard constraint impedance (solimpfriction 0.999) so that a joint below break-away creeps < 0.2 mrad/s.
    o << "\" limited=\"true\" range=\"" << body.hinge.lower_rad << ' ' << body.hinge.upper_rad << "\" damping=\""
      << body.hinge.viscous_Nms_per_rad << "\" armature=\"0\" frictionloss=\"" << body.hinge.breakaway_Nm
      << "\" solreffriction=\"" << 2.0 * config.physics_timestep_s << " 1\" solimpfriction=\"0.999 0.9999 0.001\"/>\n";
  }
  if (body.inertia.mass_kg > 0.0) xml.inertial(body.inertia);
  const bool is_hand = body.name == mjcf_names::hand_body;
  for (const SiteSpec& s : body.sites) {
    o << "<site name=\"" << s.name << '"';
    xml.pose_attrs(s.T_body_site);
    o << " size=\"0.005\" group=\"3\"/>\n";
  }
  if (is_hand) {
    o << "<site name=\"" << mjcf_names::ft_site << "\" pos=\"0 0 0\" size=\"0.006\" group=\"3\"/>\n";
    visual_capsule(xml, Vector3(0, 0, 0.035), Vector3(0, 0, 0.2), 0.04, "0.2 0.2 0.2 1");
  } else if (!is_root) {
    for (const Vector3& p : body.child_origins) visual_capsule(xml, Vector3::Zero(), p, 0.055, "0.95 0.55 0.1 1");
    if (body.child_origins.empty()) visual_capsule(xml, Vector3::Zero(), Vector3(0, 0, 0.04), 0.035, "0.6 0.6 0.6 1");
  } else {
    o << "<geom type=\"cylinder\" contype=\"0\" conaffinity=\"0\" group=\"1\" size=\"0.08 0.055\" pos=\"0 0 0.055\""
         " rgba=\"0.6 0.6 0.6 1\"/>\n";
  }
  collision_capsules(xml, body.name, Pose::Identity(), config);
  for (const SiteSpec& s : body.sites) collision_capsules(xml, s.name, s.T_body_site, config);
  if (is_hand) {
    for (const SiteSpec& s : body.sites)
      if (s.name == kPalmLink) {
        emit_pad(xml, config, s.T_body_site);
        if (hand) emit_fingers(xml, *hand, s.T_body_site);
      }
  }
  for (const auto& c : body.children) emit_body(xml, *c, config, false, hand);
  o << "</body>\n";
}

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

Vector3 on_table_b(const WorldConfig& config, const TablePose& pose, double height_above_top_m) {
  const TableConfig& t = config.table;
  return Vector3(t.p_ws_b_m.x() + pose.x_ws_m, t.p_ws_b_m.y() + pose.y_ws_m,
                 t.p_ws_b_m.z() + t.height_offset_m + height_above_top_m);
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

}  // namespace

model::BodyInertia subtract(const model::BodyInertia& total, const model::BodyInertia& part) {
  const auto about_origin = [](const model::BodyInertia& in) {
    const Vector3& c = in.com_m;
    return Matrix3(in.inertia_com_kgm2 + in.mass_kg * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose()));
  };
  model::BodyInertia rest;
  rest.mass_kg = total.mass_kg - part.mass_kg;
  if (!(rest.mass_kg > 0.0)) throw std::invalid_argument("sim::subtract: the part is at least as heavy as the total");
  rest.com_m = (total.mass_kg * total.com_m - part.mass_kg * part.com_m) / rest.mass_kg;
  const Vector3& c = rest.com_m;
  rest.inertia_com_kgm2 = about_origin(total) - about_origin(part) -
                          rest.mass_kg * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  return rest;
}

std::string build_world_mjcf(const WorldConfig& config) {
  const std::string source = "URDF '" + config.urdf_path + "'";
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(config.urdf_path);
  if (!urdf_model) throw std::runtime_error(source + ": cannot be read or parsed");
  const auto root_link = urdf_model->getRoot();
  if (!root_link) throw std::runtime_error(source + ": has no root link");

  BodySpec root;
  root.name = root_link->name;
  visit(*urdf_model, *root_link, root, Pose::Identity(), source);

  BodySpec* hand = find_body(root, mjcf_names::hand_body);
  if (!hand) throw std::runtime_error(source + ": has no link '" + std::string(kSensorLink) + "'");
  const SiteSpec* palm = nullptr;
  for (const SiteSpec& s : hand->sites)
    if (s.name == kPalmLink) palm = &s;
  if (!palm) throw std::runtime_error(source + ": has no link '" + std::string(kPalmLink) + "' past the sensor");

  scale_hinged(root, config.mismatch.link_mass_scale);
  int joint = 0;
  set_joint_friction(root, config.plant, joint, source);
  if (config.mismatch.payload_mass_kg >= 0.0) {
    const double ratio = config.mismatch.payload_mass_kg / hand->inertia.mass_kg;
    hand->inertia.mass_kg = config.mismatch.payload_mass_kg;
    hand->inertia.com_m = config.mismatch.payload_com_s_m;
    hand->inertia.inertia_com_kgm2 *= ratio;
  }
  // The true hand is heavier than the KRC's load data (the URDF's hand) by the plant's payload error.
  if (config.plant.krc_payload_error_kg != 0.0) {
    const double true_mass_kg = hand->inertia.mass_kg + config.plant.krc_payload_error_kg;
    if (!(true_mass_kg > config.pad.mass_kg))
      throw std::invalid_argument("sim: plant.krc_payload_error_kg leaves the hand no heavier than its pad");
    hand->inertia.inertia_com_kgm2 *= true_mass_kg / hand->inertia.mass_kg;
    hand->inertia.mass_kg = true_mass_kg;
  }
  // Hand + pad together are the configured payload: take the pad out of the hand body.
  hand->inertia = subtract(hand->inertia, model::transform(pad_inertia_in_pad(config.pad), palm->T_body_site));
  // The same for the fingers, open: the open hand is the payload the scenarios calibrate (report 4.3.1).
  std::unique_ptr<SoftHandModel> softhand;
  if (!config.softhand_path.empty()) {
    softhand = std::make_unique<SoftHandModel>(SoftHandModel::from_file(config.resolved_softhand_path()));
    const std::vector<double> open(static_cast<std::size_t>(softhand->num_joints()), 0.0);
    hand->inertia = subtract(hand->inertia, model::transform(softhand->inertia_in_ee(open), palm->T_body_site));
  }

  Xml xml;
  emit_header(xml, config);
  emit_body(xml, root, config, true, softhand.get());
  emit_object(xml, config);
  auto& o = xml.out();
  o << "</worldbody>\n";
  if (softhand) emit_synergy(xml, *softhand);
  // The button head rests on its spring and stops, not on its base (static bodies escape MuJoCo's parent filter).
  o << "<contact>\n";
  if (config.object == ObjectKind::button)
    o << "<exclude body1=\"button_base\" body2=\"" << mjcf_names::object_body << "\"/>\n";
  // Self-collision: MuJoCo skips parent-child pairs; the wrist is compact, so link 5's a5 housing overlaps the
  // flange of link 7, and the wrist the sensor and hand, at every wrist angle: those pairs are not contacts.
  if (config.self_collision)
    o << "<exclude body1=\"link_5\" body2=\"link_7\"/>\n<exclude body1=\"link_6\" body2=\"" << mjcf_names::hand_body
      << "\"/>\n";
  o << "</contact>\n";
  o << "<sensor>\n<force name=\"" << mjcf_names::force_sensor << "\" site=\"" << mjcf_names::ft_site
    << "\"/>\n<torque name=\"" << mjcf_names::torque_sensor << "\" site=\"" << mjcf_names::ft_site
    << "\"/>\n</sensor>\n</mujoco>\n";
  return o.str();
}

std::string build_empty_scene_mjcf(const WorldConfig& config) {
  Xml xml;
  emit_header(xml, config);
  xml.out() << "</worldbody>\n</mujoco>\n";
  return xml.out().str();
}

}  // namespace hfpc::sim
