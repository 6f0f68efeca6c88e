#pragma once
/// \file
/// Friction cones of a contact (seed 003 eq. 3), exact and linearised as L-sided
/// pyramids (seed 001: inner and outer polyhedral cones), with the torsional limit of
/// soft fingers. All in contact-frame components lambda_i = [f_n, f_t, f_o (, m_n)].
///
/// Pyramid geometry (L sides): the inscribed pyramid has its edges on the exact cone at
/// the angles phi_j = 2 pi j / L in the (t, o) plane, and its faces have outward normals
/// at theta_k = 2 pi (k + 1/2) / L; a face is cos(theta_k) f_t + sin(theta_k) f_o <=
/// mu cos(pi / L) f_n. The circumscribed pyramid has the same face directions, tangent
/// to the cone: ... <= mu f_n (its edges are at phi_j with slope mu / cos(pi / L)).

#include <Eigen/Core>

#include "dexhand/grasp/contact.hpp"

namespace dexhand {

/// Inner (inscribed: inside the exact cone, conservative) or outer (circumscribed).
enum class PyramidKind { kInscribed, kCircumscribed };

/// \brief Distance (N) of the contact force in \p lambda_i (dim contact.size()) to the
/// wall of the exact friction cone: (mu f_n - |f_t, f_o|) / sqrt(1 + mu^2); positive
/// inside, negative outside. Frictionless: f_n. Soft fingers: the smaller of that and
/// (mu_torsion f_n - |m_n|) / sqrt(1 + mu_torsion^2).
/// A bound of zero width (mu = 0, or mu_torsion = 0 on a soft finger) is not a wall: it
/// pins its components to 0 and is left out, so a soft finger with mu_torsion = 0 has the
/// margin of a hard finger, a hard finger with mu = 0 that of a frictionless contact
/// (f_n). How far the pinned components are from 0 is zero_width_deviation().
/// @note Real-time safe: no allocation, no locks, no I/O.
double cone_margin(const Contact& contact, const Eigen::Ref<const Eigen::VectorXd>& lambda_i);

/// \brief The largest |component| (N, or N m for m_n) of \p lambda_i that a zero-width
/// bound pins to 0 (f_t, f_o when mu = 0; m_n of a soft finger with mu_torsion = 0); 0 if
/// none is pinned.
/// @note Real-time safe: no allocation, no locks, no I/O.
double zero_width_deviation(const Contact& contact, const Eigen::Ref<const Eigen::VectorXd>& lambda_i);

/// \brief Whether \p lambda_i is in the exact cone up to \p tol (N): cone_margin >= -tol
/// and zero_width_deviation <= tol.
/// @note Real-time safe: no allocation, no locks, no I/O.
bool in_friction_cone(const Contact& contact, const Eigen::Ref<const Eigen::VectorXd>& lambda_i,
                      double tol = 0.0);

/// Rows of the linearised cone: L face rows for a friction contact (0 if frictionless),
/// plus 2 torsion rows (+-m_n <= mu_torsion f_n) for a soft finger. f_n >= 0 is not a
/// row: the faces imply it when mu > 0, and callers bound f_n themselves.
int num_pyramid_rows(ContactModel model, int sides);

/// \brief The face rows A (num_pyramid_rows x contact.size()) with A lambda_i <= 0 the
/// pyramid, each row of unit norm so that -A lambda_i is the distance to each face (N).
/// @note Real-time safe: no allocation, no locks, no I/O (writes into \p rows, which must
/// have the right size).
void pyramid_rows(const Contact& contact, int sides, PyramidKind kind,
                  Eigen::Ref<Eigen::MatrixXd> rows);

/// Number of edge generators with unit normal force: L (hard), 2 L (soft), 1 (frictionless).
int num_pyramid_generators(ContactModel model, int sides);

/// \brief The pyramid's edges (contact.size() x num_pyramid_generators), each with f_n = 1:
/// [1, m cos phi_j, m sin phi_j] with m = mu (inscribed) or mu / cos(pi / L)
/// (circumscribed); soft fingers: both [.., +mu_torsion] and [.., -mu_torsion].
Eigen::MatrixXd pyramid_generators(const Contact& contact, int sides, PyramidKind kind);

}  // namespace dexhand
