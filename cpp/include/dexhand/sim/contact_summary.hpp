#pragma once
/// \file
/// Ground-truth contacts between the simulated hand and one body, summed per contact group
/// (thumb, index, middle, ring, palm): for tests and plots, never for the controller.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace dexhand::sim {

constexpr int kNumContactGroups = 5;  ///< the four fingers (model order), then the palm

/// One contact point as the physics engine reports it (pybullet getContactPoints, with the
/// hand as body A and the object as body B).
struct ContactPoint {
  int flags = 0;                  ///< pybullet's contactFlag
  int body_a = -1;                ///< pybullet body A (the hand in the loop's query)
  int body_b = -1;                ///< pybullet body B
  int link = -1;                  ///< A's link (-1: the base; on the hand, the palm)
  int link_b = -1;                ///< B's link (-1: the base)
  Eigen::Vector3d position_on_a;  ///< world (m)
  Eigen::Vector3d position_on_b;  ///< world (m)
  double distance = 0.0;          ///< m, negative: penetration
  Eigen::Vector3d normal_on_b;    ///< world, unit, on B pointing toward A
  double normal_force = 0.0;      ///< N
  double friction1 = 0.0;         ///< N along dir1, on A
  Eigen::Vector3d dir1;
  double friction2 = 0.0;
  Eigen::Vector3d dir2;
};

/// Per group: force ON THE BODY (world, N), summed normal-force magnitudes (N), point
/// count, normal-force-weighted mean contact point (world, m; NaN when none).
struct ContactSummary {
  std::array<Eigen::Vector3d, kNumContactGroups> force;
  std::array<double, kNumContactGroups> normal_force{};
  std::array<double, kNumContactGroups> count{};
  std::array<Eigen::Vector3d, kNumContactGroups> point;
};

/// \param[in] group_of_link contact group of each hand link index (>= 0); link -1 is the palm.
ContactSummary summarise_contacts(const ContactPoint* points, int num_points,
                                  const std::vector<int>& group_of_link);

/// Per link of body A (row 0 its base, row i + 1 link i; A is the hand in the loop): the
/// force ON BODY B (world, N), the summed normal-force magnitudes (N), the point count,
/// and the merged contact: the mean point on A's surface and the mean normal into B
/// (world; weighted by the normal forces, or equally when they are all 0; NaN without
/// points): contacts on any link, not only summed per finger (inner-link contacts for
/// enveloping grasps), and of any pair of bodies (object-object contacts: A's base row).
/// Sized once (resize()).
struct LinkContacts {
  std::vector<Eigen::Vector3d> force;
  std::vector<double> normal_force;
  std::vector<double> count;
  std::vector<Eigen::Vector3d> point;
  std::vector<Eigen::Vector3d> normal;
  void resize(int num_links);
  int rows() const { return static_cast<int>(count.size()); }
};

/// Fill \p out (sized for A's links; points on links outside it count on the base row)
/// from the points whose body B is \p body_b (-1: every body; the hand queried against
/// all bodies at once gives one summary per object this way).
/// @note Real-time safe: no allocation once \p out is sized.
void summarise_link_contacts(const ContactPoint* points, int num_points, LinkContacts& out,
                             int body_b = -1);

}  // namespace dexhand::sim
