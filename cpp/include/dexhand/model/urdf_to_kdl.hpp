#pragma once
/// \file
/// Our own URDF -> KDL conversion (kdl_parser is not used: in Debian it pulls in ROS 1;
/// see DESIGN.md). It follows the conventions of kdl_parser: a KDL segment per URDF
/// link, whose joint is the link's parent joint placed at the joint origin, and whose
/// inertia is the URDF <inertial> moved into the link frame.

#include <string>

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/tree.hpp>
#include <urdf_model/model.h>

namespace dexhand {

/// URDF pose -> KDL frame.
KDL::Frame to_kdl(const urdf::Pose& pose);

/// URDF joint -> KDL joint, in the parent link's frame. Revolute and continuous ->
/// RotAxis, prismatic -> TransAxis, fixed -> Fixed.
/// \throws std::runtime_error for floating and planar joints, which a hand does not have.
KDL::Joint to_kdl(const urdf::Joint& joint);

/// URDF inertial (mass, COM origin, inertia tensor in the inertial frame) -> KDL rigid
/// body inertia in the link frame (COM offset, rotational inertia about the COM rotated
/// into link axes). A null inertial gives zero inertia.
KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr& inertial);

/// \brief The whole URDF model as a KDL tree rooted at its root link.
/// \throws std::runtime_error with \p source (a file name, for the message) on a joint
///         KDL cannot represent.
KDL::Tree urdf_to_kdl_tree(const urdf::ModelInterface& model, const std::string& source);

/// \brief Check, on the URDF text, that every revolute and prismatic joint's <limit> names
/// both bounds: urdfdom reads a missing lower or upper attribute as 0 without a word, so a
/// misspelt `lowr=` turns [-0.6, 0.6] rad into [0, 0.6]. (XML comments are skipped.)
/// \throws std::runtime_error naming \p source, the joint and the missing attribute.
void check_joint_limits_name_both_bounds(const std::string& urdf_xml, const std::string& source);

}  // namespace dexhand
