#include "dexhand/envelop/contact_force_set.hpp"

#include <stdexcept>
#include <string>

#include "cdd_exact.hpp"
#include "dexhand/envelop/polyhedral_friction_cone.hpp"
#include "dexhand/envelop/total_force_set.hpp"
#include "exact_total_set.hpp"

namespace dexhand {
namespace internal {

ExactFingerSet exact_finger_set(const FingerContacts& finger, const Eigen::VectorXd& tau,
                                const Eigen::Vector3d& center, int sides, PyramidKind kind,
                                const char* what) {
  check_finger_contacts(finger, what);
  if (tau.size() != finger.num_joints()) {
    throw std::invalid_argument(std::string(what) + ": tau has " + std::to_string(tau.size()) +
                                " entries, the finger has " +
                                std::to_string(finger.num_joints()) + " joints");
  }
  if (!tau.allFinite()) throw std::invalid_argument(std::string(what) + ": non-finite tau");
  if (!center.allFinite()) throw std::invalid_argument(std::string(what) + ": non-finite centre");
  ExactFingerSet s;
  s.span = polyhedral_cone_span(finger.contacts, sides, kind);
  const long n = s.span.cols();
  // Seed 001 eq. 7: J^T V lambda = tau, lambda >= 0.
  const Eigen::MatrixXd JtV = finger.jacobian.transpose() * s.span;
  const ExactGenerators g = exact_generators(JtV, tau, -Eigen::MatrixXd::Identity(n, n),
                                             Eigen::VectorXd::Zero(n));
  s.lambda_vertices = g.vertices;
  s.lambda_rays = g.rays;
  // Eq. 10-13 on the generators: [G_F; G_M] V y, exact in the rationals of the rounded
  // products G V (the only rounding: one matrix product in doubles).
  s.wrench_map = total_wrench_map(finger, center) * s.span;
  for (const auto& y : g.vertices) s.vertices.push_back(exact_product(s.wrench_map, y));
  for (const auto& y : g.rays) s.rays.push_back(exact_product(s.wrench_map, y));
  return s;
}

std::vector<ExactFingerSet> exact_total_sets(const std::vector<FingerContacts>& fingers,
                                             const std::vector<Eigen::VectorXd>& taus,
                                             const Eigen::Vector3d& center, int sides,
                                             PyramidKind kind, const char* what) {
  if (fingers.empty()) throw std::invalid_argument(std::string(what) + ": no T-finger");
  if (taus.size() != fingers.size()) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(taus.size()) +
                                " torque vectors for " + std::to_string(fingers.size()) +
                                " fingers");
  }
  std::vector<ExactFingerSet> sets;
  for (size_t i = 0; i < fingers.size(); ++i) {
    const std::string w = std::string(what) + " (finger " + std::to_string(i) + ")";
    sets.push_back(exact_finger_set(fingers[i], taus[i], center, sides, kind, w.c_str()));
  }
  return sets;
}

ExactRange exact_range(const std::vector<ExactFingerSet>& sets, const Eigen::VectorXd& a) {
  ExactRange r;
  r.min = 0;
  r.max = 0;
  for (const auto& s : sets) {
    mpq_class lo, hi;
    size_t arg = 0;
    for (size_t k = 0; k < s.vertices.size(); ++k) {
      const mpq_class v = exact_dot(a, s.vertices[k]);
      if (k == 0 || v < lo) {
        lo = v;
        arg = k;
      }
      if (k == 0 || v > hi) hi = v;
    }
    r.min += lo;
    r.max += hi;
    r.argmin.push_back(arg);
    long below = -1;
    for (size_t k = 0; k < s.rays.size(); ++k) {
      const int sg = sgn(exact_dot(a, s.rays[k]));
      if (sg < 0) {
        r.unbounded_below = true;
        if (below < 0) below = static_cast<long>(k);
      }
      if (sg > 0) r.unbounded_above = true;
    }
    r.ray_below.push_back(below);
  }
  return r;
}

}  // namespace internal

ContactForceSet contact_force_set(const FingerContacts& finger, const Eigen::VectorXd& tau,
                                  int sides, PyramidKind kind) {
  const internal::ExactFingerSet s = internal::exact_finger_set(
      finger, tau, Eigen::Vector3d::Zero(), sides, kind, "contact_force_set");
  ContactForceSet out;
  out.span = s.span;
  const long n = s.span.cols();
  out.lambda_vertices.resize(n, static_cast<long>(s.lambda_vertices.size()));
  out.lambda_rays.resize(n, static_cast<long>(s.lambda_rays.size()));
  for (size_t k = 0; k < s.lambda_vertices.size(); ++k) {
    out.lambda_vertices.col(static_cast<long>(k)) = internal::to_double(s.lambda_vertices[k]);
  }
  for (size_t k = 0; k < s.lambda_rays.size(); ++k) {
    out.lambda_rays.col(static_cast<long>(k)) = internal::to_double(s.lambda_rays[k]);
  }
  out.force_vertices = out.span * out.lambda_vertices;
  out.force_rays = out.span * out.lambda_rays;
  return out;
}

}  // namespace dexhand
