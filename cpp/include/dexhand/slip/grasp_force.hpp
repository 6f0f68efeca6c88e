#pragma once
/// \file
/// Grasp force parameterisation (seed 000 ch. 4): the internal ("squeezing") forces of
/// a grasp by point forces alone (zero contact moments, sec. 4.2), which sum to a zero
/// wrench (eq. 4.4). Two contacts: a magnitude (eq. 4.6-4.14). Three contacts: a grasp
/// force focus in the grasp plane and a magnitude (eq. 4.17-4.26), with the collinear
/// contacts of eq. 4.24 and the focus at infinity (parallel forces). Points, normals
/// and forces are in one reference frame; normals are the object's outward normals, so
/// a pressing force has f . n < 0.

#include <vector>

#include <Eigen/Core>

#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// Contact forces of a grasp force parameterisation.
struct GraspForce {
  /// N x 3: the force on the object at each contact (N, reference frame).
  Eigen::Matrix<double, Eigen::Dynamic, 3> forces;
  /// Signed magnitudes m_i along the pressing-oriented wrench axes (N); they sum to the
  /// grasp force magnitude m_g (eq. 4.9, 4.18). m_i < 0 means the contact would pull.
  Eigen::VectorXd magnitudes;
  /// The wrenches [f; p x f] in the reference frame (eq. 4.12, 4.25).
  std::vector<Wrench> wrenches;
  /// The same wrenches in each contact frame of contact_frame(point, normal)
  /// (eq. 4.13-4.14, 4.26).
  std::vector<Wrench> contact_wrenches;
  /// True if every contact presses or carries nothing (f_i . n_i <= 0).
  bool all_pressing = true;
};

/// \brief Seed 000 eq. 4.6-4.14: two contacts squeezed with magnitude \p magnitude
/// (m_g = m_1 + m_2, m_1 = m_2 = m_g / 2, eq. 4.11) along the line through the contact
/// points (eq. 4.7), oriented into the object by contact 1's normal (the axis whose dot
/// product with the outward normal is negative).
/// \throws std::invalid_argument if the points coincide, an input is not finite, or
/// contact 1's normal is perpendicular to the line (no squeeze along it).
GraspForce grasp_force_two(const Eigen::Matrix<double, 2, 3>& points,
                           const Eigen::Matrix<double, 2, 3>& normals, double magnitude);

/// \brief Seed 000 eq. 4.17-4.26: three contacts whose force axes meet at the grasp force
/// focus \p focus (a point of the grasp plane, m) with m_1 + m_2 + m_3 = \p magnitude.
/// Each axis is the unit vector from the contact to the focus (eq. 4.17), oriented into
/// the object by the contact's normal; the magnitudes solve eq. 4.23.
///
/// With \p focus_at_infinity the focus is the point at infinity in the direction
/// \p focus (a vector in the grasp plane): all forces are parallel to it, and the
/// magnitudes solve force and moment balance with the same sum.
///
/// Collinear contacts (eq. 4.24): a focus on their line gives forces along the line,
/// split m_g / 2 to the contacts pushing each way, each side in proportion to the
/// distances |d_i| to the focus (the thesis's "magnitude proportional to the distance";
/// its OCR is garbled, this is the reading that balances for any focus between the
/// contacts). A focus off their line defines the grasp plane with it.
/// \throws std::invalid_argument if the focus is not in the grasp plane (1e-9 relative),
/// coincides with a contact, or makes eq. 4.23 singular (e.g. a focus on the line
/// through two contacts whose pressing axes then point the same way), or an input is not
/// finite.
GraspForce grasp_force_three(const Eigen::Matrix3d& points, const Eigen::Matrix3d& normals,
                             const Eigen::Vector3d& focus, double magnitude,
                             bool focus_at_infinity = false);

/// \brief Seed 000 eq. 4.27: the dimension 3(N - 2) + U of the internal grasp forces of N
/// point contacts with friction, with U the object's freedoms the contact forces leave
/// (U = 6 - rank G, e.g. 1 for two contacts: the rotation about their line).
/// \throws std::invalid_argument if N < 1 or U is outside 0..6.
int internal_force_dimension(int num_contacts, int freedoms);

/// \brief Eq. 4.27 for point contacts at \p points (N x 3, m): U = 6 - rank G, G the
/// 6 x 3N map of contact forces to the object wrench at the origin.
int internal_force_dimension(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points);

}  // namespace dexhand::slip
