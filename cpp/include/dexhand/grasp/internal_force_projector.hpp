#pragma once
/// \file
/// The palm-frame grasp matrix of point contacts with fixed size (one column block per
/// finger), and the projector onto its internal forces, for the control loop.
///
/// Seed 003 eq. 4: contact forces f (palm axes, 3 per finger, applied by the hand to the
/// object) split into a part that moves the object and an internal part in N(G) that
/// squeezes it. Unlike Grasp (contact-frame components, sized at run time) and
/// internal_force_basis() (an SVD that allocates), these are fixed-size and real-time safe.

#include <array>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

/// Contact forces of all fingers, palm frame, [f_0; f_1; f_2; f_3] (dim 12, N).
using FingerForces = Eigen::Matrix<double, 3 * kNumFingers, 1>;
/// Palm-frame grasp matrix G (6 x 12): [f; m] about the object origin from FingerForces.
using PalmGraspMatrix = Eigen::Matrix<double, 6, 3 * kNumFingers>;

/// \brief G (6 x 12) of hard-finger point contacts at \p points (palm frame, m) on the
/// fingers of bit mask \p mask: block f = [I; [c_f - p]x], zero for fingers not in the mask.
/// \param[in] origin p, the object origin (palm frame, m) that moments are taken about
/// @note Real-time safe: no allocation, no locks, no I/O.
PalmGraspMatrix palm_grasp_matrix(const std::array<Eigen::Vector3d, kNumFingers>& points,
                                  unsigned mask, const Eigen::Vector3d& origin) noexcept;

/// P_N x = x - G^T (G G^T)^+ G x: the internal part of x (G P_N x = 0), with (G G^T)^+
/// from the eigen-decomposition of G G^T (eigenvalues below 1e-9 max(1, lambda_max) are
/// taken as zero, so a rank-deficient grasp such as a two-finger pinch works too).
class InternalForceProjector {
 public:
  /// @note Real-time safe: no allocation, no locks, no I/O.
  explicit InternalForceProjector(const PalmGraspMatrix& G) noexcept;
  /// \brief P_N x (dim 12, same units as x).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  FingerForces operator()(const FingerForces& x) const noexcept {
    return x - G_.transpose() * (GGt_pinv_ * (G_ * x));
  }
  const PalmGraspMatrix& grasp_matrix() const noexcept { return G_; }

 private:
  PalmGraspMatrix G_;
  Eigen::Matrix<double, 6, 6> GGt_pinv_;
};

}  // namespace dexhand
