// Preferred twists and the motion they leave (seed 000 eq. 3.1-3.3) and the gravity
// strategy (eq. 3.5-3.7). Expected values: motions worked out by hand for axis-aligned
// contacts (stated per test), a grid search over the hand angles, and the rotation of
// the hand applied to gravity.
#include <cmath>

#include <gtest/gtest.h>

#include "dexhand/slip/gravity_strategy.hpp"
#include "dexhand/slip/permissible_twists.hpp"
#include "dexhand/slip/preferred_twists.hpp"
#include "dexhand/spatial/virtual_coefficient.hpp"

namespace dexhand::slip {
namespace {

const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY();
constexpr double b = 0.03, h = 0.01;

TEST(PreferredTwists, ThreeFrictionlessContactsLeaveAUniqueSlideUnderGravity) {
  // A planar block, frictionless contacts at (-b, 0) on the left face and (b, +-h) on
  // the right: v_x = 0 and w_z = 0 are forced, v_y is free. Gravity -y: the unique twist
  // is v = -y (eq. 3.2, a controllable slip).
  const std::vector<SpatialTransform> frames = {contact_frame(-b * X, -X),
                                                contact_frame(b * X + h * Y, X),
                                                contact_frame(b * X - h * Y, X)};
  const ConstraintState s(3, ContactType::kPointWithoutFriction);
  const TwistCone cone = permissible_twists(frames, s).intersect(planar_motion_cone());
  const SlipMotion m = slip_motion(cone, make_wrench(-2.0 * Y, Eigen::Vector3d::Zero()));
  ASSERT_EQ(m.outcome, SlipOutcome::kUniqueTwist);
  EXPECT_TRUE(m.twist.isApprox(make_twist(-Y, Eigen::Vector3d::Zero()), 1e-15));
  // Pushing into the fingers along x: nothing gives (held).
  EXPECT_EQ(slip_motion(cone, make_wrench(X, Eigen::Vector3d::Zero())).outcome, SlipOutcome::kHeld);
  // A zero wrench prefers nothing.
  EXPECT_EQ(slip_motion(cone, Wrench::Zero()).outcome, SlipOutcome::kHeld);
}

TEST(PreferredTwists, TwoFrictionlessFingersLeaveSlideAndSpinInfinitesimally) {
  // Opposite faces, frictionless: v_x = 0, and any w_z (rotation about points of the
  // contact line moves the contacts tangentially); under gravity the closure of T holds
  // v_y < 0 with any w_z: more than one twist. (Flat faces forbid the rotation as a
  // finite motion, eq. 2.43: test_finite_motion.)
  const std::vector<SpatialTransform> frames = {contact_frame(-b * X, -X), contact_frame(b * X, X)};
  const TwistCone cone =
      permissible_twists(frames, ConstraintState(2, ContactType::kPointWithoutFriction))
          .intersect(planar_motion_cone());
  const SlipMotion m = slip_motion(cone, make_wrench(-Y, Eigen::Vector3d::Zero()));
  EXPECT_EQ(m.outcome, SlipOutcome::kMultipleTwists);
  EXPECT_EQ(m.closure.lineality.size(), 1u);  // the spin w_z
  EXPECT_EQ(m.closure.rays.size(), 1u);       // the slide v_y < 0
}

TEST(PreferredTwists, TwoStickingFingersHoldAPlanarBlock) {
  const std::vector<SpatialTransform> frames = {contact_frame(-b * X, -X), contact_frame(b * X, X)};
  const TwistCone cone =
      permissible_twists(frames, ConstraintState(2, ContactType::kPointWithFriction))
          .intersect(planar_motion_cone());
  EXPECT_EQ(slip_motion(cone, make_wrench(-Y, Eigen::Vector3d::Zero())).outcome, SlipOutcome::kHeld);
  // In 3D the same two point contacts leave the rotation about their line: a moment
  // about x turns the object (unique up to sign choice: the preferred half).
  const TwistCone cone3 =
      permissible_twists(frames, ConstraintState(2, ContactType::kPointWithFriction));
  const SlipMotion m = slip_motion(cone3, make_wrench(Eigen::Vector3d::Zero(), X));
  ASSERT_EQ(m.outcome, SlipOutcome::kUniqueTwist);
  EXPECT_TRUE(m.twist.isApprox(make_twist(Eigen::Vector3d::Zero(), X), 1e-15));
  // Two soft fingers resist it: held.
  const TwistCone soft = permissible_twists(frames, ConstraintState(2, ContactType::kSoftFinger));
  EXPECT_EQ(slip_motion(soft, make_wrench(Eigen::Vector3d::Zero(), X)).outcome, SlipOutcome::kHeld);
}

TEST(PreferredTwists, OptimalExternalWrenchMaximisesTheVirtualCoefficient) {
  const Twist td = make_twist(-Y, Eigen::Vector3d::Zero());
  const std::vector<Wrench> w = {make_wrench(X, Eigen::Vector3d::Zero()),
                                 make_wrench(-Y, Eigen::Vector3d::Zero()),
                                 make_wrench(-0.5 * Y, Eigen::Vector3d::Zero()),
                                 make_wrench(-Y, Eigen::Vector3d(0, 0, 1))};
  EXPECT_EQ(optimal_external_wrench(w, td), (std::vector<int>{1, 3}));  // tie: moment does no work
  EXPECT_THROW(optimal_external_wrench({}, td), std::invalid_argument);
}

TEST(GravityStrategy, WrenchIsTheHandRotationAppliedToGravity) {
  const double m = 0.3, g = 9.81;
  for (double th : {-1.2, -0.3, 0.0, 0.7}) {
    for (double ph : {-2.5, -0.4, 0.0, 1.1, 3.0}) {
      const Wrench w = gravity_wrench(th, ph, m, g);
      const Eigen::Matrix3d R = gravity_hand_rotation(th, ph);
      EXPECT_TRUE(w.head<3>().isApprox(R.transpose() * Eigen::Vector3d(0, 0, -m * g), 1e-14));
      EXPECT_TRUE(w.tail<3>().isZero(0.0));
    }
  }
  // Eq. 3.4 at theta = phi = 0.
  EXPECT_TRUE(gravity_wrench(0, 0, m, g).isApprox(make_wrench({0, 0, -m * g}, {0, 0, 0})));
}

TEST(GravityStrategy, AnglesOfEq37BeatAGridSearch) {
  const double m = 0.2;
  const Twist td = make_twist(Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(0.1, 0, 0));
  const GravityAngles a = gravity_strategy_angles(td);
  const double best = gravity_work(a.theta, a.phi, m, td);
  EXPECT_NEAR(best, m * 9.81 * td.head<3>().norm(), 1e-12);
  double grid_best = -1e9;
  for (int i = 0; i <= 180; ++i)
    for (int j = 0; j < 360; ++j)
      grid_best = std::max(grid_best, gravity_work(-M_PI / 2 + M_PI * i / 180, -M_PI + M_PI * j / 180, m, td));
  EXPECT_GE(best, grid_best - 1e-12);
  EXPECT_LT(best - grid_best, 1e-3 * best);  // the grid comes close
  EXPECT_THROW(gravity_strategy_angles(make_twist(Eigen::Vector3d::Zero(), X)), std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip
