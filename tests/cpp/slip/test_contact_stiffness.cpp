// Contact wrenches from fingertip stiffness (seed 000 eq. 5.1-5.9). Expected values:
// equilibrium (contact wrenches + external wrench = 0), K symmetric, and the load
// shares of two fingers on a block worked out by hand (normal springs in series with
// the squeeze, tangential springs sharing the weight).
#include <random>

#include <gtest/gtest.h>

#include "dexhand/slip/contact_stiffness.hpp"
#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/grasp_force.hpp"

namespace dexhand::slip {
namespace {

TEST(ContactStiffness, TwoFingersShareAWeightByTheirSprings) {
  const double b = 0.03, W = 2.0, kn1 = 2000, kn2 = 3000, kt = 1000, theta = 0.4;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  const std::vector<SpatialTransform> frames = {contact_frame(-b * X, -X), contact_frame(b * X, X)};
  FingertipStiffness k1, k2;
  k1 << kt, kt, kn1, 0, 0, 0.05;  // contact frame: x, y tangential, z normal
  k2 << kt, kt, kn2, 0, 0, 0.05;
  Eigen::Matrix<double, 2, 3> p, n;
  p << -b, 0, 0, b, 0, 0;
  n << -1, 0, 0, 1, 0, 0;
  const double mg = 6.0;
  const GraspForce g = grasp_force_two(p, n, mg);
  const Wrench we = make_wrench(W * Eigen::Vector3d(std::sin(theta), -std::cos(theta), 0), Eigen::Vector3d::Zero());
  const ContactWrenches cw = contact_wrenches(frames, {k1, k2}, we, g.contact_wrenches);
  // Equilibrium.
  Wrench sum = we;
  for (size_t i = 0; i < 2; ++i) sum += frames[i].apply_to_wrench(cw.contact_wrenches[i]);
  EXPECT_TRUE(sum.isZero(1e-12)) << sum.transpose();
  EXPECT_TRUE(cw.stiffness.isApprox(cw.stiffness.transpose(), 1e-14));
  // Normal forces (F = -f_z): m_g / 2 -+ W sin(theta) k_i / (k_1 + k_2).
  const double Wx = W * std::sin(theta), Wy = -W * std::cos(theta);
  EXPECT_NEAR(-cw.contact_wrenches[0](2), mg / 2 - Wx * kn1 / (kn1 + kn2), 1e-12);
  EXPECT_NEAR(-cw.contact_wrenches[1](2), mg / 2 + Wx * kn2 / (kn1 + kn2), 1e-12);
  // Tangential: half the weight's y component each, carried upward.
  for (size_t i = 0; i < 2; ++i) {
    const Eigen::Vector3d f = frames[i].rotation() * cw.contact_wrenches[i].head<3>();
    EXPECT_NEAR(f.y(), -Wy / 2, 1e-12);
  }
  // The displacement: along the load, t = K^-1 w_e (eq. 5.6).
  EXPECT_NEAR(cw.displacement(1), Wy / (2 * kt), 1e-15);
}

TEST(ContactStiffness, EquilibriumHoldsForRandomThreeFingerGrasps) {
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<SpatialTransform> frames;
    std::vector<FingertipStiffness> k;
    for (int i = 0; i < 3; ++i) {
      frames.push_back(contact_frame(0.04 * Eigen::Vector3d(N(rng), N(rng), N(rng)),
                                     Eigen::Vector3d(N(rng), N(rng), N(rng))));
      FingertipStiffness ki;
      ki << 800 + 100 * i, 900, 2000, 0, 0, 0.02;
      k.push_back(ki);
    }
    Wrench we;
    for (int j = 0; j < 6; ++j) we(j) = N(rng);
    const ContactWrenches cw = contact_wrenches(frames, k, we);
    Wrench sum = we;
    for (size_t i = 0; i < 3; ++i) sum += frames[i].apply_to_wrench(cw.contact_wrenches[i]);
    EXPECT_TRUE(sum.isZero(1e-9)) << sum.transpose();
  }
}

TEST(ContactStiffness, RefusesASingularStiffnessAndBadSizes) {
  // One soft finger cannot resist rotations about tangent axes.
  FingertipStiffness k;
  k << 1000, 1000, 2000, 0, 0, 0.05;
  EXPECT_THROW(contact_wrenches({SpatialTransform()}, {k}, Wrench::Zero()), std::invalid_argument);
  EXPECT_THROW(contact_wrenches({SpatialTransform()}, {}, Wrench::Zero()), std::invalid_argument);
  k(0) = -1;
  EXPECT_THROW(contact_wrenches({SpatialTransform()}, {k}, Wrench::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip
