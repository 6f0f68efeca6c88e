#include "dexhand/control/spd_inverse.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace dexhand {

namespace {

// Lower-triangular L with A = L L^T, and the reciprocals of its diagonal; false if a
// pivot is not > 0 or not finite.
template <int N>
bool cholesky(const Eigen::Matrix<double, N, N>& A, Eigen::Matrix<double, N, N>& L,
              Eigen::Matrix<double, N, 1>& inv_diag) noexcept {
  for (int j = 0; j < N; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    L(j, j) = ljj;
    inv_diag[j] = 1.0 / ljj;
    for (int i = j + 1; i < N; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv_diag[j];
    }
  }
  return true;
}

template <int N>
Eigen::Matrix<double, N, N> inverse(const Eigen::Matrix<double, N, N>& A) noexcept {
  using Mat = Eigen::Matrix<double, N, N>;
  Mat L;
  Eigen::Matrix<double, N, 1> inv_diag;
  if (!cholesky<N>(A, L, inv_diag)) return A.ldlt().solve(Mat::Identity());
  // X = L^-1 (lower triangular), column by column by forward substitution.
  Mat X = Mat::Zero();
  for (int j = 0; j < N; ++j) {
    X(j, j) = inv_diag[j];
    for (int i = j + 1; i < N; ++i) {
      double s = 0.0;
      for (int k = j; k < i; ++k) s -= L(i, k) * X(k, j);
      X(i, j) = s * inv_diag[i];
    }
  }
  // A^-1 = X^T X, one triangle computed and mirrored.
  Mat out;
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      double s = 0.0;
      for (int k = i; k < N; ++k) s += X(k, i) * X(k, j);
      out(i, j) = s;
      out(j, i) = s;
    }
  }
  return out;
}

}  // namespace

Eigen::Matrix3d spd_inverse(const Eigen::Matrix3d& A) noexcept { return inverse<3>(A); }

Eigen::Matrix4d spd_inverse(const Eigen::Matrix4d& A) noexcept { return inverse<4>(A); }

bool spd_positive_definite(const Eigen::Matrix3d& A) noexcept {
  Eigen::Matrix3d L;
  Eigen::Vector3d inv_diag;
  return cholesky<3>(A, L, inv_diag);
}

}  // namespace dexhand
