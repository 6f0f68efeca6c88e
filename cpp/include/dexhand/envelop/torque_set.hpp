#pragma once
/// \file
/// Seed 001 sec. 3.4, eq. 14-18 (Theorem 1): the torque set T_c of the T-fingers for a
/// desired region given by supporting hyperplanes. With c_i (i <= p_f) the inward unit
/// normals of the desired T-total force region F^(d) and c_j (p_f < j <= p_f + p_m)
/// those of the desired moment region M^(d),
///   T_ci = { tau : c_i^T G_F V Y >= 0, tau_min <= tau <= tau_max }      (eq. 16)
///   T_cj = { tau : c_j^T G_M V Y >= 0, tau_min <= tau <= tau_max }      (eq. 17)
/// over every generator y_k of the contact force set (vertices and rays), and
///   T_c = T_c1 n .. n T_c(pf+pm) != {}                                  (eq. 18)
/// is sufficient for the T-total F/M set to lie in the desired region (with
/// circumscribed cones, the set under the exact cones lies inside the one computed).
/// A torque whose contact force set is empty (no static balance at all) is not in T_c.
/// Decided exactly (the generators are exact rationals; see exact_polyhedron.hpp).

#include <vector>

#include <Eigen/Core>

#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {

/// Desired region of the T-total force and moment: {f : c_i^T f >= 0}, {m : c_j^T m >= 0}.
struct DesiredRegion {
  Eigen::Matrix3Xd force_normals;   ///< 3 x p_f, inward normals c_i (palm frame)
  Eigen::Matrix3Xd moment_normals;  ///< 3 x p_m, inward normals c_j (palm frame)
  int size() const { return static_cast<int>(force_normals.cols() + moment_normals.cols()); }
};

struct TorqueSetMembership {
  bool in_set = false;         ///< tau in T_c (eq. 18)
  bool within_limits = false;  ///< tau_min <= tau <= tau_max
  bool realizable = false;     ///< every finger's contact force set is non-empty
  /// Per hyperplane (forces first, then moments): the inequality of eq. 14/15 holds on
  /// every generator (limits not included).
  std::vector<bool> hyperplane_holds;
  /// Per hyperplane: min over the T-total set of c^T f (N) or c^T m (N m), -inf when a
  /// ray leaves the half space; NaN when not realizable.
  Eigen::VectorXd margins;
  /// For the first failing hyperplane: per finger the lambda (dim L m_i) of a contact
  /// force set point that violates it (a vertex, plus a ray when the set is unbounded
  /// that way), a certificate that can be checked independently; empty if none fails.
  std::vector<Eigen::VectorXd> witness_lambda;
  int witness_hyperplane = -1;
};

/// \brief Whether the T-finger torques \p taus lie in Theorem 1's T_c.
/// \param[in] fingers the T-fingers; \param[in] taus their torques (N m)
/// \param[in] center  object centre of gravity (m, palm frame; moments are about it)
/// \param[in] region  desired region (at least one hyperplane, unit normals)
/// \param[in] tau_min, tau_max  limits per finger (same dims as taus, N m); empty
///            vectors = no limits
/// \param[in] sides, kind the cones (use kCircumscribed for the sufficiency of Thm 1)
/// \throws std::invalid_argument on an empty contact set, no hyperplane, a zero or
///         non-finite normal, mismatched sizes.
TorqueSetMembership torque_set_membership(const std::vector<FingerContacts>& fingers,
                                          const std::vector<Eigen::VectorXd>& taus,
                                          const Eigen::Vector3d& center,
                                          const DesiredRegion& region,
                                          const std::vector<Eigen::VectorXd>& tau_min,
                                          const std::vector<Eigen::VectorXd>& tau_max,
                                          int sides, PyramidKind kind);

}  // namespace dexhand
