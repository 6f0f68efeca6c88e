#pragma once
/// \file
/// Seed 002 sec. 5, eq. 16-19 and Condition 3 (generation of arbitrary acceleration),
/// decided by exact linear programs (cddlib, GMP rationals: see
/// envelop/exact_polyhedron.hpp).
///
/// Every contact force is in a polyhedral cone, f_C = V lambda (eq. 16): planar
/// contacts have the two edges n cos(phi) +- t sin(phi) of their friction cone (phi =
/// atan mu); spatial contacts the 2L edges [f; n_n] of an L-sided pyramid (inscribed, so
/// that Condition 3 stays sufficient) with the spin limit |n_n| <= mu_torsion f_n; with
/// mu_torsion = 0 the L edges of the force pyramid with n_n = 0 (the limit of that bound;
/// the seed does not say how n_n is bounded).
/// V is split as [V_1 V_2] with A V_1 square and invertible (possible when Condition 2
/// holds): V_1 takes object-object contact edges (chosen greedily, in order), so that
/// lambda_1 are the multipliers eq. 18 determines from lambda_2 and may not be
/// constrained, and lambda_2 >= 0.
///
/// At rest (h_B = 0, b = 0; the paper's change of coordinates from zeta to its
/// modification removes these terms), eq. 17 with p_B'' = B zeta'' reads
///   M_B B e = D_B^T V lambda,  lambda_2 >= 0       (this implies A V lambda = 0 = b)
/// for an acceleration direction e (dim I_M; B from object_motion_basis()). Condition 3
/// holds when this is feasible for all 2 I_M directions +-e_k of an orthonormal basis
/// (the proof's basis: the columns of I, in B's coordinates) and, for at least one k,
/// solutions for +e_k and -e_k exist with lambda_1(+k) + lambda_1(-k) > 0 (every entry):
/// decided by one LP per k, maximize s subject to both systems and
/// lambda_1(+k) + lambda_1(-k) >= s 1, s <= 1, and s* > 0 (exact sign).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/multi_object/grasp_conditions.hpp"
#include "dexhand/multi_object/multi_object_grasp.hpp"

namespace dexhand {

struct Condition3Result {
  bool evaluated = false;  ///< false when Condition 2 fails (A V_1 cannot be invertible)
  bool holds = false;
  std::string reason;      ///< why it fails or was not evaluated (empty if it holds)
  /// Per k (I_M entries): whether +e_k and -e_k are both feasible.
  std::vector<bool> direction_feasible;
  /// Per k: the optimum s* (capped at 1) of the pair LP; NaN where infeasible.
  Eigen::VectorXd pair_margin;
  /// Columns of V that form V_1 (indices into the stacked edges: finger contacts
  /// first, then object-object contacts).
  std::vector<int> v1_columns;
};

/// \brief The cone edge matrix V ((cn + cr) x K) of eq. 16, block diagonal per contact
/// (finger contacts first), with \p sides edges (spatial: 2 sides) per contact.
Eigen::MatrixXd contact_cone_edges(const MultiObjectGrasp& g, int sides = 4);

/// \brief Condition 3 (see the file comment).
/// \param[in] sides pyramid sides of spatial contacts (>= 3; ignored if planar)
Condition3Result condition_3(const MultiObjectGrasp& g, int sides = 4,
                             double tol = kMultiObjectRankTolerance);

}  // namespace dexhand
