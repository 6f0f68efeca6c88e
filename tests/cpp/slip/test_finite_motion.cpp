// Finite motions against the local surface (seed 000 eq. 2.32-2.43, fig. 2.7): two
// frictionless contacts at the same points and normals on a concave object, a rectangle
// and a circle. Expected (fig. 2.7's text): the concave object cannot move, the
// rectangle only slides, the circle slides and turns.
#include <gtest/gtest.h>

#include <cmath>

#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/finite_motion.hpp"

namespace dexhand::slip {
namespace {

TEST(FiniteMotion, Figure27ConcaveRectangleAndCircle) {
  const double r = 0.02;
  const Eigen::Vector3d Y = Eigen::Vector3d::UnitY();
  // Contacts on top and bottom (normals +-y); the object's centre at the origin.
  const std::vector<SpatialTransform> frames = {contact_frame(r * Y, Y), contact_frame(-r * Y, -Y)};
  const Twist slide = make_twist(Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero());
  const Twist turn = make_twist(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const double m = 0.002;  // a 2 mm slide; the turns below are 0.1 rad
  auto permitted = [&](const LocalSurface& s, const Twist& t, double mag) {
    bool ok = true;
    for (const auto& f : frames) ok &= finite_motion_permitted(s, f, t, mag, 8, 1e-12);
    return ok;
  };
  // The circle's axis (the object's z) in the contact frames' tangent coordinates; both
  // frames have the same x axis (contact_frame's convention), so one axis serves.
  const Eigen::Vector3d zc = frames[0].rotation().transpose() * Eigen::Vector3d::UnitZ();
  ASSERT_TRUE((frames[1].rotation().transpose() * Eigen::Vector3d::UnitZ()).isApprox(zc) ||
              (frames[1].rotation().transpose() * Eigen::Vector3d::UnitZ()).isApprox(-zc));
  const Eigen::Vector2d axis = zc.head<2>();
  const LocalSurface circle = LocalSurface::cylinder(r, axis), concave = LocalSurface::cylinder(-r, axis);
  EXPECT_FALSE(permitted(concave, slide, m));
  EXPECT_FALSE(permitted(concave, turn, 0.1));
  EXPECT_TRUE(permitted(LocalSurface::plane(), slide, m));
  EXPECT_FALSE(permitted(LocalSurface::plane(), turn, 0.1));
  EXPECT_TRUE(permitted(circle, slide, m));
  EXPECT_TRUE(permitted(circle, turn, 0.1));
  // Lifting off is always permitted; pressing in never.
  const Twist away = make_twist(-Y, Eigen::Vector3d::Zero());
  EXPECT_GT(finite_clearance(LocalSurface::plane(), frames[0], away, m), 0.0);
  EXPECT_LT(finite_clearance(LocalSurface::plane(), frames[1], away, m), 0.0);
}

TEST(FiniteMotion, ARotationAboutALineThroughTheContactLeavesItInPlace) {
  // A contact 34 mm from the origin, normal along X; the object turns about a line
  // through the contact point tilted 9 deg from the normal (the pinch line of two
  // fingers off the contacts' normals): the contact point is on the screw's axis, so it
  // does not move at any m (a plane's clearance 0). The seed's composition (rotation about
  // the origin, then -m v) put it 1.7e-8 m into the plane at m = 1 mrad.
  const Eigen::Vector3d c(0.034, -0.001, 0.0), n = Eigen::Vector3d::UnitX();
  const SpatialTransform f = contact_frame(c, n);
  const double a = 9.0 * M_PI / 180.0;
  const Eigen::Vector3d w(std::cos(a), std::sin(a), 0.0);
  const Twist t = make_twist(-w.cross(c), w);  // v at the origin: w x (0 - c)
  for (double m : {1e-3, 0.1, 1.0}) {
    EXPECT_LT(contact_trajectory(f, t, m).norm(), 1e-15) << m;
    EXPECT_NEAR(finite_clearance(LocalSurface::plane(), f, t, m), 0.0, 1e-15) << m;
  }
  EXPECT_TRUE(finite_motion_permitted(LocalSurface::plane(), f, t, 1e-3, 8, 1e-12));
  // A screw (pitch 2 mm/rad) about the same line: the contact point moves along the line
  // by -m * pitch (the inverse motion), exactly.
  const Twist s = make_twist(-w.cross(c) + 0.002 * w, w);
  const Eigen::Vector3d p = f.rotation() * contact_trajectory(f, s, 0.5);
  EXPECT_TRUE(p.isApprox(-0.5 * 0.002 * w, 1e-12));
}

TEST(FiniteMotion, TrajectoryIsTheOppositeMotionInTheContactFrame) {
  const SpatialTransform f = contact_frame(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::UnitX());
  // Object translates by +x 1 mm: the contact point moves -1 mm along the normal.
  const Eigen::Vector3d p = contact_trajectory(f, make_twist(Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()), 0.001);
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0, 0, -0.001), 1e-12));
  EXPECT_NEAR(surface_height(LocalSurface::sphere(0.01), 0.006, 0.008), -0.01, 1e-9);  // rim
  EXPECT_NEAR(surface_height(LocalSurface::sphere(-0.01), 0.0, 0.006), 0.002, 1e-15);
  EXPECT_THROW(surface_height(LocalSurface::sphere(0.0), 0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip
