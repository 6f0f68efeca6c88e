#pragma once
/// \file
/// Frictional force closure (seed 003 "Force Closure and Grasp Control", after Murray,
/// Li and Sastry 1994): the wrenches G lambda, lambda in the exact (round) friction cones
/// K, are all of R^6. Equivalently: G restricted to the span of K has rank 6 and some
/// internal force (G lambda = 0) lies in the relative interior of every cone.
///
/// Which cones. A hard or soft finger's friction cone |(f_t, f_o)| <= mu f_n is round;
/// a soft finger's torsion bound |m_n| <= mu_torsion f_n is linear. A bound of zero
/// width (mu = 0, or mu_torsion = 0) is not a cone anything could be strictly inside:
/// it fixes that component to 0, and the strictness test ignores it. So a soft finger
/// with mu_torsion = 0 is a hard finger, a hard finger with mu = 0 a frictionless one.
///
/// How it is decided (exact, certified, repeatable). Every double (G, mu, mu_torsion) is
/// taken as the rational it is; the LPs are solved exactly (exact_lp.hpp: cddlib over
/// GMP rationals), and each answer is kept with a certificate that is checked in exact
/// rational arithmetic against the ROUND cones, not the pyramids:
/// - yes: an internal force lambda (G lambda = 0 exactly) with f_n > 0, f_t^2 + f_o^2 <
///   mu^2 f_n^2 and |m_n| < mu_torsion f_n at every contact (zero-width components 0).
///   Found by the LP  max s  s.t. G lambda = 0, sum f_n <= 1, f_n >= s and every face of
///   the INSCRIBED L-sided pyramid (and the torsion bounds) at least s inside;
/// - no: a separating wrench w != 0 with G_i^T w in the dual cone K_i^* of every
///   contact (v_n >= mu |(v_t, v_o)| + mu_torsion |v_m|, checked exactly), so that
///   w . (G lambda) >= 0 for every lambda in the cones: no disturbance -w is resisted.
///   Found by the feasibility LP  G_i^T w = z_i e_n + sum_k y_ik g_ik (+ free
///   components of zero-width bounds), y, z >= 0, sum y + sum z = 1, with g_ik the edges
///   of the dual of the CIRCUMSCRIBED pyramid (its faces widened by 1e-12 so that the
///   rounding of cos and sin cannot make it cut the round cone).
/// The floor. An exact yes needs the inscribed optimum s* > 1e-12: the data are rounded
/// doubles, and a grasp that is degenerate by construction (coplanar contacts whose
/// normals tilt by 1e-4, which cannot resist a moment about the line through two of them)
/// has exact rational margins of 1e-17 that are rounding, not grip. When neither
/// certificate holds and the circumscribed optimum is <= 1e-12 as well, the answer is no
/// (below_floor = true). This floor is the one tolerance of the decision besides the rank's.
///
/// L = 8, 16, ... 1024: at each L the inscribed LP is tried, then the circumscribed one;
/// a round-cone answer lies between the two, so one of them decides unless the grasp
/// is within the band between the 1024-sided pyramids (relative width 1 - cos(pi /
/// 1024) = 4.7e-6 of mu) of the closure boundary: then decided = false.
///
/// The rank test comes first and is the one decision made on floats: rank G (only the
/// columns of components with nonzero width) < 6 by kRankTolerance (SVD, deterministic)
/// means no; the separating wrench is then the left singular vector of the smallest
/// singular value (G^T w = 0 to rounding, not exactly). A grasp built to be degenerate
/// (two antipodal hard fingers) has a G whose rationals are rank 6 only by rounding.

#include <Eigen/Core>

#include "dexhand/grasp/grasp.hpp"

namespace dexhand {

struct ForceClosureResult {
  bool force_closure = false;
  /// false only if the 1024-sided pyramids could not decide (see the file comment);
  /// force_closure is then false and is_force_closure() throws.
  bool decided = true;
  /// no, because even the circumscribed pyramids allow no internal force with margin
  /// above 1e-12 (N per N of total normal force), though no exact separating wrench was
  /// found: the grasp is degenerate to rounding (see the file comment).
  bool below_floor = false;
  int rank = 0;          ///< numerical rank of G over the components with nonzero width
  int cone_sides = 0;    ///< L of the pyramids whose LP decided (0: decided by rank)
  /// Exact-cone margin (cone_margin(), N) of internal_force, which is normalised to
  /// total normal force <= 1: > 0 if force closure, 0 otherwise.
  double margin = 0.0;
  /// yes: the certificate lambda (dim m, rounded to double from the exact rationals
  /// that were checked); empty otherwise.
  Eigen::VectorXd internal_force;
  /// no: the separating wrench w (6, [f; m] in palm axes about the object origin,
  /// normalised to |w|_inf = 1; rounded from the exact rationals checked, except when
  /// decided by rank); zero if force closure.
  Eigen::Matrix<double, 6, 1> separating_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  int lp_solves = 0;     ///< exact LPs solved
};

/// \brief Decide force closure of \p grasp exactly (see the file comment).
/// Same input, same output: no tolerance but the rank's and the floor's, no wall-clock, no
/// iteration limit.
/// Not real-time safe (allocates; exact LPs take 1-50 ms).
ForceClosureResult force_closure(const Grasp& grasp);

/// force_closure(grasp).force_closure.
/// \throws std::domain_error if undecided (decided == false), naming the band.
bool is_force_closure(const Grasp& grasp);

}  // namespace dexhand
