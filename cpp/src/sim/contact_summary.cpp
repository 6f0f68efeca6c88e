#include "dexhand/sim/contact_summary.hpp"

#include <limits>

namespace dexhand::sim {

ContactSummary summarise_contacts(const ContactPoint* points, int num_points,
                                  const std::vector<int>& group_of_link) {
  ContactSummary s;
  for (int g = 0; g < kNumContactGroups; ++g) {
    s.force[g].setZero();
    s.point[g].setZero();
  }
  for (int i = 0; i < num_points; ++i) {
    const ContactPoint& cp = points[i];
    const int g = cp.link < 0 || cp.link >= static_cast<int>(group_of_link.size())
                      ? kNumContactGroups - 1
                      : group_of_link[static_cast<std::size_t>(cp.link)];
    // normal_on_b points from the body toward the hand: the hand pushes the body along -n;
    // the friction forces act on A along +dir, on B along -dir.
    for (int k = 0; k < 3; ++k) {
      s.force[g][k] -= cp.normal_force * cp.normal_on_b[k] + cp.friction1 * cp.dir1[k] +
                       cp.friction2 * cp.dir2[k];
      s.point[g][k] += cp.normal_force * cp.position_on_b[k];
    }
    s.normal_force[g] += cp.normal_force;
    s.count[g] += 1.0;
  }
  for (int g = 0; g < kNumContactGroups; ++g) {
    if (s.normal_force[g] > 0.0) {
      s.point[g] /= s.normal_force[g];
    } else {
      s.point[g].setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return s;
}

}  // namespace dexhand::sim
