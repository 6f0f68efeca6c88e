// The constraint state map of seed 000 ch. 7.2 (a rectangular block held by two fingers
// under gravity; the seed has only the section titles, so the example is built here
// from ch. 2-6 with these numbers):
//   block 60 mm wide (contacts at x = -+b, b = 0.03 m, on its side faces, normals -+x),
//   mass 0.2 kg (W = 1.962 N) at the origin, gravity in the x-y plane at the hand tilt
//   theta: w_e = W (sin theta, -cos theta, 0; 0, 0, 0);
//   mu = 0.5 at both fingers; fingertip springs k_t = 1000 N/m (tangential), k_n1 = 2000
//   and k_n2 = 3000 N/m (normal), 0.05 N m/rad about the normal; planar motion, no
//   twisting limit (beta = 0: 2D contacts, types 2, 3, 4).
// Closed form, by hand (eq. 4.11, 5.9, 6.2): the squeeze m_g gives m_g / 2 at each
// finger; the normal springs split W sin(theta) as k_n1 : k_n2 (0.4 : 0.6) and the
// tangential springs split W cos(theta) equally, so
//   F1 = m_g/2 - 0.4 W sin(theta),  F2 = m_g/2 + 0.6 W sin(theta),  T1 = T2 = W |cos(theta)| / 2,
//   finger 1: no contact if m_g <= 0.8 W sin(theta); slides if m_g <= 0.8 W sin(theta) + W |cos(theta)| / mu;
//   finger 2: no contact if m_g <= -1.2 W sin(theta); slides if m_g <= -1.2 W sin(theta) + W |cos(theta)| / mu;
//   else it sticks (a point contact with friction).
#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "dexhand/slip/constraint_state.hpp"
#include "dexhand/slip/grasp_force.hpp"
#include "dexhand/slip/hertz_contact.hpp"

namespace dexhand::slip {
namespace {

constexpr double b = 0.03, W = 0.2 * 9.81, mu = 0.5;

struct Block {
  SlipGrasp grasp;
  std::vector<Wrench> unit;  // contact-frame grasp wrenches of m_g = 1
};

Block make_block() {
  Block blk;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  FingertipStiffness k1, k2;
  k1 << 1000, 1000, 2000, 0, 0, 0.05;
  k2 << 1000, 1000, 3000, 0, 0, 0.05;
  blk.grasp.contacts = {make_slip_contact(-b * X, -X, k1, mu), make_slip_contact(b * X, X, k2, mu)};
  blk.grasp.planar = true;
  Eigen::Matrix<double, 2, 3> p, n;
  p << -b, 0, 0, b, 0, 0;
  n << -1, 0, 0, 1, 0, 0;
  blk.unit = grasp_force_two(p, n, 1.0).contact_wrenches;
  return blk;
}

Wrench gravity(double theta) {
  return make_wrench(W * Eigen::Vector3d(std::sin(theta), -std::cos(theta), 0), Eigen::Vector3d::Zero());
}

// The closed form above; also returns the distance (N) to the nearest boundary.
int closed_form(double theta, double mg, double& margin) {
  const double s = std::sin(theta), c = std::abs(std::cos(theta));
  const double b1 = 0.8 * W * s, s1 = b1 + W * c / mu, b2 = -1.2 * W * s, s2 = b2 + W * c / mu;
  margin = std::min({std::abs(mg - b1), std::abs(mg - s1), std::abs(mg - b2), std::abs(mg - s2)});
  const int c1 = mg <= b1 ? 4 : (mg <= s1 ? 3 : 2);
  const int c2 = mg <= b2 ? 4 : (mg <= s2 ? 3 : 2);
  return 10 * c1 + c2;
}

TEST(ConstraintStateMap, BlockMapMatchesTheClosedFormRegions) {
  const Block blk = make_block();
  std::vector<double> mags, thetas;
  for (int i = 0; i <= 80; ++i) mags.push_back(10.0 * W * i / 80);
  std::vector<Wrench> we;
  for (int j = 0; j <= 60; ++j) {
    thetas.push_back(-M_PI / 2 + M_PI * j / 60);
    we.push_back(gravity(thetas.back()));
  }
  const ConstraintStateMap map = constraint_state_map(blk.grasp, blk.unit, mags, we);
  ASSERT_EQ(map.codes.rows(), 61);
  ASSERT_EQ(map.codes.cols(), 81);
  int checked = 0;
  std::map<int, int> seen;
  for (int j = 0; j <= 60; ++j) {
    for (int i = 0; i <= 80; ++i) {
      double margin = 0.0;
      const int expected = closed_form(thetas[static_cast<size_t>(j)], mags[static_cast<size_t>(i)], margin);
      if (margin < 1e-9 * W) continue;  // on a boundary: rounding decides
      EXPECT_EQ(map.codes(j, i), expected) << "theta " << thetas[static_cast<size_t>(j)] << " m_g " << mags[static_cast<size_t>(i)];
      ++checked;
      ++seen[expected];
    }
  }
  EXPECT_GT(checked, 4800);
  // Every region of the map appears: held [2,2], one finger sliding, both sliding, a
  // finger off.
  for (int code : {22, 23, 32, 33, 43, 34, 42, 24}) EXPECT_GT(seen[code], 0) << code;
}

TEST(ConstraintStateMap, MotionsOfTheBlockRegions) {
  // [2,2] held; [2,3] and [3,2]: eq. 3.2 gives the rotation about the sticking finger,
  // which the flat face at the sliding finger forbids as a finite motion (eq. 2.43):
  // held; [3,3]: the slide along the faces, with a spin about the contact line that is
  // only infinitesimal (so eq. 3.2 alone gives more than one twist).
  const Block blk = make_block();
  using C = ContactType;
  const Wrench we = gravity(0.2);
  EXPECT_EQ(state_motion(blk.grasp, {C::kPointWithFriction, C::kPointWithFriction}, we).outcome,
            SlipOutcome::kHeld);
  for (const ConstraintState& s : {ConstraintState{C::kPointWithFriction, C::kPointWithoutFriction},
                                  ConstraintState{C::kPointWithoutFriction, C::kPointWithFriction}}) {
    const StateMotion m = state_motion(blk.grasp, s, we);
    EXPECT_EQ(m.outcome, SlipOutcome::kHeld);
    EXPECT_TRUE(m.finite_blocked);
  }
  EXPECT_EQ(state_motion(blk.grasp, {C::kPointWithoutFriction, C::kPointWithoutFriction}, we).outcome,
            SlipOutcome::kMultipleTwists);
  // Finger 1 gone, finger 2 sticking: the block pivots about finger 2 or drops away from
  // it: more than one twist.
  EXPECT_EQ(state_motion(blk.grasp, {C::kNoContact, C::kPointWithFriction}, we).outcome,
            SlipOutcome::kMultipleTwists);
}

TEST(ConstraintStateMap, GraspForceRangeIsTheClosedFormBand) {
  // The inverse question: the squeeze at which both fingers slide ([3,3]) and the one
  // at which the block is held ([2,2]).
  const Block blk = make_block();
  using C = ContactType;
  for (double theta : {-1.2, -0.5, 0.0, 0.3, 1.0}) {
    SCOPED_TRACE(theta);
    const double s = std::sin(theta), c = std::abs(std::cos(theta));
    const double lo = std::max({0.0, 0.8 * W * s, -1.2 * W * s});
    const double hi = std::min(0.8 * W * s + W * c / mu, -1.2 * W * s + W * c / mu);
    const auto slide = grasp_force_range(blk.grasp, blk.unit, gravity(theta),
                                         {C::kPointWithoutFriction, C::kPointWithoutFriction}, 0.0, 20.0);
    if (hi > lo) {
      ASSERT_EQ(slide.size(), 1u);
      EXPECT_NEAR(slide[0].lo, lo, 1e-9 * W);
      EXPECT_NEAR(slide[0].hi, hi, 1e-9 * W);
    } else {
      EXPECT_TRUE(slide.empty());
    }
    const auto held = grasp_force_range(blk.grasp, blk.unit, gravity(theta),
                                        {C::kPointWithFriction, C::kPointWithFriction}, 0.0, 20.0);
    ASSERT_EQ(held.size(), 1u);
    EXPECT_NEAR(held[0].lo, std::max(0.8 * W * s + W * c / mu, -1.2 * W * s + W * c / mu), 1e-9 * W);
    EXPECT_EQ(held[0].hi, 20.0);
  }
  EXPECT_THROW(grasp_force_range(blk.grasp, blk.unit, gravity(0), {C::kNoContact}, 0, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip

namespace dexhand::slip {
namespace {

// Ch. 8 (seed 000 has only the titles): a can (radius 0.033 m, 0.35 kg) pinched by two
// soft fingertips across its diameter at e = 2 mm from its centroid along its axis (y),
// gravity -z; Salisbury fingertips (E = 40,000 psi, Poisson 0.45, R = 0.5 in) at mu = 0.8
// for beta (eq. 6.18); springs 1500 N/m tangential, 2500 N/m normal, 0.05 N m/rad
// torsional. By hand: F = m_g / 2, tangential W / 2, twisting e W / 2 at each finger, so
// both slide for m_g <= W / mu and both twist for m_g <= 2 (e W / (2 beta))^(3/4).
TEST(ConstraintStateMap, CanSpinBandEndsAtTheHertzTwistingLimit) {
  const double r = 0.033, weight = 0.35 * 9.81, mu8 = 0.8, e = 0.002;
  const double inch = 0.0254, psi = 4.4482216152605 / (inch * inch);
  const double beta = hertz_twisting_coefficient(mu8, 0.5 * inch, 40000 * psi, 0.45);
  FingertipStiffness k;
  k << 1500, 1500, 2500, 0, 0, 0.05;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d p1(-r, -e, 0), p2(r, -e, 0);
  SlipGrasp grasp;
  grasp.contacts = {make_slip_contact(p1, -X, k, mu8, beta), make_slip_contact(p2, X, k, mu8, beta)};
  Eigen::Matrix<double, 2, 3> p, n;
  p << p1.transpose(), p2.transpose();
  n << -1, 0, 0, 1, 0, 0;
  const std::vector<Wrench> unit = grasp_force_two(p, n, 1.0).contact_wrenches;
  const Wrench we = make_wrench({0, 0, -weight}, {0, 0, 0});
  const double slide = weight / mu8, twist = 2.0 * std::pow(e * weight / (2.0 * beta), 0.75);
  ASSERT_LT(slide, twist);
  using C = ContactType;
  const auto band = grasp_force_range(grasp, unit, we, {C::kPointWithFriction, C::kPointWithFriction}, 0, 100);
  ASSERT_EQ(band.size(), 1u);
  EXPECT_NEAR(band[0].lo, slide, 1e-9 * slide);
  EXPECT_NEAR(band[0].hi, twist, 1e-9 * twist);
  // In the band the can spins about the contact line, the one twist eq. 3.2 leaves.
  std::vector<Wrench> wg;
  for (const auto& u : unit) wg.push_back(0.5 * (slide + twist) * u);
  const ConstraintState s = constraint_state(grasp, wg, we);
  const StateMotion m = state_motion(grasp, s, we);
  ASSERT_EQ(m.outcome, SlipOutcome::kUniqueTwist);
  EXPECT_TRUE(m.twist.tail<3>().normalized().cwiseAbs().isApprox(X, 1e-12));
  EXPECT_LT((m.twist.head<3>() + m.twist.tail<3>().cross(p2)).norm(), 1e-12);  // axis = contact line
  EXPECT_GT(m.twist.dot(we), 0.0);
}

}  // namespace
}  // namespace dexhand::slip
