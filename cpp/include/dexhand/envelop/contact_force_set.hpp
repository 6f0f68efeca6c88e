#pragma once
/// \file
/// Seed 001 sec. 3.2, eq. 5-9: the set of contact forces of one T-finger that balance
/// given joint torques under the polyhedral friction cones,
///   { f = V lambda : J^T V lambda = tau, lambda >= 0 },
/// as its vertices (from the basic feasible solutions y_1..y_r) and extreme rays (the
/// basic feasible directions y_r+1..y_h; present when the set is unbounded). The paper
/// enumerates them by breadth-first search; here cddlib's exact double description
/// method does (exact_polyhedron.hpp).

#include <Eigen/Core>

#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {

struct ContactForceSet {
  Eigen::MatrixXd span;             ///< V (3m x Lm, palm frame, unit columns), eq. 5
  Eigen::MatrixXd lambda_vertices;  ///< Lm x r: the basic feasible solutions y_k (N)
  Eigen::MatrixXd lambda_rays;      ///< Lm x (h - r): the basic feasible directions
  Eigen::MatrixXd force_vertices;   ///< 3m x r: V y_k, candidate vertices of eq. 9 (N)
  Eigen::MatrixXd force_rays;       ///< 3m x (h - r): V y_k, its directions
  /// No contact force balances tau inside the cones (tau is not realisable statically).
  bool empty() const { return lambda_vertices.cols() == 0; }
  bool bounded() const { return lambda_rays.cols() == 0; }
};

/// \brief The contact force set of eq. 7-9 for one finger.
/// \param[in] finger contacts and Jacobian (3m x s)
/// \param[in] tau    joint torques (dim s, N m)
/// \param[in] sides  L, faces of each polyhedral cone (>= 3)
/// \param[in] kind   inscribed or circumscribed cones (fig. 2)
/// \throws std::invalid_argument on an empty contact set, size mismatch, non-finite
///         torques, or a bad cone (see polyhedral_cone_span()).
ContactForceSet contact_force_set(const FingerContacts& finger, const Eigen::VectorXd& tau,
                                  int sides, PyramidKind kind);

}  // namespace dexhand
