// The card's tilt held on the thumb's rolling (line_roll_law.hpp) against its closed form:
// a 0.76 mm plate in the palm's y-z plane, index and middle on +x, the thumb on -x, the
// plate turned about the index-middle line (palm y) by e_l: the thumb's centre, 2R + t from
// the line, is pulled back along palm z by K e_l (2R + t); no pull for a 20 mm block, two
// fingers, or K = D = 0. And finger_law applies it in the null space: no contact force.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/line_roll_law.hpp"
#include "tick_fixture.hpp"

namespace dexhand {
namespace {

constexpr double kR = 0.011;    // fingertip radius (urdf)
constexpr double kT = 0.00076;  // the card's thickness (urdf/objects/card.urdf)

// Thumb (0) on -x at y = 0.01, index (1) and middle (2) on +x at y = 0 and 0.02; the plate's
// mid-plane x = 0, half thickness h (the thumb's side at -h, the fingers' at +h).
void plate(TickContext& ctx, double h) {
  const double ys[3] = {0.01, 0.0, 0.02};
  for (int f = 0; f < 3; ++f) {
    const double side = f == 0 ? -1.0 : 1.0;
    ctx.contact[f].point = Eigen::Vector3d(side * h, ys[f], 0.0);
    ctx.contact[f].normal = Eigen::Vector3d(-side, 0.0, 0.0);  // inward, into the plate
    ctx.tip[f] = Eigen::Vector3d(side * (h + kR), ys[f], 0.0);
  }
}

TEST(LineRollLaw, TheThumbsCentreIsPulledBackByTheTiltTimesItsLever) {
  testing::TickFixture fx;
  plate(fx.ctx, kT / 2);
  ControllerConfig& c = fx.config;
  c.line_contact_thickness = 0.002;
  c.line_roll_stiffness = 10000.0;
  c.line_roll_damping = 50.0;
  ObjectLawOutput object;
  object.rotation_error = Eigen::Vector3d(0.0, 0.01, 0.0);  // turned 10 mrad about palm y
  fx.ctx.object_twist.setZero();
  std::array<Eigen::Vector3d, kNumFingers> f;
  line_roll_forces(fx.ctx, c, 0x7, object, Eigen::Vector3d::Zero(), f);
  // R_y(+e) takes the thumb's centre (-(2R + t), ., 0) to +z by e (2R + t): pulled to -z.
  const double lever = 2.0 * kR + kT;
  EXPECT_LT((f[0] - Eigen::Vector3d(0.0, 0.0, -10000.0 * 0.01 * lever)).norm(), 1e-12) << f[0].transpose();
  EXPECT_EQ(f[1].norm(), 0.0);
  EXPECT_EQ(f[2].norm(), 0.0);
  // Damping on the tilt rate about the line, relative to the reference's.
  object.rotation_error.setZero();
  fx.ctx.object_twist << 0.0, 0.0, 0.0, 0.3, 0.2, -0.1;
  line_roll_forces(fx.ctx, c, 0x7, object, Eigen::Vector3d(0.0, 0.05, 0.0), f);
  EXPECT_LT((f[0] - Eigen::Vector3d(0.0, 0.0, -50.0 * 0.15 * lever)).norm(), 1e-12) << f[0].transpose();
}

TEST(LineRollLaw, NothingUnlessAThinPlateIsHeldAcrossOneContactAgainstTwo) {
  testing::TickFixture fx;
  ControllerConfig& c = fx.config;
  c.line_contact_thickness = 0.002;
  c.line_roll_stiffness = 10000.0;
  ObjectLawOutput object;
  object.rotation_error = Eigen::Vector3d(0.0, 0.01, 0.0);
  std::array<Eigen::Vector3d, kNumFingers> f;
  const auto none = [&] {
    for (const auto& v : f) {
      if (v.norm() != 0.0) return false;
    }
    return true;
  };
  plate(fx.ctx, 0.01);  // a 20 mm block
  line_roll_forces(fx.ctx, c, 0x7, object, Eigen::Vector3d::Zero(), f);
  EXPECT_TRUE(none());
  plate(fx.ctx, kT / 2);
  line_roll_forces(fx.ctx, c, 0x3, object, Eigen::Vector3d::Zero(), f);  // thumb and index only
  EXPECT_TRUE(none());
  c.line_roll_stiffness = 0.0;
  line_roll_forces(fx.ctx, c, 0x7, object, Eigen::Vector3d::Zero(), f);
  EXPECT_TRUE(none());
  c.line_roll_stiffness = 10000.0;
  line_roll_forces(fx.ctx, c, 0x7, object, Eigen::Vector3d::Zero(), f);
  EXPECT_FALSE(none());  // the same call, on: the cases above are off for their reason
}

TEST(LineRollLaw, TheCentresPullRollsTheTipAndChangesNoContactForce) {
  // finger_law: the pull enters tau as N^T Jv^T f (N = I - J^+ Jc), so the contact force it
  // exerts, (Jc M^-1 Jc^T)^-1 Jc M^-1 dtau (Khatib), is zero, and dtau is not.
  testing::TickFixture fx;
  ObjectReference ref;
  ref.pose = fx.pose0;
  const auto tau = [&](const Eigen::Vector3d& pull) {
    GraspFingerState s;
    s.centre_force[0] = pull;
    LawOutput out;
    grasp_finger_law(fx.ctx, fx.config, 0, ref, ObjectLawOutput(), FingerForces::Zero(), fx.q0, s, out);
    return FingerVector(out.tau.segment<4>(0));
  };
  const FingerVector dtau = tau(Eigen::Vector3d(0.0, 0.0, -2.0)) - tau(Eigen::Vector3d::Zero());
  const FingerMatrix Minv = fx.ctx.finger_mass(0).inverse();
  EXPECT_GT(dtau.norm(), 1e-4);
  EXPECT_LT((fx.ctx.Jc[0] * Minv * dtau).norm(), 1e-9 * (Minv * dtau).norm());
  const auto Jp = finger_pinv(fx.ctx, fx.config, 0);
  const FingerMatrix N = FingerMatrix::Identity() - Jp * fx.ctx.Jc[0];
  const FingerVector expect =
      N.transpose() * (fx.data.tip_jacobian[0].topRows<3>().transpose() * Eigen::Vector3d(0.0, 0.0, -2.0));
  EXPECT_LT((dtau - expect).norm(), 1e-12);
}

}  // namespace
}  // namespace dexhand
