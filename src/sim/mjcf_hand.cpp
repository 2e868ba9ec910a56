// SPDX-License-Identifier: Apache-2.0
// The hand's part of the MJCF: the palm pad and the SoftHand's fingers, tendon and motor.
#include "sim/mjcf_builder.hpp"
#include "sim/mjcf_parts.hpp"

namespace hfpc::sim::mjcf_detail {

/// Visual-only capsule from a to b (contype 0: drawn, never collides).
void visual_capsule(Xml& xml, const Vector3& a, const Vector3& b, double radius, const char* rgba) {
  if ((b - a).norm() < 1e-6) return;
  xml.out() << "<geom type=\"capsule\" contype=\"0\" conaffinity=\"0\" group=\"1\" size=\"" << radius << "\" fromto=\"";
  xml.vec(a);
  xml.out() << ' ';
  xml.vec(b);
  xml.out() << "\" rgba=\"" << rgba << "\"/>\n";
}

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

}  // namespace hfpc::sim::mjcf_detail
