// cddlib is compiled here in its GMP-rational flavour (libcddgmp): dd_* then works on
// mpq_t. Only this file sees cddlib.
#define GMPRATIONAL 1
#include "dexhand/grasp/exact_lp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

extern "C" {
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>
}

#include "../internal/cddlib_session.hpp"

namespace dexhand {

namespace {

void check_finite(const Eigen::MatrixXd& M, const char* name) {
  if (!M.allFinite()) throw std::invalid_argument(std::string("solve_exact_lp: ") + name + " has a non-finite entry");
}

// Owns a cddlib matrix / LP, so that an exception cannot leak them.
struct CddMatrix {
  dd_MatrixPtr p = nullptr;
  ~CddMatrix() {
    if (p) dd_FreeMatrix(p);
  }
};
struct CddLp {
  dd_LPPtr p = nullptr;
  ~CddLp() {
    if (p) dd_FreeLPData(p);
  }
};

}  // namespace

const char* to_string(ExactLpStatus s) {
  switch (s) {
    case ExactLpStatus::kOptimal: return "optimal";
    case ExactLpStatus::kInfeasible: return "infeasible";
    case ExactLpStatus::kUnbounded: return "unbounded";
  }
  return "?";
}

RationalVector to_rational(const Eigen::Ref<const Eigen::VectorXd>& v) {
  RationalVector r(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) r[static_cast<size_t>(i)] = mpq_class(v[i]);  // exact: a double is dyadic
  return r;
}

ExactLpSolution solve_exact_lp(const ExactLp& lp) {
  const Eigen::Index n = lp.c.size();
  auto bad = [](const std::string& what) { throw std::invalid_argument("solve_exact_lp: " + what); };
  if (n < 1) bad("c is empty (no variables)");
  const Eigen::Index meq = lp.A_eq.rows(), min = lp.A_in.rows();
  if (meq > 0 && lp.A_eq.cols() != n) bad("A_eq has " + std::to_string(lp.A_eq.cols()) + " columns for " + std::to_string(n) + " variables");
  if (min > 0 && lp.A_in.cols() != n) bad("A_in has " + std::to_string(lp.A_in.cols()) + " columns for " + std::to_string(n) + " variables");
  if (lp.b_eq.size() != meq) bad("b_eq has " + std::to_string(lp.b_eq.size()) + " entries for " + std::to_string(meq) + " rows of A_eq");
  if (lp.b_in.size() != min) bad("b_in has " + std::to_string(lp.b_in.size()) + " entries for " + std::to_string(min) + " rows of A_in");
  check_finite(lp.c, "c");
  check_finite(lp.A_eq, "A_eq");
  check_finite(lp.b_eq, "b_eq");
  check_finite(lp.A_in, "A_in");
  check_finite(lp.b_in, "b_in");

  const auto cdd = internal::cddlib_session();

  // cddlib's H-representation: each row [b, -a] means b - a x >= 0; rows in linset
  // are equalities. A row of all zeros is allowed (0 <= b or 0 = b).
  const long rows = static_cast<long>(meq + min);
  const long d = static_cast<long>(n) + 1;
  CddMatrix M;
  M.p = dd_CreateMatrix(rows > 0 ? rows : 1, d);
  if (!M.p) throw std::runtime_error("solve_exact_lp: cddlib could not allocate the matrix");
  M.p->representation = dd_Inequality;
  long r = 0;
  auto put_row = [&](const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::Index i) {
    dd_set_d(M.p->matrix[r][0], b[i]);
    for (Eigen::Index j = 0; j < n; ++j) dd_set_d(M.p->matrix[r][j + 1], -A(i, j));
    ++r;
  };
  for (Eigen::Index i = 0; i < meq; ++i) {
    put_row(lp.A_eq, lp.b_eq, i);
    set_addelem(M.p->linset, r);  // 1-based row index
  }
  for (Eigen::Index i = 0; i < min; ++i) put_row(lp.A_in, lp.b_in, i);
  if (rows == 0) {  // no rows: 0 <= 1
    dd_set_si(M.p->matrix[0][0], 1);
    for (long j = 1; j < d; ++j) dd_set_si(M.p->matrix[0][j], 0);
  }
  M.p->objective = dd_LPmax;
  dd_set_si(M.p->rowvec[0], 0);
  for (Eigen::Index j = 0; j < n; ++j) dd_set_d(M.p->rowvec[j + 1], lp.c[j]);

  dd_ErrorType err = dd_NoError;
  CddLp L;
  L.p = dd_Matrix2LP(M.p, &err);
  if (err != dd_NoError || !L.p) throw std::runtime_error("solve_exact_lp: cddlib could not set up the LP (error " + std::to_string(static_cast<int>(err)) + ")");
  // In its GMP build dd_LPSolve first runs the simplex in floating point for a basis,
  // then checks that basis in exact arithmetic and pivots on exactly from it until it is
  // optimal (or infeasibility is proven): the status and x are exact. The float phase
  // may print "max number ... of pivots performed by the criss-cross method" to stdout
  // when it gives up; the exact phase then does the work (dd_LPSolve0, exact from the
  // start, gives the same answers 1.5x slower on the property test's grasps).
  if (!dd_LPSolve(L.p, dd_DualSimplex, &err) || err != dd_NoError) {
    throw std::runtime_error("solve_exact_lp: cddlib failed (error " + std::to_string(static_cast<int>(err)) + ")");
  }
  ExactLpSolution s;
  s.pivots = L.p->total_pivots;
  switch (L.p->LPS) {
    case dd_Optimal: {
      s.status = ExactLpStatus::kOptimal;
      s.x.resize(static_cast<size_t>(n));
      s.x_rounded.resize(n);
      for (Eigen::Index j = 0; j < n; ++j) {
        mpq_set(s.x[static_cast<size_t>(j)].get_mpq_t(), L.p->sol[j + 1]);
        s.x_rounded[j] = s.x[static_cast<size_t>(j)].get_d();
      }
      mpq_set(s.objective.get_mpq_t(), L.p->optvalue);
      break;
    }
    case dd_Inconsistent:
    case dd_StrucInconsistent:
      s.status = ExactLpStatus::kInfeasible;
      break;
    case dd_DualInconsistent:
    case dd_StrucDualInconsistent:
    case dd_Unbounded:
      s.status = ExactLpStatus::kUnbounded;
      break;
    default:
      throw std::runtime_error("solve_exact_lp: cddlib left the LP undecided (status " +
                               std::to_string(static_cast<int>(L.p->LPS)) + ")");
  }
  return s;
}

}  // namespace dexhand
