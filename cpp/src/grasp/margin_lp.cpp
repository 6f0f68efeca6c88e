#include "dexhand/grasp/margin_lp.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dexhand {

namespace {
constexpr double kInfinite = 1e29;  // a bound at or beyond this is absent (OSQP_INFTY is 1e30)
constexpr double kDualTol = 1e-12;  // a multiplier below -kDualTol (relative) makes its side leave
constexpr double kDirTol = 1e-12;   // a side blocks the step when M_c d exceeds this (relative)
}  // namespace

// Side indices: 2 i (upper of row i), 2 i + 1 (lower of row i), then 2 rows + 2 j (x_j <=
// c_j + box), 2 rows + 2 j + 1 (-x_j <= box - c_j), then the cap t <= t_cap. The last
// coordinate of every vector of dim n1 is t.

MarginLp::MarginLp(int rows, int n)
    : rows_(rows), n_(n), n1_(n + 1), ncon_(2 * rows + 2 * n + 1) {
  B_.setZero(n1_, n1_);
  Bt_.setZero(n1_, n1_);
  perm_.assign(static_cast<size_t>(n1_), 0);
  permt_.assign(static_cast<size_t>(n1_), 0);
  basis_.assign(static_cast<size_t>(n1_), 0);
  in_basis_.assign(static_cast<size_t>(ncon_), 0);
  xt_.setZero(n1_);
  mu_.setZero(n1_);
  d_.setZero(n1_);
  rhs_b_.setZero(n1_);
  y_.setZero(rows_);
  x_.setZero(n_);
}

bool MarginLp::exists(int c, const Eigen::Ref<const Eigen::VectorXd>& l,
                      const Eigen::Ref<const Eigen::VectorXd>& u) const noexcept {
  if (c >= 2 * rows_) return true;
  const int i = c / 2;
  return (c % 2 == 0) ? u[i] < kInfinite : l[i] > -kInfinite;
}

double MarginLp::row_dot(int c, const Eigen::Ref<const Eigen::MatrixXd>& A, const double* v) const noexcept {
  if (c < 2 * rows_) {
    const int i = c / 2;
    double s = 0.0;
    for (int j = 0; j < n_; ++j) s += A(i, j) * v[j];
    return (c % 2 == 0 ? s : -s) + v[n_];
  }
  if (c < ncon_ - 1) {
    const int j = (c - 2 * rows_) / 2;
    return (c % 2 == 0) ? v[j] : -v[j];
  }
  return v[n_];
}

double MarginLp::rhs(int c, const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
                     const Eigen::Ref<const Eigen::VectorXd>& centre) const noexcept {
  if (c < 2 * rows_) return (c % 2 == 0) ? u[c / 2] : -l[c / 2];
  if (c < ncon_ - 1) {
    const int j = (c - 2 * rows_) / 2;
    return (c % 2 == 0) ? centre[j] + box_ : box_ - centre[j];
  }
  return t_cap_;
}

bool MarginLp::factor(Eigen::MatrixXd& M, std::vector<int>& perm, int n) noexcept {
  // In place: P M = L U, L unit lower; perm[k] = the row swapped with k at step k.
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(M(k, k));
    for (int i = k + 1; i < n; ++i) {
      if (std::abs(M(i, k)) > best) {
        best = std::abs(M(i, k));
        p = i;
      }
    }
    perm[static_cast<size_t>(k)] = p;
    if (!(best > 0.0)) return false;
    if (p != k) M.row(k).swap(M.row(p));
    for (int i = k + 1; i < n; ++i) {
      M(i, k) /= M(k, k);
      const double f = M(i, k);
      if (f != 0.0)
        for (int j = k + 1; j < n; ++j) M(i, j) -= f * M(k, j);
    }
  }
  return true;
}

void MarginLp::lu_solve(const Eigen::MatrixXd& M, const std::vector<int>& perm, int n, double* b) noexcept {
  for (int k = 0; k < n; ++k) std::swap(b[k], b[perm[static_cast<size_t>(k)]]);
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < i; ++j) b[i] -= M(i, j) * b[j];
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) b[i] -= M(i, j) * b[j];
    b[i] /= M(i, i);
  }
}

MarginLp::Outcome MarginLp::solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& l,
                                  const Eigen::Ref<const Eigen::VectorXd>& u,
                                  const Eigen::Ref<const Eigen::VectorXd>& centre, double box, double t_cap,
                                  int max_pivots) noexcept {
  box_ = box;
  t_cap_ = t_cap;
  pivots_ = 0;
  std::fill(in_basis_.begin(), in_basis_.end(), 0);
  // Start: x = c - box (every lower box side basic), t the least slack of the rows' sides
  // and the cap there (the first of equals).
  for (int j = 0; j < n_; ++j) xt_[j] = centre[j] - box_;
  xt_[n_] = 0.0;
  int first = ncon_ - 1;
  double tmin = t_cap_;
  for (int c = 0; c < 2 * rows_; ++c) {
    if (!exists(c, l, u)) continue;
    const double s = rhs(c, l, u, centre) - row_dot(c, A, xt_.data());  // t = 0 in xt_
    if (s < tmin) {
      tmin = s;
      first = c;
    }
  }
  for (int j = 0; j < n_; ++j) basis_[static_cast<size_t>(j)] = 2 * rows_ + 2 * j + 1;
  basis_[static_cast<size_t>(n_)] = first;
  for (int b : basis_) in_basis_[static_cast<size_t>(b)] = 1;

  while (true) {
    // The basis rows B (n1 x n1), its LU and that of B^T.
    for (int p = 0; p < n1_; ++p) {
      const int c = basis_[static_cast<size_t>(p)];
      B_.row(p).setZero();
      if (c < 2 * rows_) {
        const double sg = (c % 2 == 0) ? 1.0 : -1.0;
        for (int j = 0; j < n_; ++j) B_(p, j) = sg * A(c / 2, j);
        B_(p, n_) = 1.0;
      } else if (c < ncon_ - 1) {
        B_(p, (c - 2 * rows_) / 2) = (c % 2 == 0) ? 1.0 : -1.0;
      } else {
        B_(p, n_) = 1.0;
      }
    }
    Bt_ = B_.transpose();
    if (!factor(B_, perm_, n1_) || !factor(Bt_, permt_, n1_)) return Outcome::kSingular;
    for (int p = 0; p < n1_; ++p) rhs_b_[p] = rhs(basis_[static_cast<size_t>(p)], l, u, centre);
    xt_ = rhs_b_;
    lu_solve(B_, perm_, n1_, xt_.data());
    mu_.setZero();
    mu_[n_] = 1.0;
    lu_solve(Bt_, permt_, n1_, mu_.data());
    const double mscale = std::max(1.0, mu_.cwiseAbs().maxCoeff());
    int leave = -1;
    for (int p = 0; p < n1_; ++p) {
      if (mu_[p] < -kDualTol * mscale &&
          (leave < 0 || basis_[static_cast<size_t>(p)] < basis_[static_cast<size_t>(leave)]))
        leave = p;
    }
    if (leave < 0) break;  // optimal
    if (pivots_ >= max_pivots) return Outcome::kPivotLimit;
    // Move off side `leave`: B d = -e_leave keeps the other basic sides active.
    d_.setZero();
    d_[leave] = -1.0;
    lu_solve(B_, perm_, n1_, d_.data());
    const double dscale = std::max(1.0, d_.cwiseAbs().maxCoeff());
    int enter = -1;
    double step = 0.0;
    // Sides in index order (Bland): a row's two sides share a_i . d and a_i . x.
    for (int i = 0; i < rows_; ++i) {
      const bool up = u[i] < kInfinite, lo = l[i] > -kInfinite;
      if (!up && !lo) continue;
      double ad = 0.0, ax = 0.0;
      for (int j = 0; j < n_; ++j) {
        ad += A(i, j) * d_[j];
        ax += A(i, j) * xt_[j];
      }
      for (int side = 0; side < 2; ++side) {
        const int cs = 2 * i + side;
        if ((side == 0 && !up) || (side == 1 && !lo) || in_basis_[static_cast<size_t>(cs)]) continue;
        const double md = (side == 0 ? ad : -ad) + d_[n_];
        if (md <= kDirTol * dscale) continue;
        const double mx = (side == 0 ? ax : -ax) + xt_[n_];
        const double s = std::max(0.0, (side == 0 ? u[i] : -l[i]) - mx) / md;
        if (enter < 0 || s < step) {  // strict: the smallest index among equal steps
          enter = cs;
          step = s;
        }
      }
    }
    for (int c = 2 * rows_; c < ncon_; ++c) {
      if (in_basis_[static_cast<size_t>(c)]) continue;
      const double md = row_dot(c, A, d_.data());
      if (md <= kDirTol * dscale) continue;
      const double s = std::max(0.0, rhs(c, l, u, centre) - row_dot(c, A, xt_.data())) / md;
      if (enter < 0 || s < step) {
        enter = c;
        step = s;
      }
    }
    if (enter < 0) return Outcome::kSingular;  // cannot happen: the box and the cap bound every direction
    in_basis_[static_cast<size_t>(basis_[static_cast<size_t>(leave)])] = 0;
    basis_[static_cast<size_t>(leave)] = enter;
    in_basis_[static_cast<size_t>(enter)] = 1;
    ++pivots_;
  }
  t_ = xt_[n_];
  x_ = xt_.head(n_);
  y_.setZero();
  box_mu_ = 0.0;
  for (int p = 0; p < n1_; ++p) {
    const int c = basis_[static_cast<size_t>(p)];
    const double m = std::max(0.0, mu_[p]);
    if (c < 2 * rows_) {
      y_[c / 2] += (c % 2 == 0) ? m : -m;
    } else if (c < ncon_ - 1) {
      box_mu_ += m;
    }
  }
  return Outcome::kOptimal;
}

}  // namespace dexhand
