#pragma once
/// \file
/// Seed 001 sec. 4.1, Theorem 2: a sufficient condition for positive manipulation of
/// the object along a P-finger, on one or more projection planes Pi (fig. 4-7).
///
/// On a plane Pi perpendicular to the P-finger's contact surface, with t_1 the upward
/// direction along the surface and c_1 the direction pushing the object against the
/// P-finger (both unit, orthogonal, in Pi), and v_1, v_2 the edges of the P-finger's
/// friction cone projected on Pi (v_1,2 = -cos(phi) c_1 +- sin(phi) t_1), the desired
/// force region F^(d) is the cone spanned by t_1 and t_2 = -v_2 (the forces that push
/// into the P-finger and point upward beyond its friction cone). Counter-clockwise
/// moments are about k = c_1 x t_1. m_Tc1, m_Tc2 are the T-total moments about the two
/// edges of the contact segment (equal for a point contact, fig. 6(d)).
///   Case 1: the T-total force set lies in F^(d), and m_Tc1 < 0 and m_Tc2 < 0.
///   Case 2: the T-total force set lies in F^(d), and m_Tc1 > 0 and m_Tc2 < 0.
/// "Lies in" and the signs hold on the whole T-total set (every vertex strictly, every
/// ray non-strictly), decided exactly on the exact generators. Forces are projected on
/// Pi by taking their components along c_1 and t_1.

#include <vector>

#include <Eigen/Core>

#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/envelop/torque_set.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {

struct ProjectionPlane {
  Eigen::Vector3d push;      ///< c_1: unit, presses the object against the P-finger
  Eigen::Vector3d up;        ///< t_1: unit, upward along the P-finger surface, _|_ push
  double friction_angle = 0; ///< phi = atan(mu) of the P-finger contact (rad), in (0, pi/2)
  Eigen::Vector3d edge1;     ///< first edge of the contact segment (m, palm frame)
  Eigen::Vector3d edge2;     ///< second edge (= edge1 for a point contact)
};

/// \brief Check a plane. \throws std::invalid_argument if push/up are not unit and
/// orthogonal (to 1e-9), phi is outside (0, pi/2), or an entry is non-finite.
void check_projection_plane(const ProjectionPlane& plane);

/// \brief The desired force region F^(d) of the planes as supporting hyperplanes:
/// per plane the inward normals c_1 (of the t_1 side) and -sin(phi) c_1 + cos(phi) t_1
/// (of the t_2 side); no moment hyperplanes. Use it with torque_set_membership().
DesiredRegion desired_region(const std::vector<ProjectionPlane>& planes);

struct ManipulationCheck {
  bool force_in_region = false;  ///< (i) of both cases
  bool case1 = false;            ///< (i) and m_Tc1 < 0, m_Tc2 < 0
  bool case2 = false;            ///< (i) and m_Tc1 > 0, m_Tc2 < 0
  bool holds = false;            ///< case1 || case2 (on every plane, for several planes)
  /// Ranges over the T-total set (N m, counter-clockwise positive), +-inf when unbounded.
  double moment_edge1_min = 0, moment_edge1_max = 0;
  double moment_edge2_min = 0, moment_edge2_max = 0;
};

/// \brief Theorem 2 on one plane for the T-fingers at torques \p taus.
/// \param[in] gravity_force a force on the object besides the T-total one (palm frame, N;
/// its weight m g): seed 001 sec. 4.1, after Theorem 2, "the theorem holds if the sum of
/// the T-total force and the gravity force in the tangential direction of the surface of
/// the P-finger is produced inside of F^(d)": its component along the surface (all but
/// its c_1 part, which the P-finger bears) is added to the T-total force in (i). The seed
/// says nothing of its moment about the contact edges: (ii) is the T-total moment alone.
/// \throws std::invalid_argument as total_force_set() and check_projection_plane();
///         std::invalid_argument if some finger cannot balance its torques (empty set).
ManipulationCheck positive_manipulation(const std::vector<FingerContacts>& fingers,
                                        const std::vector<Eigen::VectorXd>& taus,
                                        const Eigen::Vector3d& center,
                                        const ProjectionPlane& plane, int sides,
                                        PyramidKind kind,
                                        const Eigen::Vector3d& gravity_force = Eigen::Vector3d::Zero());

/// \brief Theorem 2 on several planes (fig. 7): holds when it holds on each; the ranges
/// reported are those of the first plane on which it fails (or of the last plane).
ManipulationCheck positive_manipulation(const std::vector<FingerContacts>& fingers,
                                        const std::vector<Eigen::VectorXd>& taus,
                                        const Eigen::Vector3d& center,
                                        const std::vector<ProjectionPlane>& planes, int sides,
                                        PyramidKind kind,
                                        const Eigen::Vector3d& gravity_force = Eigen::Vector3d::Zero());

}  // namespace dexhand
