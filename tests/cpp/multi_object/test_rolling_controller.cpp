// Seed 002 eq. 22-24: the rolling-contact controller on table 1's grasp (c), with
// point fingers (J_F = I, a small finger mass). The plant is written independently of
// the controller's projection: objects, fingers, rolling constraints at the finger and
// object-object contacts, solved as one linear system for the accelerations and all
// contact forces (the constraint forces), then integrated (geometry frozen: small
// motions). Expected: second-order error decay from the gains (closed form), the
// commanded internal force reaching the contacts, and eq. 24's first-order decay.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

#include "dexhand/multi_object/grasp_conditions.hpp"
#include "dexhand/multi_object/rolling_controller.hpp"
#include "dexhand/multi_object/table1_grasps.hpp"
#include "alloc_counter.hpp"

using namespace dexhand;

namespace {

struct Plant {
  Eigen::MatrixXd MB, MF, JF, DLB, DO;
  // Accelerations and forces for joint torques tau: unknowns [th'' ; pB'' ; fCB ; fCO].
  void solve(const Eigen::VectorXd& tau, Eigen::VectorXd& thdd, Eigen::VectorXd& pdd,
             Eigen::VectorXd& fCB) const {
    const long s = MF.rows(), d = MB.rows(), cn = DLB.rows(), cr = DO.rows();
    const long n = s + d + cn + cr;
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    // Fingers (eq. 21, at rest): M_F th'' + J_F^T f_CB = tau.
    K.block(0, 0, s, s) = MF;
    K.block(0, s + d, s, cn) = JF.transpose();
    rhs.head(s) = tau;
    // Objects (eq. 8, at rest): M_B p'' - D_LB^T f_CB - D_O^T f_CO = 0.
    K.block(s, s, d, d) = MB;
    K.block(s, s + d, d, cn) = -DLB.transpose();
    K.block(s, s + d + cn, d, cr) = -DO.transpose();
    // Rolling at the fingers: J_F th'' = D_LB p''; between objects: D_O p'' = 0.
    K.block(s + d, 0, cn, s) = JF;
    K.block(s + d, s, cn, d) = -DLB;
    K.block(s + d + cn, s, cr, d) = DO;
    const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
    thdd = x.head(s);
    pdd = x.segment(s, d);
    fCB = x.segment(s + d, cn);
  }
};

}  // namespace

TEST(RollingController, TracksZetaWithSecondOrderErrorAndHoldsTheInternalForce) {
  const MultiObjectGrasp g = table1_grasp('c');
  const long cn = 8;
  const Eigen::MatrixXd JF = Eigen::MatrixXd::Identity(cn, cn);
  const Eigen::MatrixXd MF = 0.05 * Eigen::MatrixXd::Identity(cn, cn);
  const RollingController ctl(g, JF, MF);
  ASSERT_EQ(ctl.motion_dimension(), 4);
  ASSERT_EQ(ctl.internal_dimension(), 4);  // = I_I of grasp (c)
  Plant plant{g.mass_matrix(), MF, JF, g.D_LB(), g.D_O()};
  const Eigen::MatrixXd& B = ctl.motion_basis();
  const long im = 4;
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(im, 100.0);  // w_n = 10 rad/s
  const Eigen::VectorXd kv = Eigen::VectorXd::Constant(im, 20.0);   // critical damping
  Eigen::VectorXd k(4);
  k << 1.0, -0.5, 0.25, 2.0;
  // Regulation from an initial error e0 (zero velocity): e(t) = e0 (1 + w t) exp(-w t).
  Eigen::VectorXd pB = B * Eigen::Vector4d(0.002, -0.001, 0.0015, 0.0005), vB = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd e0 = B.transpose() * pB;
  const double dt = 1e-4;
  Eigen::VectorXd thdd, pdd, fCB;
  for (int i = 0; i < 5000; ++i) {  // 0.5 s, semi-implicit Euler
    const Eigen::VectorXd e = B.transpose() * pB, ed = B.transpose() * vB;
    const Eigen::VectorXd tau =
        ctl.torque(e, ed, Eigen::VectorXd::Zero(im), kp, kv, k, Eigen::VectorXd::Zero(im));
    plant.solve(tau, thdd, pdd, fCB);
    // The plant keeps the objects' contact: accelerations in Ker D_O.
    ASSERT_LT((g.D_O() * pdd).norm(), 1e-9);
    vB += dt * pdd;
    pB += dt * vB;
    if (i == 999) {  // t = 0.1 s: the closed form, to the integrator's O(dt) error
      const double t = 0.1, w = 10.0;
      const Eigen::VectorXd expected = e0 * (1 + w * t) * std::exp(-w * t);
      EXPECT_LT((B.transpose() * pB - expected).norm(), 2e-3 * e0.norm());
    }
  }
  // t = 0.5 s: (1 + 5) exp(-5) = 0.040 of the initial error, as the closed form says.
  EXPECT_LT((B.transpose() * pB - e0 * 6.0 * std::exp(-5.0)).norm(), 2e-3 * e0.norm());
  // At rest the internal force coordinates arrive at the finger contacts as commanded.
  EXPECT_LT((ctl.internal_basis().transpose() * fCB - k).norm(), 1e-6);
}

TEST(RollingController, VelocityFormConvergesFirstOrder) {
  // Eq. 24 with a scalar gain K: zeta' = K (zeta_d - zeta), so the error decays as
  // exp(-K t). The objects' velocity comes from the contact constraints alone.
  const MultiObjectGrasp g = table1_grasp('c');
  const Eigen::MatrixXd JF = Eigen::MatrixXd::Identity(8, 8);
  const RollingController ctl(g, JF, Eigen::MatrixXd::Zero(8, 8));
  const Eigen::MatrixXd& B = ctl.motion_basis();
  Eigen::MatrixXd C(10, 6);
  C << g.D_LB(), g.D_O();
  const Eigen::Vector4d zd(0.003, 0.001, -0.002, 0.0);
  Eigen::VectorXd pB = Eigen::VectorXd::Zero(6);
  const double K = 5.0, dt = 1e-4;
  for (int i = 0; i < 2000; ++i) {  // 0.2 s
    const Eigen::VectorXd thd =
        ctl.joint_velocity(zd - B.transpose() * pB, Eigen::VectorXd::Constant(8, K));
    Eigen::VectorXd rhs(10);
    rhs << JF * thd, Eigen::VectorXd::Zero(2);
    const Eigen::VectorXd vB = C.colPivHouseholderQr().solve(rhs);
    ASSERT_LT((C * vB - rhs).norm(), 1e-10);  // the finger motion is consistent (eq. 3)
    pB += dt * vB;
  }
  const Eigen::VectorXd err = zd - B.transpose() * pB;
  EXPECT_NEAR(err.norm() / zd.norm(), std::exp(-K * 0.2), 1e-3);
}

TEST(RollingController, RefusesGraspsWithoutConditionOneAndSingularFingers) {
  EXPECT_THROW(RollingController(table1_grasp('b'), Eigen::MatrixXd::Identity(4, 4),
                                 Eigen::MatrixXd::Zero(4, 4)),
               std::invalid_argument);
  Eigen::MatrixXd singular = Eigen::MatrixXd::Identity(8, 8);
  singular(7, 7) = 0.0;
  EXPECT_THROW(RollingController(table1_grasp('c'), singular, Eigen::MatrixXd::Zero(8, 8)),
               std::invalid_argument);
  EXPECT_THROW(RollingController(table1_grasp('c'), Eigen::MatrixXd::Identity(6, 6),
                                 Eigen::MatrixXd::Zero(6, 6)),
               std::invalid_argument);
  const RollingController ctl(table1_grasp('c'), Eigen::MatrixXd::Identity(8, 8),
                              Eigen::MatrixXd::Zero(8, 8));
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(ctl.torque(Eigen::VectorXd::Zero(3), z, z, z, z, z, z), std::invalid_argument);
  Eigen::VectorXd nan = z;
  nan(0) = NAN;
  EXPECT_THROW(ctl.torque(nan, z, z, z, z, z, z), std::invalid_argument);
}

TEST(RollingController, TorqueIntoMatchesTorqueWithoutAllocatingAndRejectsBadInput) {
  // The loop's form: the same numbers as torque() (the allocating reference), zero heap
  // allocations over 10,000 calls after construction, and a bad input gives zero
  // torque, false and a count instead of an exception.
  const MultiObjectGrasp g = table1_grasp('c');
  Eigen::MatrixXd JF = Eigen::MatrixXd::Identity(8, 8);
  JF(0, 1) = 0.3;  // not the identity, so J_F^T is exercised
  JF(5, 2) = -0.2;
  RollingController ctl(g, JF, 0.05 * Eigen::MatrixXd::Identity(8, 8));
  const long im = ctl.motion_dimension(), ni = ctl.internal_dimension();
  Eigen::VectorXd e = Eigen::VectorXd::LinSpaced(im, -0.002, 0.003);
  Eigen::VectorXd ed = Eigen::VectorXd::LinSpaced(im, 0.01, -0.02);
  const Eigen::VectorXd zdd = Eigen::VectorXd::Constant(im, 0.1);
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(im, 100.0);
  const Eigen::VectorXd kv = Eigen::VectorXd::Constant(im, 20.0);
  const Eigen::VectorXd k = Eigen::VectorXd::LinSpaced(ni, 1.0, 2.0);
  const Eigen::VectorXd h = Eigen::VectorXd::Constant(im, 0.01);
  Eigen::VectorXd tau(8);
  ASSERT_TRUE(ctl.torque_into(e, ed, zdd, kp, kv, k, h, tau));
  EXPECT_LT((tau - ctl.torque(e, ed, zdd, kp, kv, k, h)).norm(), 1e-12 * tau.norm());
  // The counter must be live (normal build and ASan's hook alike), so a 0 below is a real 0.
  ASSERT_TRUE(dexhand::allocation_counting_active());
  double sum = 0.0;
  {
    dexhand::testing::AllocationCounter counter;
    for (int i = 0; i < 10000; ++i) {
      e(0) = 1e-6 * i;  // a changing input, as a loop would give
      ctl.torque_into(e, ed, zdd, kp, kv, k, h, tau);
      sum += tau(0);
    }
    EXPECT_EQ(counter.count(), 0) << "torque_into allocated";
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(ctl.rejected_calls(), 0);
  Eigen::VectorXd bad = e;
  bad(1) = NAN;
  {
    dexhand::testing::AllocationCounter counter;
    EXPECT_FALSE(ctl.torque_into(bad, ed, zdd, kp, kv, k, h, tau));
    EXPECT_FALSE(ctl.torque_into(e.head(im - 1), ed, zdd, kp, kv, k, h, tau));
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_EQ(tau, Eigen::VectorXd::Zero(8));
  EXPECT_EQ(ctl.rejected_calls(), 2);
}
