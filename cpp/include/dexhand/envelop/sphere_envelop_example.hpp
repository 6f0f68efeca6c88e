#pragma once
/// \file
/// Seed 001 sec. 4.2 (fig. 8-9): a sphere enveloped by two T-fingers and held against
/// one P-finger, built from the text. The figure is not in the OCR seed, so the layout
/// below is our construction, chosen to match every number the text gives:
/// - sphere radius r = 0.1 m, centre at the origin of the palm frame (x toward the
///   P-finger, z up);
/// - two identical planar 2R T-fingers in the planes y = +-l/2, l = 0.1 m (the distance
///   between the T-fingers), joint axes +y (positive angles turn z toward x), base frame
///   x axis at base_angle from palm x toward palm -z; joint angles theta_11 = 3 pi / 4, theta_12 = pi / 2, so
///   link 1 runs under the sphere and link 2 up its left side (link 1's contact pushes
///   up and in, link 2's in and slightly down); each link touches the sphere once
///   (the sufficiency of Theorem 1 needs one contact per link, sec. 3.4), the links
///   tangent to the sphere's section of radius sqrt(r^2 - (l/2)^2); 0.06 m of link 1
///   before its contact, 0.03 m of link 2 after its contact;
/// - the P-finger: a point contact at (r, 0, 0) with inward normal -x;
/// - friction angle pi / 8 at every contact, 4-faced cones;
/// - two projection planes (fig. 7, 8(b)) through the P-finger's normal, tilted by
///   +-plane_tilt about it from the vertical: up vectors (0, +-sin a, cos a);
/// - each 4-faced cone turned so that a face (not an edge) faces along its link.

#include <vector>

#include <Eigen/Core>

#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/envelop/positive_manipulation.hpp"

namespace dexhand {

struct SphereEnvelopExample {
  double radius = 0.1;                ///< m
  double finger_distance = 0.1;       ///< l, m
  double friction_angle = M_PI / 8;   ///< rad
  int sides = 4;                      ///< L
  double theta1 = 3 * M_PI / 4;       ///< rad
  double theta2 = M_PI / 2;           ///< rad
  double base_angle = 77 * M_PI / 180;  ///< base frame x axis from palm x, toward -z (rad)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::vector<FingerContacts> fingers;            ///< the two T-fingers (2 joints each)
  std::vector<Eigen::Matrix3Xd> finger_points;    ///< per finger: joint 1, joint 2, link-2 end
  Contact p_finger_contact{Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(-1, 0, 0)};
  std::vector<ProjectionPlane> planes;            ///< Pi_1, Pi_2

  /// The same torques (tau_11, tau_12) on both T-fingers, as in the paper.
  std::vector<Eigen::VectorXd> torques(double tau11, double tau12) const;
};

/// \brief Build the example. \param[in] plane_tilt a in (0, pi/2) (rad).
/// \throws std::invalid_argument on a bad tilt.
/// \param[in] base_angle the T-fingers' base orientation (rad): our choice, 77 degrees
/// puts link 1's contact normal 73 degrees above the horizontal (pushing up and in);
/// the paper's numbers (friction pi/8 at T- and P-contacts) leave a narrow window: the
/// T-total force must point between 22.5 and 90 degrees above the P-finger's normal,
/// and a contact's projected cone alone is about 51 degrees wide.
/// \param[in] finger_distance l (m), in [0, 2 r): the paper's 0.1 by default.
SphereEnvelopExample sphere_envelop_example(double plane_tilt = M_PI / 36,
                                            double base_angle = 77 * M_PI / 180,
                                            double finger_distance = 0.1);

}  // namespace dexhand
