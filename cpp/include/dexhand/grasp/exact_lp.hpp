#pragma once
/// \file
/// Exact linear programs for offline decisions (force closure, feasibility questions,
/// later the torque sets and the multi-object conditions): every number given as a
/// double is taken as the rational it is, and the LP is solved in rational arithmetic
/// (cddlib 0.94's dual simplex over GMP rationals, Debian libcdd-dev). The status is a
/// fact about the data, not a tolerance: no iteration or time limit exists that could
/// be read as an answer, and the solution and the objective are exact rationals that a
/// caller can check exactly (see force_closure.cpp).
///
///     maximise  c^T x   subject to  A_eq x = b_eq,  A_in x <= b_in     (x free, dim n)
///
/// Not real-time safe (allocates; GMP). Thread-safe (calls are serialised: cddlib keeps
/// global constants).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <gmpxx.h>

namespace dexhand {

/// An exact rational vector (GMP).
using RationalVector = std::vector<mpq_class>;

/// The data of an LP; empty A_eq or A_in means no rows of that kind. Columns of A_eq and
/// A_in (when not empty) and the size of c must agree (n).
struct ExactLp {
  Eigen::VectorXd c;
  Eigen::MatrixXd A_eq;
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd A_in;
  Eigen::VectorXd b_in;
};

enum class ExactLpStatus {
  kOptimal,     ///< an optimal x (exact) and its objective (exact)
  kInfeasible,  ///< no x meets the rows
  kUnbounded,   ///< feasible, objective unbounded above
};

/// "optimal", "infeasible", "unbounded".
const char* to_string(ExactLpStatus s);

struct ExactLpSolution {
  ExactLpStatus status = ExactLpStatus::kInfeasible;
  RationalVector x;             ///< exact optimum (dim n) if kOptimal, else empty
  mpq_class objective = 0;      ///< exact c^T x if kOptimal
  Eigen::VectorXd x_rounded;    ///< x rounded to doubles (dim n; empty unless kOptimal)
  long pivots = 0;              ///< simplex pivots (all phases)
};

/// \brief Solve \p lp exactly (see the file comment).
/// \throws std::invalid_argument on mismatched sizes or non-finite data (naming which);
///         std::runtime_error if cddlib reports an internal error (never read as a status).
ExactLpSolution solve_exact_lp(const ExactLp& lp);

/// The exact rational of each entry of \p v (doubles are dyadic rationals).
RationalVector to_rational(const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace dexhand
