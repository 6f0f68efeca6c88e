// Contact types and basis wrenches (seed 000 sec. 2.3, fig. 2.2-2.3) and the constraint
// state count of sec. 2.6. Expected values: the figure's lists and n^m.
#include <gtest/gtest.h>

#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/permissible_twists.hpp"

namespace dexhand::slip {
namespace {

TEST(ContactType, BasisWrenchCountsFollowFigure22) {
  EXPECT_EQ(basis_wrenches(ContactType::kPlaneWithFriction).size(), 11u);
  EXPECT_EQ(basis_wrenches(ContactType::kLineWithFriction).size(), 9u);
  EXPECT_EQ(basis_wrenches(ContactType::kSoftFinger).size(), 7u);
  EXPECT_EQ(basis_wrenches(ContactType::kPlaneWithoutFriction).size(), 5u);
  EXPECT_EQ(basis_wrenches(ContactType::kPointWithFriction).size(), 5u);
  EXPECT_EQ(basis_wrenches(ContactType::kLineWithoutFriction).size(), 3u);
  EXPECT_EQ(basis_wrenches(ContactType::kPointWithoutFriction).size(), 1u);
  EXPECT_EQ(basis_wrenches(ContactType::kNoContact).size(), 0u);
}

TEST(ContactType, BasisWrenchesAreUnitAndOnlyTheNormalForceIsOneSided) {
  for (int n = 1; n <= 8; ++n) {
    const auto basis = basis_wrenches(contact_type_from_number(n));
    for (const Wrench& w : basis) {
      EXPECT_DOUBLE_EQ(w.norm(), 1.0);
      EXPECT_EQ((w.array() != 0.0).count(), 1);
      // Every component but f_z comes with its opposite; f_z only as -1 (the finger pushes).
      bool has_opposite = false;
      for (const Wrench& u : basis) has_opposite |= (u + w).isZero(0.0);
      if (w(2) != 0.0) {
        EXPECT_EQ(w(2), -1.0);
        EXPECT_FALSE(has_opposite);
      } else {
        EXPECT_TRUE(has_opposite);
      }
    }
  }
  // The soft finger adds the moment about the normal to the point contact with friction.
  const auto soft = basis_wrenches(ContactType::kSoftFinger);
  EXPECT_TRUE(std::any_of(soft.begin(), soft.end(), [](const Wrench& w) { return w(5) == 1.0; }));
}

TEST(ContactType, FingertipNumberingIsSection23s) {
  const auto t = fingertip_contact_types();
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(static_cast<int>(t[0]), 1);
  EXPECT_EQ(contact_type_name(t[0]), "soft finger");
  EXPECT_EQ(contact_type_name(t[1]), "point with friction");
  EXPECT_EQ(contact_type_name(t[2]), "point without friction");
  EXPECT_EQ(contact_type_name(t[3]), "no contact");
  EXPECT_THROW(contact_type_from_number(0), std::invalid_argument);
  EXPECT_THROW(contact_type_from_number(9), std::invalid_argument);
}

TEST(ContactType, ThreeFingertipsHave64ConstraintStatesAndFiveHave1024) {
  // Sec. 2.6: 4^3 = 64 for three fingertips. (The OCR's "4^5 or 2048" for the five
  // fingers of a human hand is 1024: 4^5.)
  const auto s3 = all_constraint_states(3, fingertip_contact_types());
  EXPECT_EQ(s3.size(), 64u);
  EXPECT_EQ(constraint_state_string(s3.front()), "[1, 1, 1]");
  EXPECT_EQ(constraint_state_string(s3.back()), "[4, 4, 4]");
  // All distinct.
  for (size_t i = 0; i < s3.size(); ++i)
    for (size_t j = i + 1; j < s3.size(); ++j) EXPECT_NE(s3[i], s3[j]);
  EXPECT_EQ(all_constraint_states(5, fingertip_contact_types()).size(), 1024u);
  EXPECT_THROW(all_constraint_states(-1, fingertip_contact_types()), std::invalid_argument);
}

TEST(ContactType, ContactFrameHasTheNormalAsZAndIsRightHanded) {
  const Eigen::Vector3d p(0.1, -0.2, 0.3), n(1.0, 2.0, -0.5);
  const SpatialTransform f = contact_frame(p, n);
  EXPECT_TRUE(f.rotation().col(2).isApprox(n.normalized(), 1e-15));
  EXPECT_TRUE((f.rotation().transpose() * f.rotation()).isIdentity(1e-14));
  EXPECT_NEAR(f.rotation().determinant(), 1.0, 1e-14);
  EXPECT_TRUE(f.translation().isApprox(p));
  EXPECT_THROW(contact_frame(p, Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace dexhand::slip
