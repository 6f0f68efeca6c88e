#pragma once
/// \file
/// Seed 001 sec. 3.3, eq. 10-13: the T-total force and moment sets. The total force
/// f_T = G_F f and moment m_T = G_M f (about the object's centre of gravity) of the
/// contact forces of all T-fingers, f ranging over each finger's contact force set,
/// form the convex polyhedral set {sum_k [G_F; G_M] V y_k mu_k : mu_1 + .. + mu_r = 1,
/// mu >= 0}. The fingers' lambdas are independent (V and J are block diagonal), so the
/// set is the Minkowski sum of the fingers' sets: its vertices are among the sums of
/// one vertex per finger, its rays are the fingers' rays.

#include <vector>

#include <Eigen/Core>

#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {

struct TotalForceSet {
  /// 6 x k: candidate vertices [f_T; m_T] (N; N m about the centre), palm frame; exact
  /// duplicates removed, interior candidates may remain (they do not change the hull).
  Eigen::MatrixXd vertices;
  /// 6 x l: extreme directions [f; m] (unbounded set) from the fingers' rays.
  Eigen::MatrixXd rays;
  /// Some T-finger's contact force set is empty: no total force at all.
  bool empty() const { return vertices.cols() == 0; }
  bool bounded() const { return rays.cols() == 0; }
};

/// \brief The 6 x 3m map [G_F; G_M] of eq. 10-11 for one finger: G_F = [I .. I],
/// G_M = [(r_1 x) .. (r_m x)] with r_j = contact point - \p center.
Eigen::MatrixXd total_wrench_map(const FingerContacts& finger, const Eigen::Vector3d& center);

/// \brief The T-total force/moment set (eq. 12-13) of the T-fingers at torques \p taus.
/// \param[in] fingers the T-fingers (at least one)
/// \param[in] taus    joint torques per finger (dims s_i, N m)
/// \param[in] center  the object's centre of gravity (m, palm frame)
/// \param[in] sides, kind  the polyhedral cones
/// \throws std::invalid_argument on no finger, mismatched torques, an empty contact set,
///         or more than 10^6 vertex combinations.
TotalForceSet total_force_set(const std::vector<FingerContacts>& fingers,
                              const std::vector<Eigen::VectorXd>& taus,
                              const Eigen::Vector3d& center, int sides, PyramidKind kind);

}  // namespace dexhand
