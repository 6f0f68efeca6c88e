#pragma once
/// \file
/// Finite motions against the local surface at a contact (seed 000 sec. 2.5,
/// eq. 2.32-2.43): a twist reciprocal to a contact's wrenches may or may not be a
/// possible finite motion, depending on the object's surface near the contact (fig. 2.7).
/// The object is held fixed and the contact point moves by the opposite finite motion
/// -m t (eq. 2.33-2.36); the motion is permitted if the point stays on or outside the
/// surface (eq. 2.41-2.42).

#include <Eigen/Core>

#include "dexhand/spatial/spatial_transform.hpp"
#include "dexhand/spatial/twist.hpp"

namespace dexhand::slip {

/// The object's surface near a contact, z_surface = f(x, y) in the contact frame
/// (eq. 2.39): z the outward normal, the surface through the origin.
struct LocalSurface {
  enum class Kind { kPlane, kSphere, kCylinder };
  Kind kind = Kind::kPlane;
  /// m; > 0 convex (the object bulges toward the finger: centre at z = -radius),
  /// < 0 concave. Unused for a plane.
  double radius = 0.0;
  /// A cylinder's axis direction in the tangent plane, (x, y) in the contact frame
  /// (normalised when used).
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();

  static LocalSurface plane() { return {}; }
  static LocalSurface sphere(double r) { return {Kind::kSphere, r, Eigen::Vector2d::UnitX()}; }
  static LocalSurface cylinder(double r, const Eigen::Vector2d& axis = Eigen::Vector2d::UnitX()) {
    return {Kind::kCylinder, r, axis};
  }
};

/// \brief Seed 000 eq. 2.39: the surface height f(x, y) (m). Outside the surface's
/// footprint (|(x, y)| > |radius|) a convex surface returns -inf and a concave one +inf.
/// \throws std::invalid_argument if a sphere's or cylinder's radius is 0 or not finite, or
/// a cylinder's axis is zero.
double surface_height(const LocalSurface& surface, double x, double y);

/// \brief Seed 000 eq. 2.33-2.37: the contact point after the object moves by the finite
/// motion m t, written in the contact frame (m). The point moves by -m t relative to
/// the object: the inverse of the screw displacement of t by m, i.e. rotation by -m |w|
/// (eq. 2.34, Rodrigues) about the screw's axis through q = w x v / |w|^2, then -m
/// (w.v) w / |w|^2 along it; a pure translation (w = 0) moves by -m v (eq. 2.35). (The
/// seed rotates about the reference origin and then translates by -m v, which agrees
/// to first order only; eq. 2.42 needs the second.)
/// \param[in] frame   the contact frame in the reference frame
/// \param[in] twist   [v; w] in the reference frame
/// \param[in] m       the finite magnitude (eq. 2.32)
Eigen::Vector3d contact_trajectory(const SpatialTransform& frame, const Twist& twist, double m);

/// \brief Seed 000 eq. 2.40-2.41: z_traj - z_proj (m) for the finite motion m t; >= 0 when
/// the contact point is on or outside the surface.
double finite_clearance(const LocalSurface& surface, const SpatialTransform& frame,
                        const Twist& twist, double m);

/// \brief Seed 000 eq. 2.42: whether the finite motion m t keeps the contact point outside
/// the surface, checked at \p steps evenly spaced magnitudes in (0, m] with a tolerance
/// \p tol (m) on the clearance.
bool finite_motion_permitted(const LocalSurface& surface, const SpatialTransform& frame,
                             const Twist& twist, double m, int steps = 8, double tol = 0.0);

}  // namespace dexhand::slip
