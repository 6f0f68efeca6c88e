// Hertz contact of the Salisbury fingertip (seed 000 eq. 6.3-6.19). Expected values: the
// seed's own numbers in inch-pound units (E = 40,000 psi, Poisson 0.45, R = 0.5 in,
// mu = 1: Delta = 2.0e-5, P0 = 1247.9 F^(1/3) psi, a = 0.020 F^(1/3) in,
// M = 1.15e-2 F^(4/3) in-lb), converted from SI here; and eq. 6.13 integrated
// numerically over the contact disc.
#include <cmath>

#include <gtest/gtest.h>

#include "dexhand/slip/contact_type_relation.hpp"
#include "dexhand/slip/hertz_contact.hpp"

namespace dexhand::slip {
namespace {

constexpr double kInch = 0.0254;           // m
constexpr double kPound = 4.4482216152605;  // N (lbf)
constexpr double kPsi = kPound / (kInch * kInch);
const double E = 40000 * kPsi, nu = 0.45, R = 0.5 * kInch;

TEST(HertzContact, SalisburyFingertipMatchesEq619) {
  EXPECT_NEAR(hertz_compliance(E, nu) * kPsi, 2.0e-5, 0.01e-5);  // 1/psi
  for (double F_lb : {0.5, 1.0, 2.0, 5.0}) {
    const double F = F_lb * kPound;
    const double a_in = hertz_contact_radius(F, R, E, nu) / kInch;
    EXPECT_NEAR(a_in / std::cbrt(F_lb), 0.020, 0.0005);  // "a = 0.020 F^(1/3) in"
    const double M_inlb = hertz_max_twisting_moment(F, 1.0, R, E, nu) / (kPound * kInch);
    EXPECT_NEAR(M_inlb / std::pow(F_lb, 4.0 / 3.0), 1.15e-2, 0.005e-2);  // eq. 6.19
    const double P0_psi = hertz_peak_pressure(F, R, E, nu) / kPsi;
    EXPECT_NEAR(P0_psi / std::cbrt(F_lb), 1247.9, 2.0);  // sec. 6.3
    // Eq. 6.17: M = beta F^(4/3).
    EXPECT_NEAR(hertz_twisting_coefficient(1.0, R, E, nu) * std::pow(F, 4.0 / 3.0),
                hertz_max_twisting_moment(F, 1.0, R, E, nu), 1e-15);
  }
}

TEST(HertzContact, Eq613IntegratedOverTheDiscGivesEq615) {
  // M = int mu r P dA with P = P0 sqrt(1 - r^2/a^2): midpoint rule in r (20000 rings).
  const double F = 3.0, mu = 0.7;
  const double a = hertz_contact_radius(F, R, E, nu), P0 = hertz_peak_pressure(F, R, E, nu);
  double M = 0.0, load = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double r = a * (i + 0.5) / n, dr = a / n;
    const double P = P0 * std::sqrt(1.0 - r * r / (a * a));
    M += mu * r * P * 2.0 * M_PI * r * dr;
    load += P * 2.0 * M_PI * r * dr;
  }
  EXPECT_NEAR(load, F, 1e-6 * F);  // eq. 6.4
  EXPECT_NEAR(M, hertz_max_twisting_moment(F, mu, R, E, nu), 1e-6 * M);
}

TEST(HertzContact, SofterCounterSurfaceWidensTheContact) {
  EXPECT_GT(hertz_contact_radius(1.0, R, E, nu, E, nu), hertz_contact_radius(1.0, R, E, nu));
  EXPECT_EQ(hertz_contact_radius(0.0, R, E, nu), 0.0);
  EXPECT_THROW(hertz_contact_radius(-1.0, R, E, nu), std::invalid_argument);
  EXPECT_THROW(hertz_contact_radius(1.0, R, E, 0.7), std::invalid_argument);
  EXPECT_THROW(hertz_contact_radius(1.0, 0.0, E, nu), std::invalid_argument);
}

TEST(ContactTypeRelation, Coulomb2dFollowsEq62) {
  EXPECT_EQ(coulomb_contact_type_2d(0.4, -1.0, 0.5), ContactType::kPointWithFriction);
  EXPECT_EQ(coulomb_contact_type_2d(-0.5, -1.0, 0.5), ContactType::kPointWithoutFriction);
  EXPECT_EQ(coulomb_contact_type_2d(0.6, -1.0, 0.5), ContactType::kPointWithoutFriction);
  EXPECT_EQ(coulomb_contact_type_2d(0.0, 0.0, 0.5), ContactType::kNoContact);
  EXPECT_EQ(coulomb_contact_type_2d(0.0, 0.1, 0.5), ContactType::kNoContact);
  EXPECT_THROW(coulomb_contact_type_2d(0.0, -1.0, -0.1), std::invalid_argument);
}

TEST(ContactTypeRelation, ThreeDimensionsAddTheHertzTwistingLimit) {
  const double beta = hertz_twisting_coefficient(1.0, R, E, nu);
  const double F = 4.0, Mmax = beta * std::pow(F, 4.0 / 3.0);
  auto w = [&](double ft, double mz) { return make_wrench({ft, 0, -F}, {0, 0, mz}); };
  EXPECT_EQ(contact_type_from_wrench(w(1.0, 0.5 * Mmax), 1.0, beta), ContactType::kSoftFinger);
  EXPECT_EQ(contact_type_from_wrench(w(1.0, 1.01 * Mmax), 1.0, beta), ContactType::kPointWithFriction);
  EXPECT_EQ(contact_type_from_wrench(w(-1.01 * F, 0.0), 1.0, beta), ContactType::kPointWithoutFriction);
  EXPECT_EQ(contact_type_from_wrench(make_wrench({0, 0, 0.1}, {0, 0, 0}), 1.0, beta), ContactType::kNoContact);
  EXPECT_EQ(contact_type_from_wrench(w(0.0, 0.0), 1.0, 0.0), ContactType::kPointWithFriction);
}

}  // namespace
}  // namespace dexhand::slip
