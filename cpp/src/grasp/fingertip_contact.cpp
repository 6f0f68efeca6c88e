#include "dexhand/grasp/fingertip_contact.hpp"

#include <algorithm>
#include <cmath>

#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand {

namespace {

// c outside a solid whose closest point to c is \p clamped (c itself when inside): the
// contact there, with the outward normal and the distance. False when c is inside.
bool outside(const Eigen::Vector3d& c, const Eigen::Vector3d& clamped, Eigen::Vector3d& point,
             Eigen::Vector3d& outward, double& distance) noexcept {
  const Eigen::Vector3d d = c - clamped;
  const double n = d.norm();
  if (!(n > 1e-12)) return false;
  point = clamped;
  outward = d / n;
  distance = n;
  return true;
}

// Closest point on a solid box (half extents h) to c, both in object coordinates, with
// the outward normal there and the signed distance (negative inside).
void closest_on_box(const Eigen::Vector3d& c, const Eigen::Vector3d& h, Eigen::Vector3d& point,
                    Eigen::Vector3d& outward, double& distance) noexcept {
  const Eigen::Vector3d clamped = c.cwiseMax(-h).cwiseMin(h);
  if (outside(c, clamped, point, outward, distance)) return;
  // Inside: leave through the nearest face.
  const Eigen::Vector3d depth = h - c.cwiseAbs();
  int axis = 0;
  depth.minCoeff(&axis);
  outward.setZero();
  outward[axis] = c[axis] >= 0.0 ? 1.0 : -1.0;
  point = c;
  point[axis] = outward[axis] * h[axis];
  distance = -depth[axis];
}

void closest_on_cylinder(const Eigen::Vector3d& c, double r, double hz, Eigen::Vector3d& point,
                         Eigen::Vector3d& outward, double& distance) noexcept {
  const double rho = std::hypot(c.x(), c.y());
  const Eigen::Vector2d radial = rho > 1e-12 ? Eigen::Vector2d(c.x() / rho, c.y() / rho)
                                             : Eigen::Vector2d(1.0, 0.0);
  const double rho_c = std::min(rho, r);
  const double z_c = std::clamp(c.z(), -hz, hz);
  const Eigen::Vector3d clamped(radial.x() * rho_c, radial.y() * rho_c, z_c);
  if (outside(c, clamped, point, outward, distance)) return;
  const double side = r - rho, cap = hz - std::abs(c.z());
  if (side <= cap) {
    point = Eigen::Vector3d(radial.x() * r, radial.y() * r, c.z());
    outward = Eigen::Vector3d(radial.x(), radial.y(), 0.0);
    distance = -side;
  } else {
    const double s = c.z() >= 0.0 ? 1.0 : -1.0;
    point = Eigen::Vector3d(c.x(), c.y(), s * hz);
    outward = Eigen::Vector3d(0.0, 0.0, s);
    distance = -cap;
  }
}

}  // namespace

FingertipContact fingertip_contact(const ObjectModel& object, const Eigen::Isometry3d& pose,
                                   const Eigen::Vector3d& centre, double radius) noexcept {
  const Eigen::Vector3d c = pose.inverse() * centre;  // object coordinates
  Eigen::Vector3d point, outward;
  double distance = 0.0;
  switch (object.shape) {
    case ObjectModel::Shape::kSphere: {
      const double n = c.norm();
      outward = n > 1e-12 ? Eigen::Vector3d(c / n) : Eigen::Vector3d::UnitX();
      point = object.half_extents.x() * outward;
      distance = n - object.half_extents.x();
      break;
    }
    case ObjectModel::Shape::kCylinder:
      closest_on_cylinder(c, object.half_extents.x(), object.half_extents.z(), point, outward,
                          distance);
      break;
    case ObjectModel::Shape::kBox:
    default:
      closest_on_box(c, object.half_extents, point, outward, distance);
      break;
  }
  FingertipContact out;
  out.point = pose * point;
  out.normal = -(pose.linear() * outward);
  out.gap = distance - radius;
  return out;
}

Eigen::Matrix<double, 3, kJointsPerFinger> contact_point_jacobian(
    const FingerJacobian& tip_jacobian, const Eigen::Vector3d& normal, double radius) noexcept {
  const Eigen::Vector3d r = radius * normal;
  return tip_jacobian.topRows<3>() - skew(r) * tip_jacobian.bottomRows<3>();
}

}  // namespace dexhand
