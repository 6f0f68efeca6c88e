#include "dexhand/slip/finite_motion.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

namespace dexhand::slip {

double surface_height(const LocalSurface& s, double x, double y) {
  if (s.kind == LocalSurface::Kind::kPlane) return 0.0;
  if (!std::isfinite(s.radius) || s.radius == 0.0) {
    throw std::invalid_argument(
        "surface_height: a sphere or cylinder needs a finite, nonzero radius");
  }
  const double r = std::abs(s.radius);
  double rho2 = x * x + y * y;
  if (s.kind == LocalSurface::Kind::kCylinder) {
    if (!s.axis.allFinite() || s.axis.norm() == 0.0) {
      throw std::invalid_argument("surface_height: a cylinder's axis is zero or not finite");
    }
    const Eigen::Vector2d a = s.axis.normalized();
    const double across = -a.y() * x + a.x() * y;  // distance from the axis in the tangent plane
    rho2 = across * across;
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (rho2 > r * r) return s.radius > 0.0 ? -inf : inf;
  const double sag = r - std::sqrt(r * r - rho2);  // >= 0
  return s.radius > 0.0 ? -sag : sag;
}

Eigen::Vector3d contact_trajectory(const SpatialTransform& frame, const Twist& t, double m) {
  if (!t.allFinite() || !std::isfinite(m)) {
    throw std::invalid_argument("contact_trajectory: twist or magnitude is not finite");
  }
  const Eigen::Vector3d v = t.head<3>(), w = t.tail<3>();
  const double wn = w.norm();
  const Eigen::Vector3d x = frame.translation();
  Eigen::Vector3d xt = x - m * v;  // a translation: eq. 2.35, exact
  if (wn > 0.0) {
    // Eq. 2.33-2.35 rotate about w through the reference origin, then translate by -m v:
    // the screw's displacement to first order only, and eq. 2.42 decides at second order
    // (a rotation about a line through the contact but not along its normal read as
    // 1.7e-8 m of penetration at m = 1 mrad, 34 mm from the origin). So the inverse screw
    // displacement itself: about the axis through q = w x v / |w|^2 by -m |w| (eq. 2.34),
    // and back along it by the pitch's share, m (w.v) w / |w|^2.
    const Eigen::Matrix3d Tt = Eigen::AngleAxisd(-m * wn, w / wn).toRotationMatrix();
    const Eigen::Vector3d q = w.cross(v) / (wn * wn);
    xt = Tt * (x - q) + q - m * (w.dot(v) / (wn * wn)) * w;
  }
  return frame.rotation().transpose() * (xt - x);  // eq. 2.36-2.37
}

double finite_clearance(const LocalSurface& surface, const SpatialTransform& frame,
                        const Twist& twist, double m) {
  const Eigen::Vector3d p = contact_trajectory(frame, twist, m);  // eq. 2.38
  return p.z() - surface_height(surface, p.x(), p.y());            // eq. 2.40-2.41
}

bool finite_motion_permitted(const LocalSurface& surface, const SpatialTransform& frame,
                             const Twist& twist, double m, int steps, double tol) {
  if (steps < 1) throw std::invalid_argument("finite_motion_permitted: steps must be >= 1");
  for (int k = 1; k <= steps; ++k) {
    if (finite_clearance(surface, frame, twist, m * k / steps) < -tol) return false;
  }
  return true;
}

}  // namespace dexhand::slip
