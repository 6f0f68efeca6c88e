// HandModel on the bundled Utah-MIT hand: structure, tendon routing, allocation-free
// algorithms, and the errors for bad files. Numbers are checked against pybullet in
// tests/python/test_model.py; here the checks are structural and closed-form.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dexhand/model/hand_data.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& urdf, const std::string& tendons = "") {
  try {
    HandModel::from_urdf(urdf, tendons);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(HandModel, HasTheUtahMitStructure) {
  const HandModel& m = hand();
  EXPECT_EQ(m.num_joints(), 16);
  EXPECT_EQ(m.num_tendons(), 32);
  ASSERT_EQ(m.joint_names().size(), 16u);
  EXPECT_EQ(m.joint_names()[0], "thumb_abd");
  EXPECT_EQ(m.joint_names()[7], "index_dip");
  EXPECT_EQ(m.joint_names()[15], "ring_dip");
  EXPECT_EQ(m.tendon_names().size(), 32u);
  for (int f = 0; f < kNumFingers; ++f) {
    EXPECT_EQ(m.chain(f).getNrOfJoints(), 4u);
    EXPECT_GT(m.fingertip_radius(f), 0.003);
    EXPECT_LT(m.fingertip_radius(f), 0.03);
  }
  EXPECT_TRUE((m.lower_limits().array() < m.upper_limits().array()).all());
  EXPECT_EQ(m.finger_index("middle"), 2);
  EXPECT_THROW(m.finger_index("pinky"), std::invalid_argument);
}

TEST(HandModel, TendonMatrixHasAFlexorAndExtensorPerJointAndProximalCoupling) {
  const TendonMatrix& R = hand().tendon_matrix();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_GT(R(j, 2 * j), 0.0) << "flexor of joint " << j;
    EXPECT_LT(R(j, 2 * j + 1), 0.0) << "extensor of joint " << j;
    const int finger = j / kJointsPerFinger;
    for (int k = 0; k < kNumTendons; ++k) {
      const int tj = k / 2;
      const bool crosses = tj / kJointsPerFinger == finger && j <= tj;
      if (!crosses) {
        EXPECT_EQ(R(j, k), 0.0) << "joint " << j << " tendon " << k;
      }
    }
  }
  // Coupling: the dip flexor of the index also acts on the index's proximal joints.
  const int index_dip_flexor = 2 * 7;
  EXPECT_GT(R(5, index_dip_flexor), 0.0);
  EXPECT_GT(R(6, index_dip_flexor), 0.0);
  // Full row rank: every joint torque can be made.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R);
  EXPECT_GT(svd.singularValues()(kNumJoints - 1), 1e-4);
  // Equal tension in every tendon gives no torque: pretension is free.
  EXPECT_LT((R * TendonVector::Ones()).norm(), 1e-12);
}

TEST(HandModel, JacobianMatchesFiniteDifferenceOfFingertipPosition) {
  const HandModel& m = hand();
  HandData d(m);
  JointVector q = 0.5 * (m.lower_limits() + m.upper_limits());
  fingertip_jacobians(m, d, q);
  const auto J = d.tip_jacobian;
  const double h = 1e-6;
  for (int f = 0; f < kNumFingers; ++f) {
    for (int j = 0; j < kJointsPerFinger; ++j) {
      JointVector qp = q, qm = q;
      qp[f * 4 + j] += h;
      qm[f * 4 + j] -= h;
      forward_kinematics(m, d, qp);
      const Eigen::Vector3d pp = d.tip_pose[f].block<3, 1>(0, 3);
      forward_kinematics(m, d, qm);
      const Eigen::Vector3d pm = d.tip_pose[f].block<3, 1>(0, 3);
      const Eigen::Vector3d v = (pp - pm) / (2 * h);
      EXPECT_LT((v - J[f].block<3, 1>(0, j)).norm(), 1e-7) << "finger " << f << " joint " << j;
    }
  }
}

TEST(HandModel, MassMatrixIsSymmetricPositiveDefinite) {
  const HandModel& m = hand();
  HandData d(m);
  JointVector q = 0.3 * m.lower_limits() + 0.7 * m.upper_limits();
  joint_dynamics(m, d, q, JointVector::Zero());
  EXPECT_LT((d.mass - d.mass.transpose()).norm(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.mass);
  EXPECT_GT(eig.eigenvalues()(0), 0.0);
  EXPECT_LT(d.coriolis.norm(), 1e-15);  // qd = 0
}

TEST(HandModel, GravityTorqueIsLinearInGravity) {
  // g(q) = -sum_i J_com,i^T m_i g is linear in g: g_x + g_y must equal g_{x+y}.
  const HandModel& m = hand();
  HandData d(m);
  JointVector q = 0.5 * (m.lower_limits() + m.upper_limits());
  set_gravity(m, d, {3.0, 0.0, 0.0});
  joint_dynamics(m, d, q, JointVector::Zero());
  const JointVector gx = d.gravity;
  set_gravity(m, d, {0.0, -2.0, 0.0});
  joint_dynamics(m, d, q, JointVector::Zero());
  const JointVector gy = d.gravity;
  set_gravity(m, d, {3.0, -2.0, 0.0});
  joint_dynamics(m, d, q, JointVector::Zero());
  EXPECT_LT((d.gravity - gx - gy).norm(), 1e-12);
  EXPECT_GT(gx.norm(), 1e-6);
}

TEST(HandModel, OnePassTermsEqualTheKdlSolvers) {
  // compute_all_terms (our one-pass recursion) against KDL's ChainJntToJacSolver and
  // ChainDynParam, themselves checked against pybullet in tests/python/test_model.py.
  const HandModel& m = hand();
  HandData kdl(m), one(m);
  set_gravity(m, kdl, {1.0, -4.0, -8.0});
  set_gravity(m, one, {1.0, -4.0, -8.0});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0), v(-3.0, 3.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q, qd;
    for (int j = 0; j < kNumJoints; ++j) {
      q[j] = m.lower_limits()[j] + u(rng) * (m.upper_limits()[j] - m.lower_limits()[j]);
      qd[j] = v(rng);
    }
    fingertip_jacobians(m, kdl, q);
    joint_dynamics(m, kdl, q, qd);
    compute_all_terms(m, one, q, qd);
    // Relative to each finger's largest entry of the term (M ~ 1e-5 kg m^2, g ~ 1e-2 N m):
    // the recursion is another evaluation order of the same sums, so only rounding differs.
    const auto rel = [](const auto& a, const auto& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
    };
    for (int f = 0; f < kNumFingers; ++f) {
      const int o = f * kJointsPerFinger;
      EXPECT_LT(rel(one.tip_pose[f], kdl.tip_pose[f]), 1e-12);
      EXPECT_LT(rel(one.tip_jacobian[f], kdl.tip_jacobian[f]), 1e-12);
      const auto Mk = kdl.mass.block<kJointsPerFinger, kJointsPerFinger>(o, o);
      const auto Mo = one.mass.block<kJointsPerFinger, kJointsPerFinger>(o, o);
      EXPECT_LT(rel(Mo, Mk), 1e-12) << "finger " << f;
      EXPECT_LT(rel(one.coriolis.segment<kJointsPerFinger>(o), kdl.coriolis.segment<kJointsPerFinger>(o)), 1e-12);
      EXPECT_LT(rel(one.gravity.segment<kJointsPerFinger>(o), kdl.gravity.segment<kJointsPerFinger>(o)), 1e-12);
      worst = std::max({worst, rel(Mo, Mk),
                        rel(one.coriolis.segment<kJointsPerFinger>(o), kdl.coriolis.segment<kJointsPerFinger>(o)),
                        rel(one.gravity.segment<kJointsPerFinger>(o), kdl.gravity.segment<kJointsPerFinger>(o))});
    }
    // The fingers share only the palm: M stays block diagonal.
    const double off_diagonal = one.mass.block<kJointsPerFinger, kNumJoints - kJointsPerFinger>(0, kJointsPerFinger).norm();
    EXPECT_EQ(off_diagonal, 0.0);
  }
  std::printf("compute_all_terms vs KDL, 200 random states: worst relative difference %.3g\n", worst);
}

TEST(HandModelErrors, MissingFileIsNamed) {
  const std::string e = error_of("/nonexistent/hand.urdf");
  EXPECT_NE(e.find("/nonexistent/hand.urdf"), std::string::npos) << e;
}

TEST(HandModelErrors, MalformedXmlIsNamed) {
  const std::string p = write_temp("malformed.urdf", "<robot name='x'><link name='palm'>");
  const std::string e = error_of(p);
  EXPECT_NE(e.find(p), std::string::npos) << e;
  EXPECT_NE(e.find("not valid URDF"), std::string::npos) << e;
}

TEST(HandModelErrors, UrdfWithoutTheFingersNamesTheMissingLink) {
  const std::string p = write_temp("nofingers.urdf", R"(<robot name="x">
    <link name="palm"/><link name="thumb_tip"/>
    <joint name="j" type="fixed"><parent link="palm"/><child link="thumb_tip"/></joint></robot>)");
  const std::string e = error_of(p);
  EXPECT_NE(e.find("thumb"), std::string::npos) << e;
  EXPECT_NE(e.find(p), std::string::npos) << e;
}

TEST(HandModelErrors, BadTendonFileIsNamedWithTheProblem) {
  const std::string urdf = HandModel::default_urdf_path();
  const std::string missing = error_of(urdf, "/nonexistent/t.yaml");
  EXPECT_NE(missing.find("/nonexistent/t.yaml"), std::string::npos) << missing;

  const std::string few = write_temp("few.tendons.yaml",
                                     "tension_limits: {min: 1, max: 40}\ntendons: []\n");
  EXPECT_NE(error_of(urdf, few).find("32 tendons"), std::string::npos) << error_of(urdf, few);

  const std::string bad = write_temp("bad.tendons.yaml", "tendons: [ {");
  EXPECT_NE(error_of(urdf, bad).find("YAML"), std::string::npos) << error_of(urdf, bad);
}

}  // namespace
}  // namespace dexhand
