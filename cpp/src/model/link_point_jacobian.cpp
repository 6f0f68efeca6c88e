#include "dexhand/model/link_point_jacobian.hpp"

#include <stdexcept>

#include <Eigen/Geometry>
#include <kdl/frames.hpp>

namespace dexhand {

LinkPointJacobian link_point_jacobian(const HandModel& model, const JointVector& q,
                                      const std::string& link_name,
                                      const Eigen::Vector3d& point_in_link) {
  if (!q.allFinite()) throw std::invalid_argument("link_point_jacobian: non-finite q");
  if (!point_in_link.allFinite()) {
    throw std::invalid_argument("link_point_jacobian: non-finite point");
  }
  for (int f = 0; f < model.num_fingers(); ++f) {
    const KDL::Chain& chain = model.chain(f);
    int target = -1;
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
      if (chain.getSegment(i).getName() == link_name) target = static_cast<int>(i);
    }
    if (target < 0) continue;
    LinkPointJacobian out;
    out.finger = f;
    Eigen::Matrix<double, 3, kJointsPerFinger> axes, origins;
    KDL::Frame X = KDL::Frame::Identity();
    int j = 0;
    for (int i = 0; i <= target; ++i) {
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
    out.point << p.x(), p.y(), p.z();
    for (int k = 0; k < j; ++k) {
      const Eigen::Vector3d a = axes.col(k), o = origins.col(k);
      out.jacobian.col(k) = a.cross(out.point - o);
    }
    return out;
  }
  throw std::invalid_argument("link_point_jacobian: no finger chain has a link '" + link_name +
                              "'");
}

}  // namespace dexhand
