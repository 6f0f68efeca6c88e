#include "dexhand/envelop/sphere_envelop_example.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand {

std::vector<Eigen::VectorXd> SphereEnvelopExample::torques(double tau11, double tau12) const {
  Eigen::VectorXd t(2);
  t << tau11, tau12;
  return {t, t};
}

SphereEnvelopExample sphere_envelop_example(double plane_tilt, double base_angle,
                                            double finger_distance) {
  if (!(plane_tilt > 0.0 && plane_tilt < M_PI / 2)) {
    throw std::invalid_argument("sphere_envelop_example: plane tilt " +
                                std::to_string(plane_tilt) + " rad outside (0, pi/2)");
  }
  if (!std::isfinite(base_angle)) {
    throw std::invalid_argument("sphere_envelop_example: non-finite base angle");
  }
  if (!(finger_distance >= 0.0 && finger_distance < 0.2)) {
    throw std::invalid_argument("sphere_envelop_example: finger distance " +
                                std::to_string(finger_distance) + " m outside [0, 2 r)");
  }
  SphereEnvelopExample ex;
  ex.base_angle = base_angle;
  ex.finger_distance = finger_distance;
  const double r = ex.radius;
  const double mu = std::tan(ex.friction_angle);
  // Worked in the finger plane's (x, z') with z' = -z (so the in-plane angles are the
  // usual counter-clockwise ones); the base frame's x axis points along z' (palm -z).
  const double base = base_angle;
  const Eigen::Vector3d axis(0, 1, 0);  // -y mirrored by z' = -z
  for (double y0 : {ex.finger_distance / 2, -ex.finger_distance / 2}) {
    const double rho = std::sqrt(r * r - y0 * y0);  // radius of the sphere's section
    auto in_plane = [&](double x, double zp) { return Eigen::Vector3d(x, y0, -zp); };
    const double a1 = base + ex.theta1, a2 = a1 + ex.theta2;  // absolute link angles
    const Eigen::Vector2d d1(std::cos(a1), std::sin(a1)), d2(std::cos(a2), std::sin(a2));
    // Links tangent to the section circle: the corner (joint 2) lies on the bisector,
    // at rho / sin(beta / 2) from the centre, beta = pi - theta2 the angle between links;
    // the tangent points are rho / tan(beta / 2) from the corner.
    const double beta = M_PI - ex.theta2;
    const Eigen::Vector2d inward = (d2 - d1).normalized();
    const Eigen::Vector2d c2(ex.center.x(), -ex.center.z());
    const Eigen::Vector2d j2 = c2 - rho / std::sin(beta / 2) * inward;
    const double t = rho / std::tan(beta / 2);
    const Eigen::Vector2d j1 = j2 - (t + 0.06) * d1;
    const Eigen::Vector2d tip = j2 + (t + 0.03) * d2;
    const Eigen::Vector2d p1 = j2 - t * d1, p2 = j2 + t * d2;
    Eigen::Matrix3Xd origins(3, 2), axes(3, 2);
    origins.col(0) = in_plane(j1.x(), j1.y());
    origins.col(1) = in_plane(j2.x(), j2.y());
    axes.col(0) = axis;
    axes.col(1) = axis;
    FingerContacts f;
    f.jacobian.resize(6, 2);
    int link = 0;
    for (const Eigen::Vector2d& p : {p1, p2}) {
      const Eigen::Vector3d point = in_plane(p.x(), p.y());
      const Eigen::Vector3d normal = (ex.center - point).normalized();
      // Orient each 4-faced cone with a face toward the link's direction (edges 45
      // degrees off it): tangent t at 45 degrees between the link and n x link.
      const Eigen::Vector2d dl = link == 0 ? d1 : d2;
      const Eigen::Vector3d along = (in_plane(dl.x(), dl.y()) - in_plane(0, 0)).normalized();
      const Eigen::Vector3d hint = along + normal.cross(along);
      f.contacts.emplace_back(point, normal, ContactModel::kHardFinger, mu, 0.0, hint);
      f.jacobian.block(3 * link, 0, 3, 2) = revolute_point_jacobian(origins, axes, link, point);
      ++link;
    }
    ex.fingers.push_back(std::move(f));
    Eigen::Matrix3Xd pts(3, 3);
    pts.col(0) = origins.col(0);
    pts.col(1) = origins.col(1);
    pts.col(2) = in_plane(tip.x(), tip.y());
    ex.finger_points.push_back(pts);
  }
  ex.p_finger_contact = Contact(ex.center + Eigen::Vector3d(r, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                ContactModel::kHardFinger, mu);
  for (double s : {1.0, -1.0}) {
    ProjectionPlane p;
    p.push = Eigen::Vector3d(1, 0, 0);
    p.up = Eigen::Vector3d(0, s * std::sin(plane_tilt), std::cos(plane_tilt));
    p.friction_angle = ex.friction_angle;
    p.edge1 = p.edge2 = ex.p_finger_contact.point();
    ex.planes.push_back(p);
  }
  return ex;
}

}  // namespace dexhand
