// The finger laws (finger_law.hpp) against their equations: the consistent inverse
// meets J J^+ = I and J M^-1 N^T = 0 (Khatib's dynamic consistency: a null-space torque
// accelerates no contact point); the free finger and the grasp finger torques are the
// sums the header writes, built here from the model's M, C qd, g.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "dexhand/control/finger_law.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

JointVector test_velocities() {
  JointVector qd;
  for (int j = 0; j < kNumJoints; ++j) qd[j] = 0.1 * std::sin(1.0 + j);
  return qd;
}

TEST(FingerLaw, ConsistentInverseIsAnInverseAndItsNullSpaceMovesNoContact) {
  testing::TickFixture fx;
  for (int f = 0; f < kNumFingers; ++f) {
    const ContactJacobian& J = fx.ctx.Jc[f];
    const FingerMatrix M = fx.ctx.finger_mass(f);
    const auto Jp = consistent_pinv(J, M, 0.0);
    EXPECT_LT((J * Jp - Eigen::Matrix3d::Identity()).norm(), 1e-9) << f;
    const FingerMatrix N = FingerMatrix::Identity() - Jp * J;
    // J M^-1 N^T tau0 = 0 for every tau0: the contact point's acceleration is unchanged.
    EXPECT_LT((J * M.inverse() * N.transpose()).norm(), 1e-9 * (J * M.inverse()).norm()) << f;
    // Damped: no longer exact, but J J^+ stays close to I and symmetric positive.
    const auto Jd = consistent_pinv(J, M, 0.005);
    const Eigen::Matrix3d JJd = J * Jd;
    EXPECT_LT((JJd - JJd.transpose()).norm(), 1e-9);
    EXPECT_GT(JJd.eigenvalues().real().minCoeff(), 0.0);
  }
}

TEST(FingerLaw, NullSpacePostureTorqueChangesNoContactForce) {
  testing::TickFixture fx(test_velocities());
  JointVector posture = fx.q0;
  posture.array() += 0.2;
  for (int f = 0; f < kNumFingers; ++f) {
    const auto Jp = finger_pinv(fx.ctx, fx.config, f);
    const FingerVector t = null_space_posture(fx.ctx, fx.config, f, Jp, posture);
    // The contact force a torque t exerts: F = (J M^-1 J^T)^-1 J M^-1 t (Khatib) = 0.
    const FingerMatrix Minv = fx.ctx.finger_mass(f).inverse();
    EXPECT_LT((fx.ctx.Jc[f] * Minv * t).norm(), 1e-9) << f;
    // And it is the projected posture task.
    const int o = 4 * f;
    const FingerVector task = fx.config.posture_kp * (posture.segment<4>(o) - fx.q0.segment<4>(o)) -
                              fx.config.posture_kd * fx.ctx.qd.segment<4>(o);
    EXPECT_LT((t - (FingerMatrix::Identity() - Jp * fx.ctx.Jc[f]).transpose() * task).norm(), 1e-15);
  }
}

TEST(FingerLaw, FreeFingerIsGravityCompensationPostureAndDamping) {
  testing::TickFixture fx(test_velocities());
  JointVector posture = fx.q0;
  posture[13] += 0.3;
  LawOutput out;
  out.force_command[3] = Eigen::Vector3d(1, 2, 3);
  free_finger_law(fx.ctx, fx.config, 3, posture, out);
  const JointVector gc = fx.data.gravity + fx.data.coriolis;
  const JointVector expect = gc + fx.config.posture_kp * (posture - fx.q0) - fx.config.finger_kd * fx.ctx.qd;
  EXPECT_LT((out.tau.segment<4>(12) - expect.segment<4>(12)).norm(), 1e-15);
  EXPECT_LT((out.tau_model.segment<4>(12) - gc.segment<4>(12)).norm(), 1e-15);
  EXPECT_EQ(out.tau.head<12>().norm(), 0.0);  // only its own finger
  EXPECT_EQ(out.force_command[3], Eigen::Vector3d(1, 2, 3));  // left alone
}

TEST(FingerLaw, GraspFingerFollowsTheObjectAccelerationAndAppliesItsForce) {
  testing::TickFixture fx(test_velocities());
  ControllerConfig& c = fx.config;
  c.grasp_stiffness = c.grasp_damping = 0.0;  // the stiffness term alone is checked below
  ObjectReference ref;
  ref.pose = fx.pose0;
  ObjectLawOutput object;
  object.linear_acceleration = Eigen::Vector3d(0.5, -0.2, 0.1);
  object.angular_acceleration = Eigen::Vector3d(1.0, 0.0, -2.0);
  fx.ctx.object_twist << 0.0, 0.0, 0.0, 0.2, -0.1, 0.3;
  fx.ctx.have_prev_jacobian = false;
  FingerForces correction = FingerForces::Zero();
  correction.segment<3>(3) = Eigen::Vector3d(0.05, -0.02, 0.01);
  LawOutput out;
  const Eigen::Vector3d f_dist(1.0, 0.2, -0.3);
  out.force_command[1] = f_dist;
  GraspFingerState state;
  grasp_finger_law(fx.ctx, c, 1, ref, object, correction, fx.q0, state, out);
  // f_c = f_dist - correction.
  EXPECT_LT((out.force_command[1] - (f_dist - correction.segment<3>(3))).norm(), 1e-15);
  // tau_model = M qdd + C qd + g with J qdd = a_c (the contact point accelerates with the
  // object point: a + alpha x r + w x (w x r)).
  const Eigen::Vector3d r = fx.ctx.contact[1].point - fx.pose0.translation();
  const Eigen::Vector3d w = fx.ctx.object_twist.tail<3>();
  const Eigen::Vector3d a_c = object.linear_acceleration + object.angular_acceleration.cross(r) + w.cross(w.cross(r));
  const FingerMatrix M = fx.ctx.finger_mass(1);
  const FingerVector qdd = M.ldlt().solve(out.tau_model.segment<4>(4) - fx.data.coriolis.segment<4>(4) -
                                          fx.data.gravity.segment<4>(4));
  EXPECT_LT((fx.ctx.Jc[1] * qdd - a_c).norm(), 1e-9 * (1.0 + a_c.norm()));
  // tau = tau_model + J^T f_c + (null-space posture: zero at the posture with qd's damping).
  const FingerVector rest = out.tau.segment<4>(4) - out.tau_model.segment<4>(4) -
                            fx.ctx.Jc[1].transpose() * out.force_command[1];
  const auto Jp = finger_pinv(fx.ctx, c, 1);
  EXPECT_LT((rest - null_space_posture(fx.ctx, c, 1, Jp, fx.q0)).norm(), 1e-15);
  EXPECT_EQ(state.captured_mask, 2u);

  // Fingertip stiffness: with the object moved 1 mm from the captured place, the
  // contact is pulled back with K_g * 1 mm (qd = 0, so no damping).
  testing::TickFixture fx2;
  fx2.config.grasp_stiffness = 300.0;
  GraspFingerState s2;
  s2.contact_on_object[1] = ref.pose.inverse() * (fx2.ctx.contact[1].point + Eigen::Vector3d(0.001, 0.0, 0.0));
  s2.captured_mask = 2u;
  LawOutput out2;
  grasp_finger_law(fx2.ctx, fx2.config, 1, ref, ObjectLawOutput(), FingerForces::Zero(), fx2.q0, s2, out2);
  EXPECT_LT((out2.force_command[1] - Eigen::Vector3d(0.3, 0.0, 0.0)).norm(), 1e-12);
}

TEST(FingerLaw, RollingStiffnessSeesThePoseErrorAtTheContactNotTheRoll) {
  // grasp_stiffness_rolling = 1 (issue 14): the target is T_ref T_obj^-1 c. A contact that
  // rolled 2 mm from its captured place with the object on its reference pulls nothing
  // (mode 0 pulls it back: K_g x 2 mm); with the object 1 mm off its reference (a pure
  // translation) the pull is K_g x 1 mm back toward it, wherever the contact has rolled to.
  testing::TickFixture fx;
  fx.config.grasp_stiffness = 300.0;
  ObjectReference ref;
  ref.pose = fx.pose0;
  GraspFingerState s;
  s.contact_on_object[1] = ref.pose.inverse() * (fx.ctx.contact[1].point + Eigen::Vector3d(0.0, 0.0, 0.002));
  s.captured_mask = 2u;
  const auto pull = [&](int rolling) {
    fx.config.grasp_stiffness_rolling = rolling;
    GraspFingerState st = s;
    LawOutput out;
    grasp_finger_law(fx.ctx, fx.config, 1, ref, ObjectLawOutput(), FingerForces::Zero(), fx.q0, st, out);
    return Eigen::Vector3d(out.force_command[1]);
  };
  EXPECT_LT((pull(0) - Eigen::Vector3d(0.0, 0.0, 0.6)).norm(), 1e-12);
  EXPECT_LT(pull(1).norm(), 1e-12);
  fx.ctx.object_pose.translation() += Eigen::Vector3d(0.001, 0.0, 0.0);
  EXPECT_LT((pull(1) - Eigen::Vector3d(-0.3, 0.0, 0.0)).norm(), 1e-12);
}

}  // namespace
}  // namespace dexhand
