// SPDX-License-Identifier: Apache-2.0
#include "sim/mjcf_builder.hpp"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "model/collision_geometry.hpp"
#include "model/robot_model.hpp"
#include "sim/mjcf_parts.hpp"
#include "sim/softhand.hpp"

namespace hfpc::sim {
namespace {

using mjcf_detail::emit_fingers;
using mjcf_detail::emit_grasp_camera;
using mjcf_detail::emit_header;
using mjcf_detail::emit_object;
using mjcf_detail::emit_pad;
using mjcf_detail::emit_synergy;
using mjcf_detail::kObstacleCollision;
using mjcf_detail::pad_inertia_in_pad;
using mjcf_detail::visual_capsule;
using mjcf_detail::Xml;

struct Hinge {
  std::string name;
  Vector3 axis = Vector3::UnitZ();
  bool limited = true;  ///< false for a continuous joint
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

/// The MuJoCo name of a body or site: the URDF link's, but the sensor body and the palm site get hfpc's names.
std::string mjcf_name(const std::string& link, const WorldConfig& config) {
  if (link == config.sensor_frame) return mjcf_names::hand_body;
  if (link == config.contact_frame) return mjcf_names::palm_site;
  return link;
}

/// The MuJoCo bodies from the model's frames (parent before child): the base, a body per moving joint, and the
/// hand's from the sensor frame on; every other link is a site of its body with its inertial merged in, in frame
/// order (the same products and sums as a walk down the URDF).
void build_bodies(const model::RobotModel& model, const WorldConfig& config, BodySpec& root) {
  const std::vector<model::Frame>& frames = model.frames();
  std::vector<BodySpec*> body_of(frames.size(), nullptr);
  std::vector<Pose> T_body_link(frames.size(), Pose::Identity());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const model::Frame& frame = frames[f];
    BodySpec* body = &root;
    if (frame.parent < 0) {
      root.name = frame.name;
    } else {
      const std::size_t p = static_cast<std::size_t>(frame.parent);
      const bool hinge = frame.body != frames[p].body;
      const Pose T_body_child = T_body_link[p] * frame.T_parent_frame;
      if (hinge || frame.name == config.sensor_frame) {
        auto child = std::make_unique<BodySpec>();
        child->name = frame.name;
        child->T_parent_body = T_body_child;
        if (hinge) {
          const int k = frame.body;
          child->has_hinge = true;
          child->hinge.name = model.joint_names()[static_cast<std::size_t>(k)];
          child->hinge.axis = model.joint_axis(k);
          // A continuous joint has no position range (its limits are +-inf in the model).
          child->hinge.lower_rad = model.limits().position_min_rad[k];
          child->hinge.upper_rad = model.limits().position_max_rad[k];
          child->hinge.limited = std::isfinite(child->hinge.lower_rad) && std::isfinite(child->hinge.upper_rad);
        }
        body_of[p]->child_origins.push_back(T_body_child.translation());
        body = child.get();
        body_of[p]->children.push_back(std::move(child));
      } else {
        body = body_of[p];
        T_body_link[f] = T_body_child;
      }
    }
    body_of[f] = body;
    body->inertia = model::combine(body->inertia, model::transform(frame.link_inertia, T_body_link[f]));
    if (frame.name != body->name) body->sites.push_back({frame.name, T_body_link[f]});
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

/// The collision capsules fixed to URDF link `link` (whose frame is T_body_link in the body): contype 2 (6 with
/// self-collision), conaffinity 0 (4 with self-collision), no margin: MuJoCo's collision detection pairs them
/// with an obstacle only when they touch. Their clearance is measured once per control cycle with MuJoCo's
/// narrow phase (SimulatedRobot, kLinkClearanceRange_m), not in every physics step.
void collision_capsules(Xml& xml, const std::string& link, const Pose& T_body_link, const WorldConfig& config) {
  if (!config.link_geometry) return;
  for (const model::LinkCapsule& c : config.link_capsules) {
    if (!c.present() || link != c.link) continue;
    xml.out() << "<geom name=\"" << c.name << "\" type=\"capsule\" contype=\"" << (config.self_collision ? 6 : 2)
              << "\" conaffinity=\"" << (config.self_collision ? 4 : 0) << "\" group=\"2\" size=\"" << c.radius_m
              << "\" fromto=\"";
    xml.vec(T_body_link * c.a_link_m);
    xml.out() << ' ';
    xml.vec(T_body_link * c.b_link_m);
    xml.out() << "\" rgba=\"0.95 0.55 0.1 0.35\"/>\n";
  }
}

void emit_body(Xml& xml, const BodySpec& body, const WorldConfig& config, bool is_root, const SoftHandModel* hand) {
  auto& o = xml.out();
  o << "<body name=\"" << mjcf_name(body.name, config) << '"';
  xml.pose_attrs(body.T_parent_body);
  o << ">\n";
  if (body.has_hinge) {
    o << "<joint name=\"" << body.hinge.name << "\" type=\"hinge\" axis=\"";
    xml.vec(body.hinge.axis);
    // Residual joint friction (docs/sim.md): viscous as MuJoCo joint damping (implicit in the Euler integrator),
    // Coulomb with stiction as a frictionloss constraint whose level SimulatedRobot sets every physics step; a
    // hard constraint impedance (solimpfriction 0.999) so that a joint below break-away creeps < 0.2 mrad/s.
    if (body.hinge.limited)
      o << "\" limited=\"true\" range=\"" << body.hinge.lower_rad << ' ' << body.hinge.upper_rad;
    else
      o << "\" limited=\"false";
    o << "\" damping=\"" << body.hinge.viscous_Nms_per_rad << "\" armature=\"0\" frictionloss=\""
      << body.hinge.breakaway_Nm << "\" solreffriction=\"" << 2.0 * config.physics_timestep_s
      << " 1\" solimpfriction=\"0.999 0.9999 0.001\"/>\n";
  }
  if (body.inertia.mass_kg > 0.0) xml.inertial(body.inertia);
  const bool is_hand = body.name == config.sensor_frame;
  for (const SiteSpec& s : body.sites) {
    o << "<site name=\"" << mjcf_name(s.name, config) << '"';
    xml.pose_attrs(s.T_body_site);
    o << " size=\"0.005\" group=\"3\"/>\n";
  }
  if (is_hand) {
    o << "<site name=\"" << mjcf_names::ft_site << "\" pos=\"0 0 0\" size=\"0.006\" group=\"3\"/>\n";
    visual_capsule(xml, Vector3(0, 0, 0.035), Vector3(0, 0, 0.2), 0.04, "0.2 0.2 0.2 1");
  } else if (!is_root) {
    for (const Vector3& p : body.child_origins)
      visual_capsule(xml, Vector3::Zero(), p, config.visual.link_radius_m, "0.95 0.55 0.1 1");
    if (body.child_origins.empty()) visual_capsule(xml, Vector3::Zero(), Vector3(0, 0, 0.04), 0.035, "0.6 0.6 0.6 1");
  } else {
    const double h = config.visual.base_half_height_m;
    o << "<geom type=\"cylinder\" contype=\"0\" conaffinity=\"0\" group=\"1\" size=\"" << config.visual.base_radius_m
      << ' ' << h << "\" pos=\"0 0 " << h << "\" rgba=\"0.6 0.6 0.6 1\"/>\n";
  }
  collision_capsules(xml, body.name, Pose::Identity(), config);
  for (const SiteSpec& s : body.sites) collision_capsules(xml, s.name, s.T_body_site, config);
  if (is_hand) {
    for (const SiteSpec& s : body.sites)
      if (s.name == config.contact_frame) {
        emit_pad(xml, config, s.T_body_site);
        if (hand) emit_fingers(xml, *hand, s.T_body_site);
      }
  }
  for (const auto& c : body.children) emit_body(xml, *c, config, false, hand);
  o << "</body>\n";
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
  // The arm from the URDF's model (its frames, joints and inertials up to the contact frame); for the plant, the
  // plant URDF's (SimulatedRobot passes the identified inertials' file as urdf_path).
  const std::string source = "URDF '" + config.urdf_path + "'";
  model::ModelOptions options;
  options.tip_link = config.contact_frame;
  const model::RobotModel model = model::RobotModel::from_urdf_file(config.urdf_path, options);
  BodySpec root;
  build_bodies(model, config, root);

  BodySpec* hand = find_body(root, config.sensor_frame);
  if (!hand) throw std::runtime_error(source + ": has no link '" + config.sensor_frame + "' (the sensor frame)");
  const SiteSpec* palm = nullptr;
  for (const SiteSpec& s : hand->sites)
    if (s.name == config.contact_frame) palm = &s;
  if (!palm)
    throw std::runtime_error(source + ": has no link '" + config.contact_frame +
                             "' (the contact frame) past the sensor");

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
  emit_grasp_camera(xml, config);
  emit_body(xml, root, config, true, softhand.get());
  emit_object(xml, config);
  auto& o = xml.out();
  o << "</worldbody>\n";
  if (softhand) emit_synergy(xml, *softhand);
  // The button head rests on its spring and stops, not on its base (static bodies escape MuJoCo's parent filter).
  o << "<contact>\n";
  if (config.object == ObjectKind::button)
    o << "<exclude body1=\"button_base\" body2=\"" << mjcf_names::object_body << "\"/>\n";
  // Self-collision: MuJoCo skips parent-child pairs; a compact wrist overlaps itself at every wrist angle (the
  // arm file's self_collision_exclude): those pairs are not contacts.
  if (config.self_collision)
    for (const auto& [a, b] : config.self_collision_exclude)
      o << "<exclude body1=\"" << mjcf_name(a, config) << "\" body2=\"" << mjcf_name(b, config) << "\"/>\n";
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
