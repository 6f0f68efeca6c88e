// summarise_contacts on hand-made contact points: the force on the body is -(fn n + f1 d1 +
// f2 d2) summed per group, the point the normal-force-weighted mean, NaN for an empty group,
// and link -1 (the base) counts as the palm.
#include <cmath>

#include <gtest/gtest.h>

#include "dexhand/sim/contact_summary.hpp"

namespace dexhand::sim {
namespace {

ContactPoint point(int link, Eigen::Vector3d at, double fn, double f1) {
  ContactPoint c;
  c.link = link;
  c.position_on_b = at;
  c.normal_on_b = Eigen::Vector3d::UnitX();  // from the body toward the finger
  c.normal_force = fn;
  c.friction1 = f1;
  c.dir1 = Eigen::Vector3d::UnitZ();
  c.friction2 = 0.0;
  c.dir2 = Eigen::Vector3d::UnitY();
  return c;
}

TEST(ContactSummary, SumsForcesOnTheBodyPerGroup) {
  const std::vector<int> group_of_link = {0, 0, 1, 1};  // links 0-1 thumb, 2-3 index
  const ContactPoint pts[] = {point(1, {0, 0, 0}, 1.0, 0.2), point(0, {0, 0, 0.01}, 3.0, 0.0),
                              point(3, {0.02, 0, 0}, 2.0, -0.5), point(-1, {0, 0.05, 0}, 0.5, 0.0)};
  const ContactSummary s = summarise_contacts(pts, 4, group_of_link);
  EXPECT_LT((s.force[0] - Eigen::Vector3d(-4.0, 0.0, -0.2)).norm(), 1e-15);
  EXPECT_EQ(s.normal_force[0], 4.0);
  EXPECT_EQ(s.count[0], 2.0);
  EXPECT_LT((s.point[0] - Eigen::Vector3d(0, 0, 0.0075)).norm(), 1e-15);  // (1*0 + 3*0.01) / 4
  EXPECT_LT((s.force[1] - Eigen::Vector3d(-2.0, 0.0, 0.5)).norm(), 1e-15);
  EXPECT_EQ(s.count[4], 1.0);  // link -1: the palm
  EXPECT_EQ(s.count[2], 0.0);
  EXPECT_TRUE(std::isnan(s.point[2][0]));
}

TEST(ContactSummary, PerLinkMergesPointsAndNormalsAndFiltersTheBody) {
  // Hand-made points: the expected values are the sums and weighted means by hand.
  ContactPoint a = point(1, {0, 0, 0}, 1.0, 0.2), b = point(1, {0, 0, 0}, 3.0, 0.0);
  a.position_on_a = Eigen::Vector3d(0.0, 0.0, 0.0);
  b.position_on_a = Eigen::Vector3d(0.0, 0.0, 0.04);
  b.normal_on_b = Eigen::Vector3d(0.0, 1.0, 0.0);
  a.body_b = b.body_b = 7;
  ContactPoint other = point(2, {0, 0, 0}, 5.0, 0.0);  // on another body
  other.body_b = 8;
  ContactPoint zero = point(-1, {0, 0, 0}, 0.0, 0.0);  // touching without force: equal weights
  zero.body_b = 7;
  zero.position_on_a = Eigen::Vector3d(0.1, 0.0, 0.0);
  const ContactPoint pts[] = {a, b, other, zero};
  LinkContacts lc;
  lc.resize(3);
  summarise_link_contacts(pts, 4, lc, 7);
  EXPECT_EQ(lc.count[2], 2.0);  // link 1 -> row 2
  EXPECT_EQ(lc.count[3], 0.0);  // body 8's point left out
  EXPECT_LT((lc.force[2] - Eigen::Vector3d(-1.0, -3.0, -0.2)).norm(), 1e-15);
  EXPECT_LT((lc.point[2] - Eigen::Vector3d(0.0, 0.0, 0.03)).norm(), 1e-15);  // (1*0 + 3*0.04) / 4
  // -(0.25 x + 0.75 y), normalised: into the body.
  EXPECT_LT((lc.normal[2] - Eigen::Vector3d(-0.25, -0.75, 0.0).normalized()).norm(), 1e-15);
  EXPECT_EQ(lc.count[0], 1.0);
  EXPECT_LT((lc.point[0] - Eigen::Vector3d(0.1, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_TRUE(std::isnan(lc.point[1][0]) && std::isnan(lc.normal[3][2]));
  summarise_link_contacts(pts, 4, lc);  // every body
  EXPECT_EQ(lc.count[3], 1.0);
  EXPECT_EQ(lc.normal_force[3], 5.0);
}

}  // namespace
}  // namespace dexhand::sim
