#include "dexhand/grasp/force_distribution_basis.hpp"

namespace dexhand {

namespace {

// Column x (dim m, stride 1) <- H_i x, H_i = I - tau v v^T, v = [0 (i); 1; qr(i+1:m, i)].
inline void reflect(const double* v, int i, int m, double tau, double* x) noexcept {
  double w = x[i];
  for (int r = i + 1; r < m; ++r) w += v[r] * x[r];
  w *= tau;
  x[i] -= w;
  for (int r = i + 1; r < m; ++r) x[r] -= w * v[r];
}

}  // namespace

void householder_q_columns(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau, int first,
                           Eigen::MatrixXd& out) noexcept {
  const int m = static_cast<int>(qr.rows());
  const int p = static_cast<int>(tau.size());
  const int k = m - first;
  out.setZero();
  for (int j = 0; j < k; ++j) out(first + j, j) = 1.0;
  // Q e_j = H_0 (H_1 (... H_{p-1} e_j)); H_i works on rows i.. only.
  for (int i = p - 1; i >= 0; --i) {
    if (tau[i] == 0.0) continue;
    const double* v = qr.col(i).data();
    for (int j = 0; j < k; ++j) reflect(v, i, m, tau[i], out.col(j).data());
  }
}

void householder_q_apply(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau,
                         Eigen::Ref<Eigen::VectorXd> x) noexcept {
  const int m = static_cast<int>(qr.rows());
  for (int i = static_cast<int>(tau.size()) - 1; i >= 0; --i) {
    if (tau[i] == 0.0) continue;
    reflect(qr.col(i).data(), i, m, tau[i], x.data());
  }
}

}  // namespace dexhand
