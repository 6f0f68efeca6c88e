// The force hysteresis of ContactTracker (the geometry it reads has its own test,
// tests/cpp/grasp/test_fingertip_contact.cpp).
#include <gtest/gtest.h>

#include "dexhand/control/contact_tracker.hpp"

namespace dexhand {
namespace {

ObjectModel box(double hx, double hy, double hz) {
  ObjectModel m;
  m.shape = ObjectModel::Shape::kBox;
  m.half_extents = {hx, hy, hz};
  m.mass = 0.1;
  return m;
}

TEST(ContactTracker, InContactOnForceWithHysteresisAndAGeometricGate) {
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  const ObjectModel b = box(0.065, 0.03, 0.015);
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const double r = hand.fingertip_radius(0);
  std::array<Eigen::Vector3d, kNumFingers> tips, force;
  for (int f = 0; f < kNumFingers; ++f) {
    tips[f] = Eigen::Vector3d(0.0, 0.0, 0.015 + r - 0.001);  // touching the +z face
    force[f] = Eigen::Vector3d(0.0, 0.0, 0.0);
  }
  tips[3] = Eigen::Vector3d(0.0, 0.0, 0.015 + r + 0.05);  // 5 cm away
  ContactTracker tracker;  // on 0.3 N, off 0.1 N, gate 1 cm
  tracker.update(hand, b, pose, tips, force);
  EXPECT_EQ(tracker.num_in_contact(), 0);
  for (auto& f : force) f = Eigen::Vector3d(0.0, 0.0, -0.5);  // pushing down into the box
  tracker.update(hand, b, pose, tips, force);
  EXPECT_TRUE(tracker.in_contact(0));
  EXPECT_NEAR(tracker.normal_force(0), 0.5, 1e-12);
  EXPECT_FALSE(tracker.in_contact(3));  // the force is there but the finger is far away
  force[0] = Eigen::Vector3d(0.0, 0.0, -0.2);  // between off and on: stays in contact
  tracker.update(hand, b, pose, tips, force);
  EXPECT_TRUE(tracker.in_contact(0));
  force[0] = Eigen::Vector3d(0.0, 0.0, -0.05);
  tracker.update(hand, b, pose, tips, force);
  EXPECT_FALSE(tracker.in_contact(0));
  force[0] = Eigen::Vector3d(0.0, 0.0, -0.2);  // below on: stays out
  tracker.update(hand, b, pose, tips, force);
  EXPECT_FALSE(tracker.in_contact(0));
}

}  // namespace
}  // namespace dexhand
