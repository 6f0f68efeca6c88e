// Exact vertex enumeration and LPs through cddlib's GMP rational build (libcddgmp).
#include "dexhand/envelop/exact_polyhedron.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#define GMPRATIONAL
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>

#include "../internal/cddlib_session.hpp"
#include "cdd_exact.hpp"

namespace dexhand {
namespace internal {
namespace {

void check_finite(const Eigen::MatrixXd& M, const char* what) {
  if (!M.allFinite()) {
    throw std::invalid_argument(std::string(what) + ": non-finite entry");
  }
}

void check_sizes(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq,
                 const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in, long n) {
  if (n < 1) throw std::invalid_argument("polyhedron: dimension n must be >= 1");
  if (A_eq.rows() != b_eq.size() || (A_eq.rows() > 0 && A_eq.cols() != n)) {
    throw std::invalid_argument("polyhedron: A_eq is " + std::to_string(A_eq.rows()) + " x " +
                                std::to_string(A_eq.cols()) + ", b_eq has " +
                                std::to_string(b_eq.size()) + " entries, n = " +
                                std::to_string(n));
  }
  if (A_in.rows() != b_in.size() || (A_in.rows() > 0 && A_in.cols() != n)) {
    throw std::invalid_argument("polyhedron: A_in is " + std::to_string(A_in.rows()) + " x " +
                                std::to_string(A_in.cols()) + ", b_in has " +
                                std::to_string(b_in.size()) + " entries, n = " +
                                std::to_string(n));
  }
  if (A_eq.rows() + A_in.rows() == 0) {
    throw std::invalid_argument("polyhedron: no constraint (A_eq and A_in both empty)");
  }
  check_finite(A_eq, "polyhedron A_eq");
  check_finite(b_eq, "polyhedron b_eq");
  check_finite(A_in, "polyhedron A_in");
  check_finite(b_in, "polyhedron b_in");
}

struct MatrixDeleter {
  void operator()(dd_MatrixPtr M) const { dd_FreeMatrix(M); }
};
using MatrixHandle = std::unique_ptr<dd_matrixdata, MatrixDeleter>;

// cddlib's H-form: rows [b, -A] meaning b - A x >= 0; equality rows in linset.
MatrixHandle make_h_matrix(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq,
                           const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in, long n) {
  const long k = A_eq.rows(), l = A_in.rows();
  MatrixHandle M(dd_CreateMatrix(k + l, n + 1));
  M->representation = dd_Inequality;
  M->numbtype = dd_Rational;
  for (long i = 0; i < k; ++i) {
    dd_set_d(M->matrix[i][0], b_eq(i));
    for (long j = 0; j < n; ++j) dd_set_d(M->matrix[i][j + 1], -A_eq(i, j));
    set_addelem(M->linset, i + 1);
  }
  for (long i = 0; i < l; ++i) {
    dd_set_d(M->matrix[k + i][0], b_in(i));
    for (long j = 0; j < n; ++j) dd_set_d(M->matrix[k + i][j + 1], -A_in(i, j));
  }
  return M;
}

}  // namespace

RationalVector exact_product(const Eigen::MatrixXd& M, const RationalVector& y) {
  RationalVector out(static_cast<size_t>(M.rows()), mpq_class(0));
  for (long i = 0; i < M.rows(); ++i) {
    for (long j = 0; j < M.cols(); ++j) {
      if (M(i, j) != 0.0 && y[static_cast<size_t>(j)] != 0) {
        out[static_cast<size_t>(i)] += mpq_class(M(i, j)) * y[static_cast<size_t>(j)];
      }
    }
  }
  return out;
}

mpq_class exact_dot(const Eigen::VectorXd& a, const RationalVector& y) {
  mpq_class s(0);
  for (long j = 0; j < a.size(); ++j) {
    if (a(j) != 0.0) s += mpq_class(a(j)) * y[static_cast<size_t>(j)];
  }
  return s;
}

Eigen::VectorXd to_double(const RationalVector& y) {
  Eigen::VectorXd v(static_cast<long>(y.size()));
  for (size_t i = 0; i < y.size(); ++i) v(static_cast<long>(i)) = y[i].get_d();
  return v;
}

ExactGenerators exact_generators(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq,
                                 const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in) {
  const long n = A_eq.rows() > 0 ? A_eq.cols() : A_in.cols();
  check_sizes(A_eq, b_eq, A_in, b_in, n);
  const auto cdd = cddlib_session();
  MatrixHandle H = make_h_matrix(A_eq, b_eq, A_in, b_in, n);
  dd_ErrorType err = dd_NoError;
  dd_PolyhedraPtr P = dd_DDMatrix2Poly(H.get(), &err);
  if (err != dd_NoError || P == nullptr) {
    if (P) dd_FreePolyhedra(P);
    throw std::runtime_error("cddlib: vertex enumeration failed (dd_DDMatrix2Poly error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
  MatrixHandle G(dd_CopyGenerators(P));
  dd_FreePolyhedra(P);
  ExactGenerators out;
  for (long i = 0; i < G->rowsize; ++i) {
    RationalVector x(static_cast<size_t>(n));
    for (long j = 0; j < n; ++j) x[static_cast<size_t>(j)] = mpq_class(G->matrix[i][j + 1]);
    const bool is_vertex = mpq_sgn(G->matrix[i][0]) != 0;
    const bool is_line = set_member(i + 1, G->linset) != 0;
    if (is_vertex) {
      // cddlib normalises vertices to a leading 1; divide anyway to be safe.
      mpq_class lead(G->matrix[i][0]);
      for (auto& v : x) v /= lead;
      out.vertices.push_back(std::move(x));
    } else {
      if (is_line) {
        RationalVector neg(x);
        for (auto& v : neg) v = -v;
        out.rays.push_back(std::move(neg));
      }
      out.rays.push_back(std::move(x));
    }
  }
  // cddlib treats a homogeneous system (every b zero) as a cone and lists only its
  // rays; the origin is then a feasible point, and the cone's only vertex.
  const bool homogeneous = (b_eq.size() == 0 || b_eq.isZero(0.0)) &&
                           (b_in.size() == 0 || b_in.isZero(0.0));
  if (homogeneous && out.vertices.empty()) {
    out.vertices.emplace_back(static_cast<size_t>(n), mpq_class(0));
  }
  return out;
}

}  // namespace internal

PolyhedronGenerators polyhedron_generators(const Eigen::MatrixXd& A_eq,
                                           const Eigen::VectorXd& b_eq,
                                           const Eigen::MatrixXd& A_in,
                                           const Eigen::VectorXd& b_in) {
  const internal::ExactGenerators g = internal::exact_generators(A_eq, b_eq, A_in, b_in);
  const long n = A_eq.rows() > 0 ? A_eq.cols() : A_in.cols();
  PolyhedronGenerators out;
  out.vertices.resize(n, static_cast<long>(g.vertices.size()));
  out.rays.resize(n, static_cast<long>(g.rays.size()));
  for (size_t k = 0; k < g.vertices.size(); ++k) {
    out.vertices.col(static_cast<long>(k)) = internal::to_double(g.vertices[k]);
  }
  for (size_t k = 0; k < g.rays.size(); ++k) {
    out.rays.col(static_cast<long>(k)) = internal::to_double(g.rays[k]);
  }
  return out;
}

const char* to_string(LpStatus s) {
  switch (s) {
    case LpStatus::kOptimal:
      return "optimal";
    case LpStatus::kInfeasible:
      return "infeasible";
    case LpStatus::kUnbounded:
      return "unbounded";
  }
  return "?";
}

LinearProgramResult exact_lp_maximize(const Eigen::VectorXd& c, const Eigen::MatrixXd& A_eq,
                                      const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                                      const Eigen::VectorXd& b_in) {
  const long n = c.size();
  internal::check_sizes(A_eq, b_eq, A_in, b_in, n);
  internal::check_finite(c, "LP objective c");
  const auto cdd = internal::cddlib_session();
  internal::MatrixHandle H = internal::make_h_matrix(A_eq, b_eq, A_in, b_in, n);
  H->objective = dd_LPmax;
  dd_set_d(H->rowvec[0], 0.0);
  for (long j = 0; j < n; ++j) dd_set_d(H->rowvec[j + 1], c(j));
  dd_ErrorType err = dd_NoError;
  dd_LPPtr lp = dd_Matrix2LP(H.get(), &err);
  if (err != dd_NoError || lp == nullptr) {
    if (lp) dd_FreeLPData(lp);
    throw std::runtime_error("cddlib: LP set-up failed (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
  dd_LPSolve(lp, dd_DualSimplex, &err);
  if (err != dd_NoError) {
    dd_FreeLPData(lp);
    throw std::runtime_error("cddlib: LP solve failed (error " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
  LinearProgramResult out;
  switch (lp->LPS) {
    case dd_Optimal: {
      out.status = LpStatus::kOptimal;
      out.value = mpq_get_d(lp->optvalue);
      out.value_sign = mpq_sgn(lp->optvalue);
      out.x.resize(n);
      for (long j = 0; j < n; ++j) out.x(j) = mpq_get_d(lp->sol[j + 1]);
      break;
    }
    case dd_Inconsistent:
    case dd_StrucInconsistent:
      out.status = LpStatus::kInfeasible;
      break;
    case dd_DualInconsistent:
    case dd_StrucDualInconsistent:
    case dd_Unbounded:
      out.status = LpStatus::kUnbounded;
      break;
    default: {
      const int s = static_cast<int>(lp->LPS);
      dd_FreeLPData(lp);
      throw std::runtime_error("cddlib: LP left undecided (status " + std::to_string(s) + ")");
    }
  }
  dd_FreeLPData(lp);
  return out;
}

}  // namespace dexhand
