#include "dexhand/sim/contact_summary.hpp"

#include <algorithm>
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

void LinkContacts::resize(int num_links) {
  const auto n = static_cast<std::size_t>(num_links + 1);
  force.assign(n, Eigen::Vector3d::Zero());
  normal_force.assign(n, 0.0);
  count.assign(n, 0.0);
}

void summarise_link_contacts(const ContactPoint* points, int num_points, LinkContacts& out) {
  for (auto& f : out.force) f.setZero();
  std::fill(out.normal_force.begin(), out.normal_force.end(), 0.0);
  std::fill(out.count.begin(), out.count.end(), 0.0);
  const int rows = out.rows();
  for (int i = 0; i < num_points; ++i) {
    const ContactPoint& cp = points[i];
    const int r = cp.link + 1 >= 0 && cp.link + 1 < rows ? cp.link + 1 : 0;
    const auto k = static_cast<std::size_t>(r);
    // As summarise_contacts: the force on the body is -(normal + friction) of A's.
    for (int j = 0; j < 3; ++j) {
      out.force[k][j] -= cp.normal_force * cp.normal_on_b[j] + cp.friction1 * cp.dir1[j] + cp.friction2 * cp.dir2[j];
    }
    out.normal_force[k] += cp.normal_force;
    out.count[k] += 1.0;
  }
}

}  // namespace dexhand::sim
