// internal_force_law(): seed 003's first-order internal-force tracking. The projector is
// grasp/'s (its own test checks G P_N = 0); here: e_h is the internal part of the force
// error, the integral grows by dt e_h and stays internal, and its bound.
#include <gtest/gtest.h>

#include "dexhand/control/internal_force_law.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

TEST(InternalForceLaw, ErrorIsTheInternalPartAndTheIntegralTracksIt) {
  testing::TickFixture fx;
  const unsigned active = 0x7;
  // Measured forces: the desired ones plus a squeeze of 0.5 N between the thumb and the
  // index along the line through their contacts (internal: no net force, and no moment
  // since both act on one line) plus a net push along x (not internal).
  std::array<Eigen::Vector3d, kNumFingers> desired = zero_per_finger<Eigen::Vector3d>();
  const Eigen::Vector3d d =
      0.5 * (fx.ctx.contact[1].point - fx.ctx.contact[0].point).normalized();
  FingerForces squeeze = FingerForces::Zero();
  squeeze.segment<3>(0) = d;
  squeeze.segment<3>(3) = -d;
  for (int f = 0; f < 3; ++f) {
    desired[f] = 2.0 * fx.ctx.contact[f].normal;
    fx.ctx.force[f] = desired[f] + squeeze.segment<3>(3 * f) + Eigen::Vector3d(0.1, 0.0, 0.0);
  }
  fx.ctx.force[3] = Eigen::Vector3d(5.0, 5.0, 5.0);  // not in the grasp: ignored
  const PalmGraspMatrix G = palm_grasp_matrix(
      {fx.ctx.contact[0].point, fx.ctx.contact[1].point, fx.ctx.contact[2].point, Eigen::Vector3d::Zero()},
      active, fx.ctx.object_pose.translation());
  ASSERT_LT((G * squeeze).norm(), 1e-12);  // the squeeze is internal

  InternalForceState state;
  InternalForceOutput out;
  internal_force_law(fx.ctx, fx.config, active, desired, false, state, out);
  EXPECT_LT((G * out.error).norm(), 1e-12);  // internal
  // The squeeze is in N(G), so P_N keeps it whole: e_h . squeeze = |squeeze|^2 (P_N is an
  // orthogonal projector); the push [x; x; x] is an object force, range(G^T): removed.
  EXPECT_NEAR(out.error.dot(squeeze), squeeze.squaredNorm(), 1e-12);
  EXPECT_LT((out.error - squeeze).norm(), 1e-12);
  EXPECT_NEAR(out.error.tail<3>().norm(), 0.0, 0.0);
  EXPECT_TRUE(state.integral.isApprox(fx.config.dt * out.error, 1e-12));
  EXPECT_TRUE(out.correction.isApprox(fx.config.ks_internal * fx.config.dt * out.error, 1e-12));
  // Saturated tendons: the integral holds (anti-windup).
  const FingerForces before = state.integral;
  internal_force_law(fx.ctx, fx.config, active, desired, true, state, out);
  EXPECT_LT((state.integral - before).norm(), 1e-15);
}

TEST(InternalForceLaw, CorrectionIsBoundedByScalingSoItStaysInternal) {
  testing::TickFixture fx;
  fx.config.ks_internal = 900.0;
  fx.config.max_internal_correction = 0.2;
  std::array<Eigen::Vector3d, kNumFingers> desired = zero_per_finger<Eigen::Vector3d>();
  for (int f = 0; f < 3; ++f) fx.ctx.force[f] = 3.0 * fx.ctx.contact[f].normal;
  InternalForceState state;
  InternalForceOutput out;
  for (int k = 0; k < 50; ++k) internal_force_law(fx.ctx, fx.config, 0x7, desired, false, state, out);
  EXPECT_NEAR(out.correction.norm(), 0.2, 1e-12);
  const PalmGraspMatrix G = palm_grasp_matrix(
      {fx.ctx.contact[0].point, fx.ctx.contact[1].point, fx.ctx.contact[2].point, Eigen::Vector3d::Zero()},
      0x7, fx.ctx.object_pose.translation());
  EXPECT_LT((G * out.correction).norm(), 1e-12);
}

}  // namespace
}  // namespace dexhand
