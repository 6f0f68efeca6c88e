#pragma once
/// \file
/// Contact wrenches from fingertip stiffness (seed 000 ch. 5): each fingertip is a set
/// of translational and rotational springs at its contact point (eq. 5.1), the object's
/// stiffness is their sum (eq. 5.2-5.3), the external wrench displaces the object by a
/// small twist (eq. 5.4-5.6), and each contact carries its springs' share plus the grasp
/// force (eq. 5.7-5.9).

#include <vector>

#include <Eigen/Core>

#include "dexhand/spatial/spatial_transform.hpp"
#include "dexhand/spatial/twist.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// \brief Seed 000 eq. 5.1: the diagonal stiffness of a fingertip in its contact frame,
/// in the library's [v; w] -> [f; m] order: k(0..2) translational along x, y, z (N/m),
/// k(3..5) rotational about x, y, z (N m/rad). A soft finger has k(3) = k(4) = 0.
using FingertipStiffness = Eigen::Matrix<double, 6, 1>;

/// \brief Seed 000 eq. 5.2: a fingertip's stiffness in the reference frame,
/// k_i = X_i diag(kc) X_i^T with X_i the wrench transform of the contact frame
/// (whose transpose is the inverse twist transform, so the power is kept).
Matrix6d reference_stiffness(const SpatialTransform& frame, const FingertipStiffness& k);

/// Result of eq. 5.4-5.9.
struct ContactWrenches {
  /// The object's small displacement t = K^-1 w_e (eq. 5.6; m and rad, reference frame).
  Twist displacement = Twist::Zero();
  /// Per contact, in its contact frame: the wrench the finger exerts on the object,
  /// w_gi - kc_i X_i^-1 t (eq. 5.9 with the spring's reaction taken on the object, so
  /// that the contact wrenches and w_e sum to zero).
  std::vector<Wrench> contact_wrenches;
  /// The object stiffness K (eq. 5.3, reference frame).
  Matrix6d stiffness = Matrix6d::Zero();
};

/// \brief Seed 000 eq. 5.1-5.9.
/// \param[in] frames           contact frames in the reference frame (z outward normal)
/// \param[in] stiffness        per contact, eq. 5.1 diagonals
/// \param[in] external_wrench  w_e on the object (reference frame, [f; m])
/// \param[in] grasp_wrenches   per contact, the grasp force's wrench in its contact frame
///                             (eq. 4.13-4.14, 4.26); empty for none
/// \throws std::invalid_argument on mismatched sizes, a non-finite or negative stiffness,
///         or a singular K (the springs leave a freedom of the object unresisted).
ContactWrenches contact_wrenches(const std::vector<SpatialTransform>& frames,
                                 const std::vector<FingertipStiffness>& stiffness,
                                 const Wrench& external_wrench,
                                 const std::vector<Wrench>& grasp_wrenches = {});

}  // namespace dexhand::slip
