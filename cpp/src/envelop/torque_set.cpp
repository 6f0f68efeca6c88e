#include "dexhand/envelop/torque_set.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "exact_total_set.hpp"

namespace dexhand {
namespace {

void check_region(const DesiredRegion& region) {
  if (region.size() == 0) {
    throw std::invalid_argument("torque_set_membership: desired region has no hyperplane");
  }
  auto check = [](const Eigen::Matrix3Xd& N, const char* what) {
    for (long i = 0; i < N.cols(); ++i) {
      if (!N.col(i).allFinite() || N.col(i).norm() < 1e-12) {
        throw std::invalid_argument(std::string("torque_set_membership: ") + what + " normal " +
                                    std::to_string(i) + " is zero or non-finite");
      }
    }
  };
  check(region.force_normals, "force");
  check(region.moment_normals, "moment");
}

bool check_limits(const std::vector<Eigen::VectorXd>& taus, const std::vector<Eigen::VectorXd>& lim,
                  const char* what, bool lower) {
  if (lim.empty()) return true;
  if (lim.size() != taus.size()) {
    throw std::invalid_argument(std::string("torque_set_membership: ") + what + " has " +
                                std::to_string(lim.size()) + " vectors for " +
                                std::to_string(taus.size()) + " fingers");
  }
  bool ok = true;
  for (size_t i = 0; i < taus.size(); ++i) {
    if (lim[i].size() != taus[i].size() || lim[i].hasNaN()) {
      throw std::invalid_argument(std::string("torque_set_membership: ") + what + " of finger " +
                                  std::to_string(i) + " has the wrong size or a NaN");
    }
    ok = ok && (lower ? (taus[i].array() >= lim[i].array()).all()
                      : (taus[i].array() <= lim[i].array()).all());
  }
  return ok;
}

}  // namespace

TorqueSetMembership torque_set_membership(const std::vector<FingerContacts>& fingers,
                                          const std::vector<Eigen::VectorXd>& taus,
                                          const Eigen::Vector3d& center,
                                          const DesiredRegion& region,
                                          const std::vector<Eigen::VectorXd>& tau_min,
                                          const std::vector<Eigen::VectorXd>& tau_max,
                                          int sides, PyramidKind kind) {
  check_region(region);
  const auto sets = internal::exact_total_sets(fingers, taus, center, sides, kind,
                                               "torque_set_membership");
  TorqueSetMembership out;
  const bool lo = check_limits(taus, tau_min, "tau_min", true);
  const bool hi = check_limits(taus, tau_max, "tau_max", false);
  out.within_limits = lo && hi;
  out.realizable = true;
  for (const auto& s : sets) out.realizable = out.realizable && !s.vertices.empty();
  const int p = region.size();
  out.hyperplane_holds.assign(static_cast<size_t>(p), false);
  out.margins = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  if (!out.realizable) return out;
  bool all = true;
  for (int h = 0; h < p; ++h) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
    const long pf = region.force_normals.cols();
    if (h < pf) {
      a.head<3>() = region.force_normals.col(h).normalized();  // eq. 14: c_i^T G_F V y
    } else {
      a.tail<3>() = region.moment_normals.col(h - pf).normalized();  // eq. 15: c_j^T G_M V y
    }
    const internal::ExactRange r = internal::exact_range(sets, a);
    const bool holds = !r.unbounded_below && sgn(r.min) >= 0;
    out.hyperplane_holds[static_cast<size_t>(h)] = holds;
    out.margins(h) = r.unbounded_below ? -std::numeric_limits<double>::infinity() : r.min.get_d();
    if (!holds && out.witness_hyperplane < 0) {
      out.witness_hyperplane = h;
      for (size_t i = 0; i < sets.size(); ++i) {
        Eigen::VectorXd lam = internal::to_double(sets[i].lambda_vertices[r.argmin[i]]);
        if (r.ray_below[i] >= 0) {
          // Far enough along the ray that this finger alone goes below zero.
          const auto& ray = sets[i].lambda_rays[static_cast<size_t>(r.ray_below[i])];
          const double slope = internal::exact_dot(a, sets[i].rays[static_cast<size_t>(
                                                          r.ray_below[i])]).get_d();
          const double need = std::abs(r.min.get_d()) + 1.0;
          lam += (need / std::abs(slope)) * internal::to_double(ray);
        }
        out.witness_lambda.push_back(lam);
      }
    }
    all = all && holds;
  }
  out.in_set = all && out.within_limits;
  return out;
}

}  // namespace dexhand
