// SPDX-License-Identifier: Apache-2.0
#include "model/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

namespace hfpc::model {
namespace {

Pose to_pose(const urdf::Pose& p) {
  Pose out = Pose::Identity();
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  out.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return out;
}

/// The link's own inertial block, in the link frame (zero when it has none).
BodyInertia link_inertia(const urdf::Link& link) {
  BodyInertia out;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  Matrix3 I_local;
  I_local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Pose T_link_inertial = to_pose(in.origin);
  out.mass_kg = in.mass;
  out.com_m = T_link_inertial.translation();
  out.inertia_com_kgm2 = T_link_inertial.linear() * I_local * T_link_inertial.linear().transpose();
  return out;
}

/// A link's inertia tensor must be physically possible: positive-definite, and its principal moments must satisfy
/// the triangle inequality (I_1 + I_2 >= I_3 for every ordering; equality is a lamina or a rod). MuJoCo refuses a
/// body that breaks either later, naming no link. A relative 1e-9 of the trace tolerates rounding in the file.
void check_inertia(const urdf::Link& link, const std::string& source_name) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  auto fail = [&](const std::string& what) { return ModelError(source_name + ": link '" + link.name + "': " + what); };
  if (!I.allFinite() || !std::isfinite(in.mass)) throw fail("inertial has a non-finite mass or inertia");
  if (in.mass == 0.0 && I.isZero(0.0)) return;  // a massless marker link
  if (!(in.mass > 0.0)) throw fail("mass " + std::to_string(in.mass) + " kg is not positive");
  const Vector3 moments = Eigen::SelfAdjointEigenSolver<Matrix3>(I, Eigen::EigenvaluesOnly).eigenvalues();
  std::ostringstream list;
  list << moments(0) << ", " << moments(1) << ", " << moments(2) << " kg m^2";
  if (!(moments(0) > 0.0)) throw fail("inertia tensor is not positive-definite (principal moments " + list.str() + ")");
  // Sorted ascending, so the one inequality that can fail is I_1 + I_2 >= I_3.
  const double tolerance = 1e-9 * moments.sum();
  if (moments(0) + moments(1) < moments(2) - tolerance)
    throw fail("inertia breaks the triangle inequality: principal moments " + list.str() + ", " +
               "the two smaller sum to less than the largest");
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "of unknown type";
  }
}

bool is_moving(const urdf::Joint& j) { return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS; }

/// A moving joint's position range (infinite for a continuous one), velocity and effort limits, checked.
struct JointLimitRow {
  double lo, hi, vel, eff;
};

JointLimitRow joint_limits(const urdf::Joint& joint, const std::string& source_name) {
  auto fail = [&](const std::string& what) { return ModelError(source_name + ": " + what); };
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  double vel = 0.0;
  double eff = 0.0;
  if (joint.limits) {
    if (joint.type == urdf::Joint::REVOLUTE) {
      lo = joint.limits->lower;
      hi = joint.limits->upper;
    }
    vel = joint.limits->velocity;
    eff = joint.limits->effort;
  }
  if (!(lo < hi)) throw fail("joint '" + joint.name + "' has an empty position range");
  if (!(vel > 0.0) || !(eff > 0.0))
    throw fail("joint '" + joint.name + "' needs <limit> with velocity > 0 and effort > 0");
  return {lo, hi, vel, eff};
}

/// A link of the chain with its place: every path link, plus links fixed below a path link off the path.
struct LinkEntry {
  urdf::LinkConstSharedPtr link;
  int body;
  Pose T_body_link;
  int parent_entry;  // index into entries, -1 for the base link
};

/// The chain's links with their bodies (path_body, path_T_body_link: the path's), the fixed branches off the path
/// added below their path link (their mass counts too); a moving joint off the path is refused.
std::vector<LinkEntry> link_entries(const std::vector<urdf::LinkConstSharedPtr>& path,
                                    const std::vector<int>& path_body, const std::vector<Pose>& path_T_body_link,
                                    const std::string& source_name) {
  const urdf::LinkConstSharedPtr& tip = path.back();
  auto fail = [&](const std::string& what) { return ModelError(source_name + ": " + what); };
  std::vector<LinkEntry> entries;
  for (std::size_t i = 0; i < path.size(); ++i)
    entries.push_back({path[i], path_body[i], path_T_body_link[i], static_cast<int>(i) - 1});
  std::function<void(const urdf::LinkConstSharedPtr&, int)> add_fixed_branches =
      [&](const urdf::LinkConstSharedPtr& link, int entry_index) {
        for (const urdf::LinkSharedPtr& child : link->child_links) {
          const bool on_path = std::find(path.begin(), path.end(), child) != path.end();
          if (on_path) continue;
          if (link == tip) continue;  // links past the tip are ignored
          const urdf::Joint& joint = *child->parent_joint;
          if (joint.type != urdf::Joint::FIXED)
            throw fail("not a serial chain: moving joint '" + joint.name + "' branches off at link '" + link->name +
                       "'");
          const LinkEntry& parent = entries[static_cast<std::size_t>(entry_index)];
          entries.push_back(
              {child, parent.body, parent.T_body_link * to_pose(joint.parent_to_joint_origin_transform), entry_index});
          add_fixed_branches(child, static_cast<int>(entries.size()) - 1);
        }
      };
  for (std::size_t i = 0; i < path.size(); ++i) add_fixed_branches(path[i], static_cast<int>(i));

  return entries;
}

/// The inertia of everything rigidly attached past entry f on its body, in f's frame.
BodyInertia subtree_inertia(const std::vector<LinkEntry>& entries, std::size_t f) {
  BodyInertia sum;
  const Pose T_frame_body = entries[f].T_body_link.inverse();
  for (std::size_t l = 0; l < entries.size(); ++l) {
    if (entries[l].body != entries[f].body) continue;
    bool below = false;
    for (int e = static_cast<int>(l); e >= 0 && entries[static_cast<std::size_t>(e)].body == entries[f].body;
         e = entries[static_cast<std::size_t>(e)].parent_entry) {
      if (static_cast<std::size_t>(e) == f) {
        below = true;
        break;
      }
    }
    if (below) sum = combine(sum, transform(link_inertia(*entries[l].link), T_frame_body * entries[l].T_body_link));
  }
  return sum;
}

/// The frame of a chain link: its body and pose there, its parent link and joint origin, its own inertial.
Frame frame_of(const LinkEntry& e) {
  const Pose T_parent_link =
      e.parent_entry < 0 ? Pose::Identity() : to_pose(e.link->parent_joint->parent_to_joint_origin_transform);
  return {e.link->name, e.body, e.T_body_link, e.parent_entry, T_parent_link, link_inertia(*e.link)};
}

}  // namespace

BodyInertia combine(const BodyInertia& a, const BodyInertia& b) {
  BodyInertia out;
  out.mass_kg = a.mass_kg + b.mass_kg;
  if (out.mass_kg <= 0.0) return out;
  out.com_m = (a.mass_kg * a.com_m + b.mass_kg * b.com_m) / out.mass_kg;
  auto shifted = [&](const BodyInertia& x) {
    const Vector3 d = x.com_m - out.com_m;
    return Matrix3(x.inertia_com_kgm2 + x.mass_kg * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
  };
  out.inertia_com_kgm2 = shifted(a) + shifted(b);
  return out;
}

BodyInertia transform(const BodyInertia& inertia_c, const Pose& T_p_c) {
  BodyInertia out;
  out.mass_kg = inertia_c.mass_kg;
  out.com_m = T_p_c * inertia_c.com_m;
  out.inertia_com_kgm2 = T_p_c.linear() * inertia_c.inertia_com_kgm2 * T_p_c.linear().transpose();
  return out;
}

RobotModel RobotModel::from_urdf_file(const std::filesystem::path& urdf_path, const ModelOptions& options) {
  std::ifstream in(urdf_path);
  if (!in) throw ModelError(urdf_path.string() + ": cannot open the robot description (missing or unreadable)");
  std::stringstream text;
  text << in.rdbuf();
  return from_urdf_string(text.str(), urdf_path.string(), options);
}

RobotModel RobotModel::from_urdf_string(const std::string& urdf_xml, const std::string& source_name,
                                        const ModelOptions& options) {
  auto fail = [&](const std::string& what) { return ModelError(source_name + ": " + what); };
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_xml);
  if (!urdf_model) throw fail("not a valid URDF (malformed XML or missing robot, link or joint elements)");
  const urdf::LinkConstSharedPtr base =
      options.base_link.empty() ? urdf_model->getRoot() : urdf_model->getLink(options.base_link);
  if (!base) throw fail("no link named '" + options.base_link + "' (the requested base)");
  const urdf::LinkConstSharedPtr tip = urdf_model->getLink(options.tip_link);
  if (!tip) throw fail("no link named '" + options.tip_link + "' (the requested tip)");

  // The path base -> tip, walked up from the tip.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tip; link; link = link->getParent()) {
    path.insert(path.begin(), link);
    if (link == base) break;
  }
  if (path.front() != base)
    throw fail("not a serial chain from '" + base->name + "' to '" + options.tip_link +
               "': the tip is not below the base");

  RobotModel model;
  model.source_ = source_name;
  model.gravity_b_ = options.gravity_b;

  // Assign every path link to a body: -1 before the first moving joint, then one body per moving joint.
  std::vector<int> path_body(path.size(), -1);
  std::vector<Pose> path_T_body_link(path.size(), Pose::Identity());
  int num_moving = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const urdf::Joint& joint = *path[i]->parent_joint;
    const Pose origin = to_pose(joint.parent_to_joint_origin_transform);
    if (is_moving(joint)) {
      if (num_moving == kNumJoints)
        throw fail("not a 7-joint chain: more than 7 moving joints from '" + base->name + "' to '" + options.tip_link +
                   "'");
      const std::size_t k = static_cast<std::size_t>(num_moving);
      model.joint_names_[k] = joint.name;
      model.body_names_[k] = path[i]->name;
      model.joint_origin_[k] = path_T_body_link[i - 1] * origin;
      const Vector3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (axis.norm() < 1e-9) throw fail("joint '" + joint.name + "' has a zero axis");
      model.joint_axis_[k] = axis.normalized();
      if (!path[i]->inertial)
        throw fail("link '" + path[i]->name + "' after moving joint '" + joint.name +
                   "' has no <inertial> (missing inertia)");
      const JointLimitRow row = joint_limits(joint, source_name);
      model.limits_.position_min_rad[num_moving] = row.lo;
      model.limits_.position_max_rad[num_moving] = row.hi;
      model.limits_.velocity_max_rad_s[num_moving] = row.vel;
      model.limits_.torque_max_Nm[num_moving] = row.eff;
      path_body[i] = num_moving;
      path_T_body_link[i] = Pose::Identity();
      ++num_moving;
    } else if (joint.type == urdf::Joint::FIXED) {
      path_body[i] = path_body[i - 1];
      path_T_body_link[i] = path_T_body_link[i - 1] * origin;
    } else {
      throw fail("joint '" + joint.name + "' is " + joint_type_name(joint.type) +
                 ": only revolute, continuous and fixed joints are supported");
    }
  }
  if (num_moving != kNumJoints)
    throw fail("not a 7-joint chain: " + std::to_string(num_moving) + " moving joints from '" + base->name + "' to '" +
               options.tip_link + "'");

  const std::vector<LinkEntry> entries = link_entries(path, path_body, path_T_body_link, source_name);
  for (const LinkEntry& e : entries) check_inertia(*e.link, source_name);
  for (const LinkEntry& e : entries) {
    model.frames_.push_back(frame_of(e));
    if (e.body >= 0) {
      const std::size_t k = static_cast<std::size_t>(e.body);
      model.body_inertia_[k] = combine(model.body_inertia_[k], transform(link_inertia(*e.link), e.T_body_link));
    }
  }
  for (std::size_t f = 0; f < entries.size(); ++f) model.frame_subtree_inertia_.push_back(subtree_inertia(entries, f));

  return model;
}

FrameId RobotModel::frame_id(std::string_view name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return static_cast<FrameId>(i);
  std::string known;
  for (const Frame& f : frames_) known += (known.empty() ? "" : ", ") + f.name;
  throw ModelError(source_ + ": no frame named '" + std::string(name) + "' (known: " + known + ")");
}

bool RobotModel::has_frame(std::string_view name) const {
  for (const Frame& f : frames_)
    if (f.name == name) return true;
  return false;
}

BodyInertia RobotModel::inertia_past_frame(FrameId id) const {
  return frame_subtree_inertia_[static_cast<std::size_t>(id)];
}

}  // namespace hfpc::model
