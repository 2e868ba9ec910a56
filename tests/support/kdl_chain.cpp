// SPDX-License-Identifier: Apache-2.0
#include "support/kdl_chain.hpp"

#include <stdexcept>
#include <vector>

#include <urdf_parser/urdf_parser.h>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/segment.hpp>

#include "support/robot_files.hpp"

namespace hfpc::test {
namespace {

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

/// The link's inertial block in the link frame (KDL: mass, centre of mass, rotational inertia about it).
KDL::RigidBodyInertia link_inertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  const KDL::Frame T_link_inertial = to_kdl(in.origin);
  const KDL::RotationalInertia I_inertial(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
  // The block's inertia about its own origin (the centre of mass), moved into the link frame.
  return T_link_inertial * KDL::RigidBodyInertia(in.mass, KDL::Vector::Zero(), I_inertial);
}

/// The inertia of `link` and of every link fixed below it that is not on the path, in `link`'s frame.
KDL::RigidBodyInertia with_fixed_children(const urdf::Link& link, const std::vector<const urdf::Link*>& path) {
  KDL::RigidBodyInertia total = link_inertia(link);
  for (const urdf::LinkSharedPtr& child : link.child_links) {
    bool on_path = false;
    for (const urdf::Link* p : path) on_path = on_path || p == child.get();
    if (on_path) continue;
    if (child->parent_joint->type != urdf::Joint::FIXED)
      throw std::runtime_error("kdl_chain_from_urdf: moving joint '" + child->parent_joint->name + "' off the path");
    total = total + to_kdl(child->parent_joint->parent_to_joint_origin_transform) * with_fixed_children(*child, path);
  }
  return total;
}

}  // namespace

namespace {

KDL::Chain chain_of(const urdf::ModelInterfaceSharedPtr& urdf_model, const std::string& source_name,
                    const std::string& base_link, const std::string& tip_link) {
  if (!urdf_model) throw std::runtime_error("kdl_chain_from_urdf: " + source_name + ": not a valid URDF");
  std::vector<const urdf::Link*> path;  // tip first
  for (urdf::LinkConstSharedPtr link = urdf_model->getLink(tip_link); link; link = link->getParent()) {
    path.push_back(link.get());
    if (link->name == base_link) break;
  }
  if (path.empty() || path.back()->name != base_link)
    throw std::runtime_error("kdl_chain_from_urdf: no chain from '" + base_link + "' to '" + tip_link + "'");
  KDL::Chain chain;
  for (auto it = path.rbegin() + 1; it != path.rend(); ++it) {
    const urdf::Joint& joint = *(*it)->parent_joint;
    const KDL::Frame f_tip = to_kdl(joint.parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(joint.name, KDL::Joint::None);
    if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
      // The axis in the parent link's frame, through the joint's origin.
      const KDL::Vector axis_parent = f_tip.M * KDL::Vector(joint.axis.x, joint.axis.y, joint.axis.z);
      kdl_joint = KDL::Joint(joint.name, f_tip.p, axis_parent / axis_parent.Norm(), KDL::Joint::RotAxis);
    } else if (joint.type != urdf::Joint::FIXED) {
      throw std::runtime_error("kdl_chain_from_urdf: joint '" + joint.name + "' is neither revolute nor fixed");
    }
    chain.addSegment(KDL::Segment((*it)->name, kdl_joint, f_tip, with_fixed_children(**it, path)));
  }
  return chain;
}

}  // namespace

KDL::Chain kdl_chain_from_urdf(const std::filesystem::path& urdf_path, const std::string& base_link,
                               const std::string& tip_link) {
  return chain_of(urdf::parseURDFFile(urdf_path.string()), urdf_path.string(), base_link, tip_link);
}

KDL::Chain kdl_chain_from_urdf_string(const std::string& urdf_xml, const std::string& source_name,
                                      const std::string& base_link, const std::string& tip_link) {
  return chain_of(urdf::parseURDF(urdf_xml), source_name, base_link, tip_link);
}

const KDL::Chain& lwr_kdl_chain() {
  static const KDL::Chain chain = kdl_chain_from_urdf(lwr_urdf_path());
  return chain;
}

}  // namespace hfpc::test
