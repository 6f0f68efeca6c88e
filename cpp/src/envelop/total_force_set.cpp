#include "dexhand/envelop/total_force_set.hpp"

#include <set>
#include <stdexcept>
#include <string>

#include "dexhand/spatial/spatial_transform.hpp"
#include "exact_total_set.hpp"

namespace dexhand {

Eigen::MatrixXd total_wrench_map(const FingerContacts& finger, const Eigen::Vector3d& center) {
  const long m = finger.num_contacts();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 3 * m);
  for (long j = 0; j < m; ++j) {
    G.block<3, 3>(0, 3 * j).setIdentity();  // G_F, eq. 10
    G.block<3, 3>(3, 3 * j) = skew(finger.contacts[static_cast<size_t>(j)].point() - center);
  }
  return G;
}

TotalForceSet total_force_set(const std::vector<FingerContacts>& fingers,
                              const std::vector<Eigen::VectorXd>& taus,
                              const Eigen::Vector3d& center, int sides, PyramidKind kind) {
  const auto sets = internal::exact_total_sets(fingers, taus, center, sides, kind,
                                               "total_force_set");
  TotalForceSet out;
  out.vertices.resize(6, 0);
  double combos = 1.0;
  for (const auto& s : sets) {
    combos *= static_cast<double>(s.vertices.size());
  }
  if (combos > 1e6) {
    throw std::invalid_argument("total_force_set: " + std::to_string(combos) +
                                " vertex combinations (more than 10^6)");
  }
  std::vector<internal::RationalVector> rays;
  for (const auto& s : sets) rays.insert(rays.end(), s.rays.begin(), s.rays.end());
  out.rays.resize(6, static_cast<long>(rays.size()));
  for (size_t k = 0; k < rays.size(); ++k) {
    out.rays.col(static_cast<long>(k)) = internal::to_double(rays[k]);
  }
  if (combos == 0.0) return out;  // some finger cannot balance its torques
  // Sums of one vertex per finger (the vertices of a Minkowski sum are among them).
  std::vector<internal::RationalVector> sums{internal::RationalVector(6, mpq_class(0))};
  for (const auto& s : sets) {
    std::vector<internal::RationalVector> next;
    std::set<std::vector<std::pair<std::string, int>>> seen;
    for (const auto& base : sums) {
      for (const auto& v : s.vertices) {
        internal::RationalVector w(6);
        for (size_t i = 0; i < 6; ++i) w[i] = base[i] + v[i];
        std::vector<std::pair<std::string, int>> key;
        for (const auto& x : w) key.emplace_back(x.get_str(), 0);
        if (seen.insert(key).second) next.push_back(std::move(w));
      }
    }
    sums = std::move(next);
  }
  out.vertices.resize(6, static_cast<long>(sums.size()));
  for (size_t k = 0; k < sums.size(); ++k) {
    out.vertices.col(static_cast<long>(k)) = internal::to_double(sums[k]);
  }
  return out;
}

}  // namespace dexhand
