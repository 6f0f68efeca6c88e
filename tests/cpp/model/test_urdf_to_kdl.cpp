// The URDF -> KDL converter on a small two-link model whose kinematics and inertia
// are worked out by hand below (the expected values are closed forms, not KDL output).
#include <cmath>

#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chaindynparam.hpp>
#include <urdf_parser/urdf_parser.h>

#include "dexhand/model/urdf_to_kdl.hpp"

namespace dexhand {
namespace {

// base -> (revolute about joint-frame y, origin (0.1, 0, 0), rpy (pi/2, 0, 0)) -> arm
// arm: mass 2 kg, COM at (0, 0, 0.05) in the link frame, inertial frame rotated by
// yaw pi/2, principal moments ixx=0.01, iyy=0.02, izz=0.03 in the inertial frame.
// arm -> (fixed, origin (0, 0, 0.2)) -> tip
constexpr const char* kUrdf = R"(
<robot name="two_link">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="tip_fixed" type="fixed">
    <parent link="arm"/><child link="tip"/><origin xyz="0 0 0.2"/>
  </joint>
  <link name="tip"><inertial><mass value="0.1"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>)";

class UrdfToKdl : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = urdf::parseURDF(kUrdf);
    ASSERT_TRUE(model_);
    tree_ = urdf_to_kdl_tree(*model_, "two_link");
    ASSERT_TRUE(tree_.getChain("base", "tip", chain_));
  }
  urdf::ModelInterfaceSharedPtr model_;
  KDL::Tree tree_;
  KDL::Chain chain_;
};

TEST_F(UrdfToKdl, TreeHasEveryLinkAndOneJoint) {
  EXPECT_EQ(tree_.getNrOfSegments(), 2u);  // arm, tip (the root is not a segment)
  EXPECT_EQ(tree_.getNrOfJoints(), 1u);
  EXPECT_EQ(chain_.getNrOfJoints(), 1u);
  EXPECT_EQ(chain_.getSegment(0).getJoint().getName(), "j1");
  EXPECT_EQ(chain_.getSegment(1).getJoint().getType(), KDL::Joint::Fixed);
}

TEST_F(UrdfToKdl, JointAxisIsRotatedIntoTheParentFrame) {
  // rpy (pi/2, 0, 0) = Rx(pi/2) maps the joint-frame y axis to the parent's z axis.
  const KDL::Joint& j = chain_.getSegment(0).getJoint();
  EXPECT_NEAR(j.JointAxis().x(), 0.0, 1e-12);
  EXPECT_NEAR(j.JointAxis().y(), 0.0, 1e-12);
  EXPECT_NEAR(j.JointAxis().z(), 1.0, 1e-12);
  EXPECT_NEAR(j.JointOrigin().x(), 0.1, 1e-12);
}

TEST_F(UrdfToKdl, ForwardKinematicsMatchesClosedForm) {
  // Tip at q: origin (0.1,0,0) + Rz(q) Rx(pi/2) (0,0,0.2) = (0.1,0,0) + Rz(q) (0,-0.2,0).
  KDL::ChainFkSolverPos_recursive fk(chain_);
  for (double q : {0.0, 0.4, -0.9}) {
    KDL::JntArray jq(1);
    jq(0) = q;
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(jq, f), 0);
    EXPECT_NEAR(f.p.x(), 0.1 + 0.2 * std::sin(q), 1e-12);
    EXPECT_NEAR(f.p.y(), -0.2 * std::cos(q), 1e-12);
    EXPECT_NEAR(f.p.z(), 0.0, 1e-12);
  }
}

TEST_F(UrdfToKdl, InertiaIsMovedIntoTheLinkFrame) {
  const KDL::RigidBodyInertia I = chain_.getSegment(0).getInertia();
  EXPECT_DOUBLE_EQ(I.getMass(), 2.0);
  EXPECT_NEAR(I.getCOG().z(), 0.05, 1e-12);
  // Yaw pi/2 swaps the x and y principal axes: about the COM in link axes
  // Ixx = 0.02, Iyy = 0.01, Izz = 0.03. KDL stores the inertia about the link origin
  // (parallel axis, d = 0.05 along z): Ixx + m d^2, Iyy + m d^2, Izz.
  const KDL::RotationalInertia Io = I.getRotationalInertia();
  const double md2 = 2.0 * 0.05 * 0.05;
  EXPECT_NEAR(Io.data[0], 0.02 + md2, 1e-12);
  EXPECT_NEAR(Io.data[4], 0.01 + md2, 1e-12);
  EXPECT_NEAR(Io.data[8], 0.03, 1e-12);
  EXPECT_NEAR(Io.data[1], 0.0, 1e-12);
}

TEST_F(UrdfToKdl, GravityTorqueMatchesClosedForm) {
  // Joint axis = parent z; gravity -9.81 along parent x. The arm COM sits at
  // Rz(q) (0, -0.05, 0) from the axis and the tip mass at Rz(q) (0, -0.2, 0):
  // tau_g = d/dq of potential = m g . d(p)/dq with p_x = r sin(q):
  // g(q) = 9.81 cos(q) (2 * 0.05 + 0.1 * 0.2).
  KDL::ChainDynParam dyn(chain_, KDL::Vector(-9.81, 0, 0));
  KDL::JntArray jq(1), g(1);
  jq(0) = 0.3;
  ASSERT_GE(dyn.JntToGravity(jq, g), 0);
  EXPECT_NEAR(g(0), 9.81 * std::cos(0.3) * (2 * 0.05 + 0.1 * 0.2), 1e-10);
}

TEST(UrdfToKdlErrors, FloatingJointIsRefusedWithItsName) {
  const char* urdf = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  auto m = urdf::parseURDF(urdf);
  ASSERT_TRUE(m);
  try {
    urdf_to_kdl_tree(*m, "r.urdf");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("free"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("r.urdf"), std::string::npos) << e.what();
  }
}

TEST(UrdfToKdlErrors, AJointLimitMustNameBothBounds) {
  // urdfdom itself accepts `lowr=` and reads lower = 0 (the thumb's abduction then becomes
  // [0, 34.4] deg instead of [-34.4, 34.4]); shown here, then refused by the check.
  std::string bad = kUrdf;
  bad.replace(bad.find("lower=\"-1\""), 10, "lowr=\"-1\"");
  auto m = urdf::parseURDF(bad);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->getJoint("j1")->limits->lower, 0.0);
  try {
    check_joint_limits_name_both_bounds(bad, "two_link.urdf");
    FAIL() << "a limit without lower= was accepted";
  } catch (const std::runtime_error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("two_link.urdf"), std::string::npos) << w;
    EXPECT_NE(w.find("'j1'"), std::string::npos) << w;
    EXPECT_NE(w.find("lower="), std::string::npos) << w;
  }
  std::string no_upper = kUrdf;
  no_upper.replace(no_upper.find("upper=\"1\""), 9, "");
  EXPECT_THROW(check_joint_limits_name_both_bounds(no_upper, "t"), std::runtime_error);
  // The model as written, a commented-out joint, and a fixed joint are fine.
  EXPECT_NO_THROW(check_joint_limits_name_both_bounds(kUrdf, "t"));
  EXPECT_NO_THROW(check_joint_limits_name_both_bounds(
      std::string("<robot><!-- <joint name=\"x\" type=\"revolute\"><limit upper=\"1\"/></joint> -->") +
          "</robot>", "t"));
}

}  // namespace
}  // namespace dexhand
