// object_law(): seed 003's computed torque on the object, checked against its equation
// written out here (the rotation error from a quaternion, not from the law's AngleAxis).
#include <gtest/gtest.h>

#include <cmath>

#include "dexhand/control/object_law.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

TEST(ObjectLaw, AccelerationAndWrenchFollowSeed003) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  c.ki_position = c.ki_rotation = 0.0;
  ObjectReference ref;
  ref.pose = fx.pose0;
  ref.twist << 0.01, 0.0, -0.02, 0.1, 0.0, 0.05;
  ref.acceleration << 0.3, -0.2, 0.1, 1.0, 2.0, -1.0;
  // Measured: 1 mm off along x, turned 0.02 rad about z, moving.
  const double angle = 0.02;
  fx.ctx.object_pose = fx.pose0;
  fx.ctx.object_pose.translation() += Eigen::Vector3d(0.001, 0.0, 0.0);
  fx.ctx.object_pose.linear() =
      Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix() * fx.pose0.linear();
  fx.ctx.object_twist << 0.02, 0.01, 0.0, 0.0, 0.3, 0.0;
  ObjectLawState state;
  ObjectLawOutput out;
  object_law(fx.ctx, c, fx.sphere, ref, true, state, out);

  const Eigen::Vector3d e_p(0.001, 0.0, 0.0), e_r(0.0, 0.0, angle);
  const Eigen::Vector3d e_v = fx.ctx.object_twist.head<3>() - ref.twist.head<3>();
  const Eigen::Vector3d e_w = fx.ctx.object_twist.tail<3>() - ref.twist.tail<3>();
  EXPECT_TRUE(out.position_error.isApprox(e_p, 1e-12));
  EXPECT_NEAR((out.rotation_error - e_r).norm(), 0.0, 1e-12);
  const Eigen::Vector3d a = ref.acceleration.head<3>() - c.kv_position * e_v - c.kp_position * e_p;
  const Eigen::Vector3d alpha =
      ref.acceleration.tail<3>() - c.kv_rotation * e_w - c.kp_rotation * e_r;
  EXPECT_NEAR((out.linear_acceleration - a).norm(), 0.0, 1e-12);
  EXPECT_NEAR((out.angular_acceleration - alpha).norm(), 0.0, 1e-10);
  // G f = [m (a - g); I alpha + w x I w - W (K_rs e_r + D_rs e_w)] (the sphere's I is
  // isotropic; W from the three contact points, LeverWeight... below checks it).
  const Eigen::Vector3d w = fx.ctx.object_twist.tail<3>();
  const Eigen::Matrix3d I = fx.sphere.inertia;
  EXPECT_NEAR((out.wrench.head<3>() - fx.sphere.mass * (a - fx.data.gravity_vector)).norm(), 0.0, 1e-12);
  const Eigen::Matrix3d W = contact_lever_weight(fx.ctx, c.grasp_fingers);
  const Eigen::Vector3d m = I * alpha + w.cross(I * w) -
                            W * (c.object_rotation_stiffness * e_r + c.object_rotation_damping * e_w);
  EXPECT_NEAR((out.wrench.tail<3>() - m).norm(), 0.0, 1e-12);

  // HOLD (no feed-forward): a = -K_v e_v - K_u e_p.
  object_law(fx.ctx, c, fx.sphere, ref, false, state, out);
  EXPECT_NEAR((out.linear_acceleration - (-c.kv_position * e_v - c.kp_position * e_p)).norm(), 0.0, 1e-12);
}

TEST(ObjectLaw, IntegralActionAccumulatesAndIsBoundedLikeTheAcceleration) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  c.kp_position = c.kv_position = 1e-9;  // isolate the integral term
  c.ki_position = 500.0;
  c.ki_rotation = 0.0;
  ObjectReference ref;
  ref.pose = fx.pose0;
  fx.ctx.object_pose.translation() = fx.pose0.translation() + Eigen::Vector3d(0.0, 0.002, 0.0);
  ObjectLawState state;
  ObjectLawOutput out;
  for (int k = 0; k < 3; ++k) object_law(fx.ctx, c, fx.sphere, ref, false, state, out);
  // Three ticks: integral = 3 dt e_p, a = -K_i integral (well inside the bound).
  EXPECT_NEAR(state.position_integral.y(), 3 * c.dt * 0.002, 1e-15);
  EXPECT_NEAR(out.linear_acceleration.y(), -c.ki_position * 3 * c.dt * 0.002, 1e-9);
  // Long enough to wind up: the integral stops where K_i |integral| = a_max.
  for (int k = 0; k < 100000; ++k) object_law(fx.ctx, c, fx.sphere, ref, false, state, out);
  EXPECT_NEAR(c.ki_position * state.position_integral.norm(), c.max_object_acceleration, 1e-9);
  EXPECT_LE(out.linear_acceleration.norm(), c.max_object_acceleration * (1 + 1e-12));
}

// The stiffness's shape from the contacts' lever arms: S = sum |d|^2 I - d d^T about the
// centroid, here in closed form for points on a line and for an equilateral triangle.
TEST(ObjectLaw, LeverWeightIsZeroAboutTheLineTheContactsLieOnAndIsotropicInTheirPlane) {
  testing::TickFixture fx;
  const unsigned fingers = fx.config.grasp_fingers;
  // A card pinched at its mid-line: thumb at y = -13.5 mm, index -27, middle 0, all at
  // the same z; 0 across the line -> W about palm y is 0, about x and z it is 1
  // (|d|^2 I - d d^T with every d along y: (sum d_y^2) (I - e_y e_y^T)).
  const double y[3] = {-0.0135, -0.027, 0.0};
  for (int f = 0; f < 3; ++f) fx.ctx.contact[f].point = Eigen::Vector3d(0.085, y[f], 0.075);
  Eigen::Matrix3d W = contact_lever_weight(fx.ctx, fingers);
  const Eigen::Matrix3d line = Eigen::Vector3d(1.0, 0.0, 1.0).asDiagonal();
  EXPECT_NEAR((W - line).norm(), 0.0, 1e-12);
  // The law then asks no torque about the line for a tilt about it.
  ObjectReference ref;
  ref.pose = fx.pose0;
  fx.ctx.object_pose = fx.pose0;
  fx.ctx.object_pose.linear() =
      Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitY()).toRotationMatrix() * fx.pose0.linear();
  fx.ctx.object_twist.setZero();
  fx.config.kp_rotation = fx.config.kv_rotation = 0.0;  // the stiffness's part alone
  ObjectLawState state;
  ObjectLawOutput out;
  object_law(fx.ctx, fx.config, fx.sphere, ref, false, state, out);
  EXPECT_NEAR(out.wrench[4], 0.0, 1e-15);
  // Equilateral triangle of circumradius r in the x-z plane: S = (3 r^2 / 2) (I + e_y
  // e_y^T), so W = diag(1/2, 1, 1/2): the normal to the plane is the best-levered axis.
  const double r = 0.02;
  for (int f = 0; f < 3; ++f) {
    const double t = 2.0 * M_PI * f / 3.0;
    fx.ctx.contact[f].point = Eigen::Vector3d(0.08 + r * std::cos(t), 0.0, 0.07 + r * std::sin(t));
  }
  W = contact_lever_weight(fx.ctx, fingers);
  EXPECT_NEAR((W - Eigen::Vector3d(0.5, 1.0, 0.5).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-12);
  // Fewer than two contacts: no shape (identity).
  fx.ctx.in_contact = {true, false, false, false};
  EXPECT_TRUE(contact_lever_weight(fx.ctx, fingers).isIdentity(0.0));
}

}  // namespace
}  // namespace dexhand
