#include "dexhand/model/link_point_jacobian.hpp"

#include <stdexcept>

#include <Eigen/Geometry>
#include <kdl/frames.hpp>

namespace dexhand {

LinkRef find_link(const HandModel& model, const std::string& link_name) {
  for (int f = 0; f < model.num_fingers(); ++f) {
    const KDL::Chain& chain = model.chain(f);
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
      if (chain.getSegment(i).getName() == link_name) return LinkRef{f, static_cast<int>(i)};
    }
  }
  throw std::invalid_argument("link_point_jacobian: no finger chain has a link '" + link_name +
                              "'");
}

void link_point_jacobian_into(const HandModel& model, const JointVector& q, const LinkRef& link,
                              const Eigen::Vector3d& point_in_link, Eigen::Vector3d& point,
                              Eigen::Matrix<double, 3, kJointsPerFinger>& jacobian,
                              Eigen::Matrix3d& rotation) noexcept {
  const int f = link.finger;
  const KDL::Chain& chain = model.chain(f);
  Eigen::Matrix<double, 3, kJointsPerFinger> axes, origins;
  KDL::Frame X = KDL::Frame::Identity();
  int j = 0;
  for (int i = 0; i <= link.segment; ++i) {
    const KDL::Segment& seg = chain.getSegment(static_cast<unsigned>(i));
    const bool movable = seg.getJoint().getType() != KDL::Joint::Fixed;
    double qi = 0.0;
    if (movable) {
      const KDL::Vector a = X.M * seg.getJoint().JointAxis();
      const KDL::Vector o = X * seg.getJoint().JointOrigin();
      axes.col(j) << a.x(), a.y(), a.z();
      origins.col(j) << o.x(), o.y(), o.z();
      qi = q[f * kJointsPerFinger + j];
    }
    X = X * seg.pose(qi);
    if (movable) ++j;
  }
  const KDL::Vector p = X * KDL::Vector(point_in_link.x(), point_in_link.y(), point_in_link.z());
  point << p.x(), p.y(), p.z();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation(r, c) = X.M(static_cast<unsigned>(r), static_cast<unsigned>(c));
  }
  jacobian.setZero();
  for (int k = 0; k < j; ++k) {
    const Eigen::Vector3d a = axes.col(k), o = origins.col(k);
    jacobian.col(k) = a.cross(point - o);
  }
}

LinkPointJacobian link_point_jacobian(const HandModel& model, const JointVector& q,
                                      const std::string& link_name,
                                      const Eigen::Vector3d& point_in_link) {
  if (!q.allFinite()) throw std::invalid_argument("link_point_jacobian: non-finite q");
  if (!point_in_link.allFinite()) {
    throw std::invalid_argument("link_point_jacobian: non-finite point");
  }
  const LinkRef link = find_link(model, link_name);
  LinkPointJacobian out;
  out.finger = link.finger;
  Eigen::Matrix3d rotation;
  link_point_jacobian_into(model, q, link, point_in_link, out.point, out.jacobian, rotation);
  return out;
}

}  // namespace dexhand
