#pragma once
/// \file
/// Inverses of the small symmetric positive-definite matrices of the per-tick laws (a
/// finger's 4 x 4 joint-space mass block, the 3 x 3 operational-space matrices J M^-1 J^T),
/// by an unrolled Cholesky factorisation L L^T: a fixed-size closed form instead of
/// Eigen's pivoted LDL^T, which costs about five times as many instructions at these sizes.

#include <Eigen/Core>

namespace dexhand {

/// \brief A^-1 for a symmetric positive-definite \p A (3 x 3 or 4 x 4; the lower triangle
/// is read), from A = L L^T: A^-1 = L^-T L^-1 (symmetric to the last bit).
/// Equal to Eigen's A.ldlt().solve(I) to rounding (tests/cpp/control/test_spd_inverse.cpp:
/// 1e-12 of the largest entry on the hand's mass blocks). If a pivot is not > 0 (A not
/// positive definite to working precision) or not finite, returns A.ldlt().solve(I) itself.
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix3d spd_inverse(const Eigen::Matrix3d& A) noexcept;
Eigen::Matrix4d spd_inverse(const Eigen::Matrix4d& A) noexcept;

/// Whether the symmetric \p A (lower triangle read) is positive definite to working
/// precision: every pivot of its Cholesky factorisation > 0 (and finite).
/// @note Real-time safe: no allocation, no locks, no I/O.
bool spd_positive_definite(const Eigen::Matrix3d& A) noexcept;

}  // namespace dexhand
