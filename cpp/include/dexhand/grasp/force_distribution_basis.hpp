#pragma once
/// \file
/// The parts of Q that ForceDistribution uses, from a Householder QR of G^T (seed 003
/// eq. 4): Q's last k columns (the orthonormal null-space basis N of G) and Q x for the
/// particular solution, applied reflector by reflector, without forming the m x m Q
/// (Eigen's householderQ().evalTo forms all of it: about twice the work at m = 12, k = 6).

#include <Eigen/Core>

namespace dexhand {

/// \brief Columns [first, m) of Q = H_0 H_1 ... H_{p-1} into \p out (m x (m - first)).
/// \param[in] qr    the QR's packed matrix (m x n): reflector i's essential part below the
///                  diagonal of column i (Eigen's matrixQR())
/// \param[in] tau   the reflectors' coefficients (dim p = min(m, n); Eigen's hCoeffs())
/// Equal to householderQ().evalTo()'s columns to rounding (test_force_distribution_basis.cpp).
/// @note Real-time safe: no allocation, no locks, no I/O.
void householder_q_columns(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau, int first,
                           Eigen::MatrixXd& out) noexcept;

/// \brief x <- Q x in place (dim m), Q as in householder_q_columns().
/// @note Real-time safe: no allocation, no locks, no I/O.
void householder_q_apply(const Eigen::MatrixXd& qr, const Eigen::VectorXd& tau,
                         Eigen::Ref<Eigen::VectorXd> x) noexcept;

}  // namespace dexhand
