#include "dexhand/grasp/distribution_feasibility.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

#include "dexhand/grasp/exact_lp.hpp"
#include "dexhand/grasp/grasp_properties.hpp"

namespace dexhand {

namespace {

constexpr double kBalanceTolerance = 1e-6;  // as ForceDistributionSettings::balance_tolerance

int num_inequality_rows(const Grasp& g, double f_max, int L) {
  int rows = 0;
  for (int i = 0; i < g.num_contacts(); ++i) rows += num_pyramid_rows(g.contact(i).model(), L) + (std::isinf(f_max) ? 1 : 2);
  return rows;
}

// The inequality rows A lambda <= b of the file comment.
void inequality_rows(const Grasp& g, double f_min, double f_max, int L, PyramidKind kind, Eigen::MatrixXd& A,
                     Eigen::VectorXd& b) {
  const int m = g.num_forces();
  const int rows = num_inequality_rows(g, f_max, L);
  A = Eigen::MatrixXd::Zero(rows, m);
  b = Eigen::VectorXd::Zero(rows);
  int r = 0;
  for (int i = 0; i < g.num_contacts(); ++i) {
    const Contact& c = g.contact(i);
    const int o = g.offset(i), np = num_pyramid_rows(c.model(), L);
    if (np > 0) pyramid_rows(c, L, kind, A.block(r, o, np, c.size()));
    r += np;
    A(r, o) = -1.0;
    b[r++] = -f_min;
    if (!std::isinf(f_max)) {
      A(r, o) = 1.0;
      b[r++] = f_max;
    }
  }
}

mpq_class dot(const Eigen::Ref<const Eigen::VectorXd>& a, const RationalVector& x, size_t x0 = 0) {
  mpq_class s = 0;
  for (Eigen::Index j = 0; j < a.size(); ++j)
    if (a[j] != 0.0) s += mpq_class(a[j]) * x[x0 + static_cast<size_t>(j)];
  return s;
}

}  // namespace

DistributionFeasibility distribution_feasibility(const Grasp& g, const Wrench& w, double f_min, double f_max, int L,
                                                 PyramidKind kind) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("distribution_feasibility: " + what); };
  if (!w.allFinite()) bad("w_ext has a non-finite entry");
  if (!std::isfinite(f_min) || f_min < 0.0) bad("f_min must be finite and >= 0, got " + std::to_string(f_min));
  if (std::isnan(f_max) || !(f_max > 0.0) || f_max < f_min)
    bad("f_max must be > 0 and >= f_min (or inf), got " + std::to_string(f_max));
  if (L < 3) bad("cone_sides must be >= 3, got " + std::to_string(L));

  DistributionFeasibility res;
  res.cone_sides = L;
  res.kind = kind;
  const int m = g.num_forces();
  // Balance rows: G itself when rank G = 6; else the r rows U_r^T G of its SVD, and a w
  // with a part U_0^T w outside range(G) is unbalanceable (the float decision of the
  // file comment). Exactly, a rounded rank-deficient G is rank 6 and would fix the
  // squeeze at a value set by rounding.
  res.rank = rank(g.grasp_matrix());
  Eigen::MatrixXd G = g.grasp_matrix();
  Eigen::VectorXd wr = w;
  Eigen::MatrixXd Ur = Eigen::MatrixXd::Identity(6, 6);
  if (res.rank < 6) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g.grasp_matrix(), Eigen::ComputeFullU);
    const Eigen::MatrixXd& U = svd.matrixU();
    const Eigen::VectorXd out = U.rightCols(6 - res.rank).transpose() * w;
    if (out.cwiseAbs().maxCoeff() > kBalanceTolerance * (1.0 + w.cwiseAbs().maxCoeff())) {
      res.unbalanceable = true;
      // u in the left null space (G^T u = 0 to rounding), w . u = 1, v = 0.
      res.dual_balance = U.rightCols(6 - res.rank) * out / out.squaredNorm();
      res.dual_rows = Eigen::VectorXd::Zero(num_inequality_rows(g, f_max, L));
      return res;
    }
    Ur = U.leftCols(res.rank);
    G = Ur.transpose() * g.grasp_matrix();
    wr = Ur.transpose() * w;
  }
  const int nb = static_cast<int>(G.rows());
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  inequality_rows(g, f_min, f_max, L, kind, A, b);
  const Eigen::Index nin = A.rows();

  // Primal: G lambda = -w, A lambda <= b (objective 0: any point is the answer).
  ExactLp primal;
  primal.c = Eigen::VectorXd::Zero(m);
  primal.A_eq = G;
  primal.b_eq = -wr;
  primal.A_in = A;
  primal.b_in = b;
  const ExactLpSolution p = solve_exact_lp(primal);
  res.pivots += p.pivots;
  if (p.status == ExactLpStatus::kOptimal) {
    for (int r = 0; r < nb; ++r)
      if (dot(G.row(r).transpose(), p.x) != -mpq_class(wr[r]))
        throw std::runtime_error("distribution_feasibility: the exact LP's forces do not balance w_ext exactly (row " +
                                 std::to_string(r) + ")");
    for (Eigen::Index r = 0; r < nin; ++r)
      if (dot(A.row(r).transpose(), p.x) > mpq_class(b[r]))
        throw std::runtime_error("distribution_feasibility: the exact LP's forces violate inequality row " +
                                 std::to_string(r));
    res.feasible = true;
    res.forces = p.x_rounded;
    return res;
  }
  if (p.status != ExactLpStatus::kInfeasible)
    throw std::runtime_error(std::string("distribution_feasibility: primal LP ") + to_string(p.status));

  // Farkas: y = [u (nb, free); v (nin) >= 0], G^T u + A^T v = 0, -w . u + b . v = -1.
  const Eigen::Index n = nb + nin;
  ExactLp farkas;
  farkas.c = Eigen::VectorXd::Zero(n);
  farkas.A_eq = Eigen::MatrixXd::Zero(m + 1, n);
  farkas.A_eq.block(0, 0, m, nb) = G.transpose();
  farkas.A_eq.block(0, nb, m, nin) = A.transpose();
  farkas.A_eq.block(m, 0, 1, nb) = -wr.transpose();
  farkas.A_eq.block(m, nb, 1, nin) = b.transpose();
  farkas.b_eq = Eigen::VectorXd::Zero(m + 1);
  farkas.b_eq[m] = -1.0;
  farkas.A_in = Eigen::MatrixXd::Zero(nin, n);
  farkas.A_in.block(0, nb, nin, nin) = -Eigen::MatrixXd::Identity(nin, nin);
  farkas.b_in = Eigen::VectorXd::Zero(nin);
  const ExactLpSolution d = solve_exact_lp(farkas);
  res.pivots += d.pivots;
  if (d.status != ExactLpStatus::kOptimal)
    throw std::runtime_error(std::string("distribution_feasibility: the primal LP is infeasible but its Farkas LP is ") +
                             to_string(d.status));
  // Exact check of the certificate (the LP's rows are these, but the check is the claim).
  for (Eigen::Index r = 0; r < nin; ++r)
    if (d.x[static_cast<size_t>(nb + r)] < 0) throw std::runtime_error("distribution_feasibility: Farkas v < 0");
  for (int j = 0; j < m; ++j) {
    const mpq_class s = dot(G.col(j), d.x, 0) + dot(A.col(j), d.x, static_cast<size_t>(nb));
    if (s != 0) throw std::runtime_error("distribution_feasibility: Farkas G^T u + A^T v != 0 at column " + std::to_string(j));
  }
  if (dot(-wr, d.x, 0) + dot(b, d.x, static_cast<size_t>(nb)) >= 0) throw std::runtime_error("distribution_feasibility: Farkas -w.u + b.v >= 0");
  res.dual_balance = Ur * d.x_rounded.head(nb);
  res.dual_rows = d.x_rounded.tail(nin);
  return res;
}

}  // namespace dexhand
