#pragma once
/// \file
/// The 6 x 6 transform of twists and wrenches between frames (seed 000 eq. 2.13-2.20).
///
/// A frame B is given in a frame A by its rotation R (columns l, m, n: the unit x', y',
/// z' axes of B written in A) and the position x of its origin in A. The thesis's
/// matrix T (eq. 2.14) acts on screw coordinates, [direction part; moment part]:
///
///     T = [ R       0 ]        T^-1 = [ R^T          0   ]     (eq. 2.16)
///         [ [x]R    R ]               [ -R^T [x]     R^T ]
///
/// with [x] the cross-product matrix. A wrench [f; m] is already in that order, so its
/// matrix is T itself (eq. 2.19-2.20). A twist is [w; v] in the thesis and [v; w] here,
/// so its matrix is T with the blocks swapped: [R [x]R; 0 R] (eq. 2.17-2.18, converted).

#include <Eigen/Core>

#include "dexhand/spatial/twist.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// \brief The cross-product matrix [x] (3 x 3), [x] y = x cross y.
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix3d skew(const Eigen::Vector3d& x) noexcept;

/// \brief Seed 000 eq. 2.14: T for frame B (rotation \p R, origin \p x, in A), acting on
/// screw coordinates ([w; v] twists, [f; m] wrenches) written in B, giving them in A.
/// @note Real-time safe: no allocation, no locks, no I/O.
Matrix6d screw_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& x);

/// \brief Seed 000 eq. 2.16: T^-1 in closed form, screw coordinates in A -> in B.
/// @note Real-time safe: no allocation, no locks, no I/O.
Matrix6d screw_transform_inverse(const Eigen::Matrix3d& R, const Eigen::Vector3d& x);

/// A rigid transform between frames acting on twists and wrenches: frame B (the
/// "child") written in frame A (the "parent").
class SpatialTransform {
 public:
  /// Identity.
  SpatialTransform();
  /// \param[in] R rotation of B in A (3 x 3, orthonormal; not checked here)
  /// \param[in] x origin of B in A (m)
  SpatialTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& x);
  /// From a 4 x 4 homogeneous pose of B in A.
  static SpatialTransform from_pose(const Eigen::Matrix4d& pose);

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return x_; }
  Eigen::Matrix4d pose() const;

  /// The transform of A in B.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  SpatialTransform inverse() const;
  /// Composition: (*this) * other = the transform of other's child in this parent.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  SpatialTransform operator*(const SpatialTransform& other) const;

  /// 6 x 6 matrix taking a twist [v; w] in B to A (seed 000 eq. 2.17, reordered).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Matrix6d twist_matrix() const;
  /// 6 x 6 matrix taking a wrench [f; m] in B to A (seed 000 eq. 2.19: T).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Matrix6d wrench_matrix() const;
  /// Twist in B -> twist in A: v_A = R v + x cross R w, w_A = R w.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Twist apply_to_twist(const Twist& t) const;
  /// Wrench in B -> wrench in A: f_A = R f, m_A = R m + x cross R f.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Wrench apply_to_wrench(const Wrench& w) const;
  /// Twist in A -> twist in B (eq. 2.18).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Twist inverse_apply_to_twist(const Twist& t) const;
  /// Wrench in A -> wrench in B (eq. 2.20).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Wrench inverse_apply_to_wrench(const Wrench& w) const;

 private:
  Eigen::Matrix3d R_;
  Eigen::Vector3d x_;
};

}  // namespace dexhand
