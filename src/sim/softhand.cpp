// SPDX-License-Identifier: Apache-2.0
#include "sim/softhand.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <tinyxml.h>

#include "model/robot_model.hpp"

namespace hfpc::sim {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error("SoftHand description '" + source + "': " + what);
}

double number(const TiXmlElement& e, const char* attr, const std::string& source) {
  double v = 0.0;
  if (e.QueryDoubleAttribute(attr, &v) != TIXML_SUCCESS || !std::isfinite(v))
    fail(source, std::string("<") + e.Value() + "> needs a numeric attribute '" + attr + "'");
  return v;
}

double positive(const TiXmlElement& e, const char* attr, const std::string& source) {
  const double v = number(e, attr, source);
  if (!(v > 0.0)) fail(source, std::string("<") + e.Value() + "> " + attr + " must be > 0");
  return v;
}

Vector3 vector3(const TiXmlElement& e, const char* attr, const std::string& source) {
  const char* text = e.Attribute(attr);
  if (!text) fail(source, std::string("<") + e.Value() + "> needs a vector attribute '" + attr + "'");
  std::istringstream in(text);
  Vector3 v;
  if (!(in >> v.x() >> v.y() >> v.z()) || !v.allFinite())
    fail(source, std::string("<") + e.Value() + "> " + attr + " must be three numbers");
  std::string rest;
  if (in >> rest) fail(source, std::string("<") + e.Value() + "> " + attr + " must be three numbers");
  return v;
}

const TiXmlElement& child(const TiXmlElement& parent, const char* name, const std::string& source) {
  const TiXmlElement* c = parent.FirstChildElement(name);
  if (!c) fail(source, std::string("<") + parent.Value() + "> has no <" + name + ">");
  return *c;
}

}  // namespace

SoftHandModel SoftHandModel::from_file(const std::string& path) {
  TiXmlDocument doc(path.c_str());
  if (!doc.LoadFile()) fail(path, std::string("cannot be read or parsed: ") + doc.ErrorDesc());
  const TiXmlElement* root = doc.RootElement();
  if (!root || std::string(root->Value()) != "softhand") fail(path, "the root element is not <softhand>");
  SoftHandModel hand;
  hand.source = path;
  hand.name = root->Attribute("name") ? root->Attribute("name") : "softhand";
  const TiXmlElement& motor = child(*root, "motor", path);
  hand.motor.actuator_reduction = positive(motor, "actuator_reduction", path);
  hand.motor.tendon_torque_limit_Nm = positive(motor, "tendon_torque_limit_Nm", path);
  hand.motor.servo_gain_Nm_per_rad = positive(motor, "servo_gain_Nm_per_rad", path);
  hand.motor.servo_damping_Nms_per_rad = positive(motor, "servo_damping_Nms_per_rad", path);
  hand.motor.closing_time_s = positive(motor, "closing_time_s", path);
  const TiXmlElement& dyn = child(*root, "dynamics", path);
  hand.damping_Nms_per_rad = positive(dyn, "damping_Nms_per_rad", path);
  hand.armature_kgm2 = positive(dyn, "armature_kgm2", path);
  hand.friction = positive(dyn, "friction", path);
  hand.radius_m = positive(dyn, "radius_m", path);
  for (const TiXmlElement* f = root->FirstChildElement("finger"); f; f = f->NextSiblingElement("finger")) {
    SoftHandFinger finger;
    finger.name = f->Attribute("name") ? f->Attribute("name") : "";
    if (finger.name.empty()) fail(path, "a <finger> has no name");
    finger.root_ee_m = vector3(*f, "root_ee_m", path);
    const Vector3 x = vector3(*f, "direction_ee", path);
    const Vector3 y = vector3(*f, "flexion_axis_ee", path);
    if (std::abs(x.norm() - 1.0) > 1e-9 || std::abs(y.norm() - 1.0) > 1e-9 || std::abs(x.dot(y)) > 1e-9)
      fail(path, "finger '" + finger.name + "': direction_ee and flexion_axis_ee must be orthonormal");
    finger.R_ee_finger.col(0) = x;
    finger.R_ee_finger.col(1) = y;
    finger.R_ee_finger.col(2) = x.cross(y);
    for (const TiXmlElement* j = f->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      SoftHandJoint joint;
      const char* name = j->Attribute("name");
      const char* kind = j->Attribute("kind");
      if (!name || !kind) fail(path, "finger '" + finger.name + "': a <joint> needs name and kind");
      joint.name = finger.name + "_" + name;
      if (std::string(kind) == "abduction")
        joint.kind = FingerJointKind::abduction;
      else if (std::string(kind) == "flexion")
        joint.kind = FingerJointKind::flexion;
      else
        fail(path, "joint '" + joint.name + "': kind must be abduction or flexion");
      joint.reduction = number(*j, "reduction", path);
      if (joint.reduction == 0.0) fail(path, "joint '" + joint.name + "': reduction must not be 0");
      joint.stiffness_Nm_per_rad = positive(*j, "stiffness_Nm_per_rad", path);
      joint.lower_rad = number(*j, "lower_rad", path);
      joint.upper_rad = number(*j, "upper_rad", path);
      if (!(joint.lower_rad <= 0.0 && joint.upper_rad > 0.0))
        fail(path, "joint '" + joint.name + "': needs lower_rad <= 0 < upper_rad (the open hand rests at q = 0)");
      joint.length_m = positive(*j, "length_m", path);
      joint.mass_kg = positive(*j, "mass_kg", path);
      finger.joints.push_back(joint);
    }
    if (finger.joints.empty()) fail(path, "finger '" + finger.name + "' has no <joint>");
    hand.fingers.push_back(std::move(finger));
  }
  if (hand.fingers.empty()) fail(path, "has no <finger>");
  bool any_flexion = false;
  for (int i = 0; i < hand.num_joints(); ++i) {
    const SoftHandJoint& j = hand.joint(i);
    if (j.kind == FingerJointKind::flexion) {
      any_flexion = true;
      if (!(j.reduction > 0.0)) fail(path, "flexion joint '" + j.name + "': reduction must be > 0 (the tendon closes)");
    }
  }
  if (!any_flexion) fail(path, "has no flexion joint");
  return hand;
}

int SoftHandModel::num_joints() const {
  int n = 0;
  for (const SoftHandFinger& f : fingers) n += static_cast<int>(f.joints.size());
  return n;
}

const SoftHandJoint& SoftHandModel::joint(int i) const {
  for (const SoftHandFinger& f : fingers) {
    if (i < static_cast<int>(f.joints.size())) return f.joints[static_cast<std::size_t>(i)];
    i -= static_cast<int>(f.joints.size());
  }
  throw std::out_of_range("SoftHandModel::joint: index past the last joint");
}

std::vector<double> SoftHandModel::free_equilibrium_q_rad(double tau_syn_Nm) const {
  std::vector<double> q(static_cast<std::size_t>(num_joints()));
  for (int i = 0; i < num_joints(); ++i) {
    const SoftHandJoint& j = joint(i);
    q[static_cast<std::size_t>(i)] =
        std::clamp(j.reduction * tau_syn_Nm / j.stiffness_Nm_per_rad, j.lower_rad, j.upper_rad);
  }
  return q;
}

double SoftHandModel::tendon_length_rad(const std::vector<double>& q_rad) const {
  double L = 0.0;
  for (int i = 0; i < num_joints(); ++i) L += joint(i).reduction * q_rad[static_cast<std::size_t>(i)];
  return L;
}

double SoftHandModel::closed_tendon_length_rad() const {
  double tau_Nm = 0.0;
  for (int i = 0; i < num_joints(); ++i) {
    const SoftHandJoint& j = joint(i);
    if (j.kind == FingerJointKind::flexion)
      tau_Nm = std::max(tau_Nm, j.stiffness_Nm_per_rad * j.upper_rad / j.reduction);
  }
  return tendon_length_rad(free_equilibrium_q_rad(tau_Nm));
}

double SoftHandModel::free_tendon_torque_Nm(double closure) const {
  // L(tau) = R' clamp(E^-1 R tau) is non-decreasing in tau: bisection.
  const double target = std::clamp(closure, 0.0, 1.0) * closed_tendon_length_rad();
  double lo = 0.0, hi = 1.0;
  while (tendon_length_rad(free_equilibrium_q_rad(hi)) < target && hi < 1e6) hi *= 2.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tendon_length_rad(free_equilibrium_q_rad(mid)) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

model::BodyInertia SoftHandModel::segment_inertia(const SoftHandJoint& joint) const {
  model::BodyInertia in;
  in.mass_kg = joint.mass_kg;
  in.com_m = Vector3(0.5 * joint.length_m, 0.0, 0.0);
  const double r = radius_m, L = joint.length_m, m = joint.mass_kg;
  const double axial = 0.5 * m * r * r, across = m * (3.0 * r * r + L * L) / 12.0;
  in.inertia_com_kgm2 = Vector3(axial, across, across).asDiagonal();
  return in;
}

std::vector<Pose> SoftHandModel::segment_poses_ee(const std::vector<double>& q_rad) const {
  std::vector<Pose> poses;
  std::size_t i = 0;
  for (const SoftHandFinger& f : fingers) {
    Pose T = Pose::Identity();
    T.translation() = f.root_ee_m;
    T.linear() = f.R_ee_finger;
    for (const SoftHandJoint& j : f.joints) {
      const Vector3 axis = j.kind == FingerJointKind::abduction ? Vector3(0.0, 0.0, -1.0) : Vector3::UnitY();
      Pose turn = Pose::Identity();
      turn.linear() = Eigen::AngleAxisd(q_rad[i++], axis).toRotationMatrix();
      T = T * turn;
      poses.push_back(T);
      Pose along = Pose::Identity();
      along.translation() = Vector3(j.length_m, 0.0, 0.0);
      T = T * along;
    }
  }
  return poses;
}

model::BodyInertia SoftHandModel::inertia_in_ee(const std::vector<double>& q_rad) const {
  const std::vector<Pose> poses = segment_poses_ee(q_rad);
  model::BodyInertia total;
  for (int i = 0; i < num_joints(); ++i)
    total = model::combine(total, model::transform(segment_inertia(joint(i)), poses[static_cast<std::size_t>(i)]));
  return total;
}

}  // namespace hfpc::sim
