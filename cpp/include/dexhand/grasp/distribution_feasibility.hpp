#pragma once
/// \file
/// Whether the force distribution's problem has a solution, decided exactly (offline):
/// are there contact forces lambda (dim m, contact frames, N and N m) with
///
///     G lambda + w_ext = 0,   A_i lambda_i <= 0 (the L-sided pyramid of each contact,
///     pyramid_rows(): inscribed or circumscribed faces, and the torsion bounds),
///     f_min <= f_n,i <= f_max   (no upper row if f_max = inf)
///
/// - the problem of ForceDistribution (force_distribution.hpp) with cone_margin = 0, for
/// the same cone_sides and kind. Every double is taken as the rational it is and the LP
/// is solved exactly (exact_lp.hpp, cddlib over GMP rationals). Each answer comes with a
/// certificate checked here in exact rational arithmetic:
/// - feasible: the forces lambda, meeting every row above exactly;
/// - infeasible: a Farkas vector (u, v), u in R^6 free on the balance rows, v >= 0 on the
///   inequality rows A lambda <= b (order below), with G^T u + A^T v = 0 exactly and
///   -w_ext . u + b . v = -1 < 0: then no lambda exists (u . (G lambda + w) = 0 and
///   v . (A lambda - b) <= 0 would sum to 1 <= 0).
/// The one decision on floats is the rank's, as in force_closure.hpp and ForceDistribution:
/// a rounded G that is rank deficient (two antipodal fingers) is rank 6 in rationals, and
/// exact balance would fix the squeeze at a value set by rounding. So if rank G < 6
/// (kRankTolerance, SVD, deterministic) the balance rows are the r rows U_r^T G of its
/// SVD (u = U_r u_r); a w_ext with a part U_0^T w outside range(G) above 1e-6 (1 + |w|_inf)
/// (ForceDistribution's default balance tolerance) is unbalanceable: infeasible, with
/// u in the left null space (G^T u = 0 to rounding, not exactly), w . u = 1, v = 0.
/// So tests and tools can tell an OSQP "infeasible" or "time_limit" from a problem that
/// truly has no solution. No tolerance, no iteration or time limit: same input, same answer.
///
/// Inequality rows (the order of dual_rows): per contact i in order, its
/// num_pyramid_rows(model, L) pyramid rows (pyramid_rows(), unit norm), then -f_n <=
/// -f_min, then f_n <= f_max if f_max is finite.
///
/// Not real-time safe (allocates; GMP; a few ms per problem).

#include <Eigen/Core>

#include "dexhand/grasp/friction_cone.hpp"
#include "dexhand/grasp/grasp.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand {

struct DistributionFeasibility {
  bool feasible = false;
  int cone_sides = 0;
  PyramidKind kind = PyramidKind::kInscribed;
  /// feasible: the certificate forces (dim m, rounded to double from the exact rationals
  /// checked); empty otherwise.
  Eigen::VectorXd forces;
  /// infeasible: u (6), the Farkas multipliers of the balance rows (rounded from the exact
  /// certificate); zero if feasible.
  Eigen::Matrix<double, 6, 1> dual_balance = Eigen::Matrix<double, 6, 1>::Zero();
  /// infeasible: v >= 0, one per inequality row (order: file comment; rounded); empty if feasible.
  Eigen::VectorXd dual_rows;
  int rank = 0;                ///< numerical rank of G (kRankTolerance)
  bool unbalanceable = false;  ///< infeasible because w_ext leaves range(G) (the float decision)
  long pivots = 0;             ///< simplex pivots of the exact LPs
};

/// \brief Decide exactly whether forces in the pyramids balance \p w_ext (see the file comment).
/// \throws std::invalid_argument on bad input (non-finite w_ext, f_min < 0, f_min > f_max,
///         f_max not > 0 or NaN, cone_sides < 3), naming it; std::runtime_error if the LP
///         gives neither certificate (never read as an answer).
DistributionFeasibility distribution_feasibility(const Grasp& grasp, const Wrench& w_ext, double f_min, double f_max,
                                                 int cone_sides = 8, PyramidKind kind = PyramidKind::kInscribed);

}  // namespace dexhand
