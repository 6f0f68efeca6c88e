// householder_q_columns / householder_q_apply against the computation they replaced in
// ForceDistribution::decompose (issue 15): Eigen's householderQ().evalTo, the full m x m Q.
#include <random>

#include <gtest/gtest.h>

#include <Eigen/QR>

#include "dexhand/grasp/force_distribution_basis.hpp"

namespace dexhand {
namespace {

TEST(ForceDistributionBasis, ColumnsAndProductEqualEigensFullQ) {
  std::mt19937 rng(15);
  std::normal_distribution<double> n(0.0, 1.0);
  double worst = 0.0;
  for (int m : {3, 6, 9, 12, 16}) {
    for (int trial = 0; trial < 50; ++trial) {
      // G^T (m x 6) of a random grasp, rank 6 or (every fifth trial) rank 5.
      Eigen::MatrixXd Gt(m, 6);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < 6; ++j) Gt(i, j) = n(rng);
      if (trial % 5 == 0) Gt.col(5) = Gt.col(0) - 2.0 * Gt.col(1);
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Gt);
      const int r = static_cast<int>(qr.rank());
      Eigen::MatrixXd Q(m, m);
      Eigen::RowVectorXd ws(m);
      qr.householderQ().evalTo(Q, ws);
      Eigen::MatrixXd N(m, m - r);
      householder_q_columns(qr.matrixQR(), qr.hCoeffs(), r, N);
      if (m > r) worst = std::max(worst, (N - Q.rightCols(m - r)).cwiseAbs().maxCoeff());
      Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
      for (int i = 0; i < r; ++i) y[i] = n(rng);
      const Eigen::VectorXd ref = Q.leftCols(r) * y.head(r);
      householder_q_apply(qr.matrixQR(), qr.hCoeffs(), y);
      worst = std::max(worst, (y - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
    }
  }
  std::printf("householder columns vs evalTo: %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);  // Q is orthonormal: entries <= 1, so this is relative
}

}  // namespace
}  // namespace dexhand
