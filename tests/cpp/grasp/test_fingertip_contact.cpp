// Fingertip-object contact geometry against closed forms (distances to a sphere, box
// faces and a cylinder's side and cap), and the contact-point Jacobian against a finite
// difference of the touching point.
#include <gtest/gtest.h>

#include "dexhand/grasp/fingertip_contact.hpp"
#include "dexhand/model/hand_data.hpp"

namespace dexhand {
namespace {

ObjectModel box(double hx, double hy, double hz) {
  ObjectModel m;
  m.shape = ObjectModel::Shape::kBox;
  m.half_extents = {hx, hy, hz};
  m.mass = 0.1;
  return m;
}

TEST(FingertipContact, SphereObject) {
  ObjectModel s;
  s.shape = ObjectModel::Shape::kSphere;
  s.half_extents.setConstant(0.05);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  const auto c = fingertip_contact(s, pose, {0.1, 0.08, 0.0}, 0.01);
  EXPECT_NEAR(c.gap, 0.08 - 0.05 - 0.01, 1e-12);
  EXPECT_TRUE(c.point.isApprox(Eigen::Vector3d(0.1, 0.05, 0.0), 1e-12));
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0.0, -1.0, 0.0), 1e-12));  // into the object
}

TEST(FingertipContact, BoxFaceEdgeAndInside) {
  const ObjectModel b = box(0.065, 0.03, 0.015);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Rotate the block 90 deg about z: its y face now points along -x/+x of the palm.
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto c = fingertip_contact(b, pose, {0.05, 0.0, 0.0}, 0.01);
  EXPECT_NEAR(c.gap, 0.05 - 0.03 - 0.01, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0), 1e-12));
  // Off an edge: distance to the edge line.
  pose.setIdentity();
  c = fingertip_contact(b, pose, {0.065 + 0.03, 0.03 + 0.04, 0.0}, 0.0);
  EXPECT_NEAR(c.gap, 0.05, 1e-12);
  // Inside, nearest the +z face 5 mm away.
  c = fingertip_contact(b, pose, {0.0, 0.0, 0.010}, 0.01);
  EXPECT_NEAR(c.gap, -0.005 - 0.01, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0.0, 0.0, -1.0), 1e-12));
}

TEST(FingertipContact, CylinderSideAndCap) {
  ObjectModel cyl;
  cyl.shape = ObjectModel::Shape::kCylinder;
  cyl.half_extents = {0.033, 0.033, 0.061};
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  auto c = fingertip_contact(cyl, pose, {0.03, 0.04, 0.0}, 0.005);
  EXPECT_NEAR(c.gap, 0.05 - 0.033 - 0.005, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(-0.6, -0.8, 0.0), 1e-12));
  c = fingertip_contact(cyl, pose, {0.0, 0.01, 0.08}, 0.005);
  EXPECT_NEAR(c.gap, 0.08 - 0.061 - 0.005, 1e-12);
  EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0.0, 0.0, -1.0), 1e-12));
}

TEST(FingertipContact, ContactPointJacobianIsTheTouchingPointsVelocity) {
  // The point tip + r n, with n held fixed, moves with the tip link: its velocity is
  // Jv qd + w x (r n) = (Jv - [r n]x Jw) qd. Checked by a finite difference of FK.
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  HandData d(hand);
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) q[j] = 0.3 + 0.05 * j;
  compute_all_terms(hand, d, q, JointVector::Zero());
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (int f = 0; f < kNumFingers; ++f) {
    const double radius = hand.fingertip_radius(f);
    const auto Jc = contact_point_jacobian(d.tip_jacobian[f], n, radius);
    const Eigen::Matrix4d T0 = d.tip_pose[f];
    // The touching point fixed in the tip link: its tip-frame coordinates.
    const Eigen::Vector3d local = T0.topLeftCorner<3, 3>().transpose() * (radius * n);
    for (int j = 0; j < kJointsPerFinger; ++j) {
      const double h = 1e-7;
      JointVector qh = q;
      qh[4 * f + j] += h;
      forward_kinematics(hand, d, qh);
      const Eigen::Matrix4d T1 = d.tip_pose[f];
      const Eigen::Vector3d p0 = T0.topRightCorner<3, 1>() + T0.topLeftCorner<3, 3>() * local;
      const Eigen::Vector3d p1 = T1.topRightCorner<3, 1>() + T1.topLeftCorner<3, 3>() * local;
      EXPECT_LT(((p1 - p0) / h - Jc.col(j)).norm(), 1e-6) << f << " " << j;
    }
  }
}

}  // namespace
}  // namespace dexhand
