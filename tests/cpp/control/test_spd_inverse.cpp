// spd_inverse and the per-tick laws that use it, against the computations they replaced
// (issue 15): Eigen's pivoted LDL^T, the M^-1 that consistent_pinv and the tendon force
// estimator each factorised, and the estimator's eigensolver as its singularity test. The
// reference values are the old code, kept here verbatim.
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/spd_inverse.hpp"
#include "dexhand/control/tendon_force_estimator.hpp"
#include "dexhand/model/hand_data.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

template <typename Mat>
double rel_diff(const Mat& a, const Mat& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// The hand's state at a random posture inside the joint limits (some trials with a finger
// stretched straight, near its singularity).
JointVector random_q(std::mt19937& rng, bool stretch) {
  const HandModel& m = hand();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = m.lower_limits()[j] + (0.05 + 0.9 * u(rng)) * (m.upper_limits()[j] - m.lower_limits()[j]);
  }
  if (stretch) {
    const int f = static_cast<int>(u(rng) * kNumFingers) % kNumFingers;
    for (int j = 1; j < kJointsPerFinger; ++j) q[4 * f + j] = 1e-3 * u(rng);
  }
  return q;
}

// consistent_pinv as it was before issue 15's cut (its own M^-1, Eigen's LDL^T).
Eigen::Matrix<double, 4, 3> old_consistent_pinv(const ContactJacobian& J, const FingerMatrix& M, double lambda) {
  const FingerMatrix Minv = M.ldlt().solve(FingerMatrix::Identity());
  const double scale = Minv.trace() / kJointsPerFinger;
  const Eigen::Matrix3d A = J * Minv * J.transpose() + lambda * lambda * scale * Eigen::Matrix3d::Identity();
  return Minv * J.transpose() * A.ldlt().solve(Eigen::Matrix3d::Identity());
}

TEST(SpdInverse, EqualsEigensLdltOnTheHandsMassBlocksAndOperationalMatrices) {
  HandData d(hand());
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst4 = 0.0, worst3 = 0.0, worst3_cond = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector qd;
    for (int j = 0; j < kNumJoints; ++j) qd[j] = u(rng);
    compute_all_terms(hand(), d, random_q(rng, trial % 4 == 0), qd);
    for (int f = 0; f < kNumFingers; ++f) {
      const Eigen::Matrix4d M = d.mass.block<4, 4>(4 * f, 4 * f);
      const Eigen::Matrix4d ref = M.ldlt().solve(Eigen::Matrix4d::Identity());
      const Eigen::Matrix4d inv = spd_inverse(M);
      worst4 = std::max(worst4, rel_diff(inv, ref));
      EXPECT_EQ(inv, inv.transpose());  // mirrored: symmetric to the last bit
      const Eigen::Matrix<double, 3, 4> Jv = d.tip_jacobian[f].topRows<3>();
      const Eigen::Matrix3d A = Jv * ref * Jv.transpose();
      const double d3 = rel_diff(spd_inverse(A), Eigen::Matrix3d(A.ldlt().solve(Eigen::Matrix3d::Identity())));
      // Both carry an error of cond(A) eps: a stretched finger's A is ill-conditioned
      // (cond up to ~1e7 here), so the bound is 1e-12 where cond(A) <= 1e3 and
      // cond(A) x 1e-15 beyond.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A, Eigen::EigenvaluesOnly);
      const double cond = eig.eigenvalues()[2] / eig.eigenvalues()[0];
      if (cond <= 1e3) {
        worst3 = std::max(worst3, d3);
      } else {
        worst3_cond = std::max(worst3_cond, d3 / (cond * 1e-15));
      }
    }
  }
  std::printf("spd_inverse vs LDLT, 200 states x 4 fingers: 4x4 %.3g, 3x3 %.3g (cond <= 1e3), "
              "3x3 ill-conditioned %.3g of cond(A) 1e-15\n", worst4, worst3, worst3_cond);
  EXPECT_LT(worst4, 1e-12);
  EXPECT_LT(worst3, 1e-12);
  EXPECT_LT(worst3_cond, 1.0);
}

TEST(SpdInverse, AMatrixThatIsNotPositiveDefiniteGoesToLdltBitForBit) {
  // Indefinite (eigenvalues 3, -1, 1) and singular: the fallback is Eigen's own answer.
  Eigen::Matrix3d A;
  A << 1, 2, 0, 2, 1, 0, 0, 0, 1;
  EXPECT_FALSE(spd_positive_definite(A));
  const Eigen::Matrix3d ref = A.ldlt().solve(Eigen::Matrix3d::Identity());
  EXPECT_EQ(spd_inverse(A), ref);
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(3, 3) = 0.0;
  const Eigen::Matrix4d inv = spd_inverse(S);
  const Eigen::Matrix4d ref4 = S.ldlt().solve(Eigen::Matrix4d::Identity());
  EXPECT_TRUE(((inv.array() == ref4.array()) || (inv.array().isNaN() && ref4.array().isNaN())).all());
  EXPECT_TRUE(spd_positive_definite(Eigen::Matrix3d::Identity()));
}

TEST(SpdInverse, ConsistentPinvFromTheTicksInverseEqualsTheOldComputation) {
  HandData d(hand());
  std::mt19937 rng(16);
  double worst = 0.0, worst_stretched = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const bool stretched = trial % 4 == 0;
    compute_all_terms(hand(), d, random_q(rng, stretched), JointVector::Zero());
    for (int f = 0; f < kNumFingers; ++f) {
      const FingerMatrix M = d.mass.block<4, 4>(4 * f, 4 * f);
      const ContactJacobian J = d.tip_jacobian[f].topRows<3>();
      for (double lambda : {0.0, 0.01}) {
        const auto ref = old_consistent_pinv(J, M, lambda);
        double& w = stretched ? worst_stretched : worst;
        w = std::max(w, rel_diff(consistent_pinv(J, M, lambda), ref));
        w = std::max(w, rel_diff(consistent_pinv_from_inverse(J, spd_inverse(M), lambda), ref));
      }
    }
  }
  std::printf("consistent_pinv vs the old computation: %.3g (postures inside the limits), %.3g (a finger "
              "stretched)\n", worst, worst_stretched);
  EXPECT_LT(worst, 1e-12);
  // A stretched finger's undamped inverse is ill-conditioned (sigma_min ~ 1e-3 m/rad,
  // cond(J M^-1 J^T) up to ~1e7): both computations carry cond eps there.
  EXPECT_LT(worst_stretched, 1e-8);
}

// The estimator as it was before issue 15's cut: its eigensolver on every finger, its own
// M^-1 and Eigen's LDL^T.
struct OldEstimate {
  std::array<Eigen::Vector3d, kNumFingers> raw;
  std::array<bool, kNumFingers> near{};
  std::array<double, kNumFingers> s_min{};
};
OldEstimate old_estimate(const TendonForceEstimatorConfig& config, const TendonMatrix& R, const TendonVector& tension,
                         const JointVector& tau_model, const std::array<FingerJacobian, kNumFingers>& jacobians,
                         const Eigen::Matrix<double, kNumJoints, kNumJoints>& mass) {
  OldEstimate out;
  const JointVector tau = R * tension - tau_model;
  for (int f = 0; f < kNumFingers; ++f) {
    const int o = f * kJointsPerFinger;
    const Eigen::Matrix<double, 3, kJointsPerFinger> Jv = jacobians[f].topRows<3>();
    const Eigen::Matrix<double, kJointsPerFinger, 1> tau_f = tau.segment<kJointsPerFinger>(o);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Jv * Jv.transpose(), Eigen::EigenvaluesOnly);
    const double s_min = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
    out.s_min[f] = s_min;
    out.near[f] = s_min < config.singular_threshold;
    double lambda2 = 0.0;
    if (out.near[f]) {
      const double r = s_min / config.singular_threshold;
      lambda2 = (1.0 - r * r) * config.max_damping * config.max_damping;
    }
    const Eigen::Matrix4d Minv = mass.block<4, 4>(o, o).ldlt().solve(Eigen::Matrix4d::Identity());
    const double scale = Minv.trace() / kJointsPerFinger;
    const Eigen::Matrix3d A = Jv * Minv * Jv.transpose() + lambda2 * scale * Eigen::Matrix3d::Identity();
    out.raw[f] = A.ldlt().solve(Jv * (Minv * tau_f));
  }
  return out;
}

TEST(SpdInverse, TendonEstimatorEqualsTheOldComputationWithTheSameSingularityFlags) {
  const HandModel& m = hand();
  HandData d(m);
  TendonForceEstimatorConfig cfg;
  cfg.filter_hz = 0.0;
  TendonForceEstimator est(cfg), est_inv(cfg);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ut(0.0, 20.0), u(-1.0, 1.0);
  double worst = 0.0;
  int near = 0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector qd, tau_model;
    for (int j = 0; j < kNumJoints; ++j) qd[j] = u(rng), tau_model[j] = 0.1 * u(rng);
    compute_all_terms(m, d, random_q(rng, trial % 2 == 0), qd);
    TendonVector T;
    for (int t = 0; t < T.size(); ++t) T[t] = ut(rng);
    const OldEstimate ref = old_estimate(cfg, m.tendon_matrix(), T, tau_model, d.tip_jacobian, d.mass);
    est.update(m.tendon_matrix(), T, tau_model, d.tip_jacobian, d.mass);
    std::array<Eigen::Matrix4d, kNumFingers> Minv;
    for (int f = 0; f < kNumFingers; ++f) Minv[f] = spd_inverse(Eigen::Matrix4d(d.mass.block<4, 4>(4 * f, 4 * f)));
    est_inv.update_from_inverse(m.tendon_matrix(), T, tau_model, d.tip_jacobian, Minv);
    for (int f = 0; f < kNumFingers; ++f) {
      ASSERT_EQ(est.near_singular(f), ref.near[f]) << "trial " << trial << " finger " << f << " s_min " << ref.s_min[f];
      EXPECT_EQ(est.sigma_min(f), ref.s_min[f]);  // the same eigensolver: bit for bit
      near += ref.near[f];
      worst = std::max(worst, (est.raw_force(f) - ref.raw[f]).norm() / std::max(1.0, ref.raw[f].norm()));
      EXPECT_EQ(est.raw_force(f), est_inv.raw_force(f));
    }
  }
  std::printf("tendon estimator vs the old computation: %.3g (%d near-singular fingers)\n", worst, near);
  EXPECT_GT(near, 20);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace dexhand
