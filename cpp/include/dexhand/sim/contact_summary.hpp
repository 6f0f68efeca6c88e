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
  int link = -1;                  ///< the hand's link (-1: the base, the palm)
  Eigen::Vector3d position_on_b;  ///< world (m)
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

}  // namespace dexhand::sim
