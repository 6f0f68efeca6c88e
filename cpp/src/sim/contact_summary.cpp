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
  point.assign(n, Eigen::Vector3d::Zero());
  normal.assign(n, Eigen::Vector3d::Zero());
}

void summarise_link_contacts(const ContactPoint* points, int num_points, LinkContacts& out, int body_b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto& f : out.force) f.setZero();
  for (auto& p : out.point) p.setZero();
  for (auto& n : out.normal) n.setZero();
  std::fill(out.normal_force.begin(), out.normal_force.end(), 0.0);
  std::fill(out.count.begin(), out.count.end(), 0.0);
  const int rows = out.rows();
  const auto row_of = [rows](const ContactPoint& cp) {
    return static_cast<std::size_t>(cp.link + 1 >= 0 && cp.link + 1 < rows ? cp.link + 1 : 0);
  };
  for (int i = 0; i < num_points; ++i) {
    const ContactPoint& cp = points[i];
    if (body_b >= 0 && cp.body_b != body_b) continue;
    const std::size_t k = row_of(cp);
    // As summarise_contacts: the force on the body is -(normal + friction) of A's.
    for (int j = 0; j < 3; ++j) {
      out.force[k][j] -= cp.normal_force * cp.normal_on_b[j] + cp.friction1 * cp.dir1[j] + cp.friction2 * cp.dir2[j];
    }
    out.normal_force[k] += cp.normal_force;
    out.count[k] += 1.0;
  }
  // The merged point and normal: a second pass, weights known (equal where no force).
  for (int i = 0; i < num_points; ++i) {
    const ContactPoint& cp = points[i];
    if (body_b >= 0 && cp.body_b != body_b) continue;
    const std::size_t k = row_of(cp);
    const double w = out.normal_force[k] > 0.0 ? cp.normal_force / out.normal_force[k] : 1.0 / out.count[k];
    out.point[k] += w * cp.position_on_a;
    out.normal[k] -= w * cp.normal_on_b;
  }
  for (std::size_t k = 0; k < out.count.size(); ++k) {
    const double len = out.normal[k].norm();
    if (out.count[k] > 0.0 && len > 0.0) {
      out.normal[k] /= len;
    } else {
      out.point[k].setConstant(nan);
      out.normal[k].setConstant(nan);
    }
  }
}

}  // namespace dexhand::sim
