#include "dexhand/model/urdf_to_kdl.hpp"

#include <regex>
#include <stdexcept>

namespace dexhand {

KDL::Frame to_kdl(const urdf::Pose& pose) {
  const auto& r = pose.rotation;
  const auto& p = pose.position;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w), KDL::Vector(p.x, p.y, p.z));
}

KDL::Joint to_kdl(const urdf::Joint& joint) {
  const KDL::Frame parent_to_joint = to_kdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  switch (joint.type) {
    case urdf::Joint::FIXED:
      return KDL::Joint(joint.name, KDL::Joint::Fixed);
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      // The axis is given in the joint frame; KDL wants it in the parent frame.
      return KDL::Joint(joint.name, parent_to_joint.p, parent_to_joint.M * axis,
                        KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(joint.name, parent_to_joint.p, parent_to_joint.M * axis,
                        KDL::Joint::TransAxis);
    default:
      throw std::runtime_error("joint '" + joint.name +
                               "': floating and planar joints are not supported");
  }
}

KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr& inertial) {
  if (!inertial) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = to_kdl(inertial->origin);
  // URDF gives the inertia about the COM in the axes of the inertial frame; KDL wants
  // it about the COM in the link's axes: I_link = R I R^T.
  const KDL::RotationalInertia in_inertial_axes(inertial->ixx, inertial->iyy, inertial->izz,
                                                inertial->ixy, inertial->ixz, inertial->iyz);
  const KDL::RigidBodyInertia rotated =
      origin.M * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), in_inertial_axes);
  return KDL::RigidBodyInertia(inertial->mass, origin.p, rotated.getRotationalInertia());
}

namespace {

void add_children(const urdf::LinkConstSharedPtr& link, KDL::Tree& tree,
                  const std::string& source) {
  for (const auto& child : link->child_links) {
    const auto& joint = child->parent_joint;
    KDL::Joint kdl_joint;
    try {
      kdl_joint = to_kdl(*joint);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(source + ": " + e.what());
    }
    const KDL::Segment segment(child->name, kdl_joint,
                               to_kdl(joint->parent_to_joint_origin_transform),
                               to_kdl(child->inertial));
    if (!tree.addSegment(segment, link->name)) {
      throw std::runtime_error(source + ": cannot add link '" + child->name + "' to the KDL tree");
    }
    add_children(child, tree, source);
  }
}

}  // namespace

KDL::Tree urdf_to_kdl_tree(const urdf::ModelInterface& model, const std::string& source) {
  const auto root = model.getRoot();
  if (!root) throw std::runtime_error(source + ": the URDF has no root link");
  KDL::Tree tree(root->name);
  add_children(root, tree, source);
  return tree;
}

namespace {
std::string attribute(const std::string& tag, const std::string& name) {
  const std::regex re("\\s" + name + "\\s*=\\s*([\"'])([^\"']*)\\1");
  std::smatch m;
  return std::regex_search(tag, m, re) ? m[2].str() : std::string("\x01");  // \x01: absent
}
}  // namespace

void check_joint_limits_name_both_bounds(const std::string& xml_in, const std::string& source) {
  // Strip comments, then look at each <joint ...> ... </joint> (or self-closed) element.
  const std::string xml = std::regex_replace(xml_in, std::regex("<!--[\\s\\S]*?-->"), " ");
  const std::regex joint_re("<joint\\b([^>]*?)(/>|>([\\s\\S]*?)</joint\\s*>)");
  const std::regex limit_re("<limit\\b([^>]*)>");
  for (std::sregex_iterator it(xml.begin(), xml.end(), joint_re), end; it != end; ++it) {
    const std::string head = (*it)[1].str();
    const std::string type = attribute(head, "type");
    if (type != "revolute" && type != "prismatic") continue;
    const std::string body = (*it)[3].str();
    std::smatch lm;
    if (!std::regex_search(body, lm, limit_re)) continue;  // urdfdom refuses a missing <limit>
    for (const char* bound : {"lower", "upper"}) {
      if (attribute(lm[1].str(), bound) == "\x01") {
        throw std::runtime_error("URDF '" + source + "': joint '" + attribute(head, "name") +
                                 "': <limit> has no " + bound + "= (urdfdom would read it as 0)");
      }
    }
  }
}

}  // namespace dexhand
