#include "dexhand/slip/constraint_state.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "dexhand/slip/contact_type_relation.hpp"

namespace dexhand::slip {
namespace {

using Poly = std::vector<double>;  // ascending: c0 + c1 m + ...

Poly mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

Poly add(const Poly& a, const Poly& b, double sb = 1.0) {
  Poly c(std::max(a.size(), b.size()), 0.0);
  for (size_t i = 0; i < a.size(); ++i) c[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) c[i] += sb * b[i];
  return c;
}

double eval(const Poly& p, double x) {
  double y = 0.0;
  for (size_t i = p.size(); i-- > 0;) y = y * x + p[i];
  return y;
}

// Real roots in [lo, hi] of p (companion matrix), polished by Newton's method.
void real_roots(Poly p, double lo, double hi, std::vector<double>& out) {
  while (!p.empty() && p.back() == 0.0) p.pop_back();
  const int n = static_cast<int>(p.size()) - 1;
  if (n < 1) return;
  std::vector<double> cand;
  if (n == 1) {
    cand.push_back(-p[0] / p[1]);
  } else {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
    const double lead = p[static_cast<size_t>(n)];
    for (int i = 0; i < n; ++i) C(i, n - 1) = -p[static_cast<size_t>(i)] / lead;
    Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
    for (int i = 0; i < n; ++i) {
      const auto z = es.eigenvalues()(i);
      if (std::abs(z.imag()) <= 1e-7 * (1.0 + std::abs(z.real()))) cand.push_back(z.real());
    }
  }
  Poly dp;
  for (size_t i = 1; i < p.size(); ++i) dp.push_back(static_cast<double>(i) * p[i]);
  for (double x : cand) {
    for (int k = 0; k < 4; ++k) {
      const double d = eval(dp, x);
      if (d == 0.0) break;
      const double step = eval(p, x) / d;
      if (!std::isfinite(step)) break;
      x -= step;
    }
    if (x >= lo && x <= hi) out.push_back(x);
  }
}

void check_unit_wrenches(const SlipGrasp& grasp, const std::vector<Wrench>& unit, const char* fn) {
  if (unit.size() != grasp.contacts.size()) {
    throw std::invalid_argument(std::string(fn) + ": " + std::to_string(unit.size()) +
                                " unit grasp wrenches for " +
                                std::to_string(grasp.contacts.size()) + " contacts");
  }
}

std::vector<FingertipStiffness> stiffnesses(const SlipGrasp& g) {
  std::vector<FingertipStiffness> k;
  for (const auto& c : g.contacts) k.push_back(c.stiffness);
  return k;
}

}  // namespace

std::vector<SpatialTransform> SlipGrasp::frames() const {
  std::vector<SpatialTransform> f;
  for (const auto& c : contacts) f.push_back(c.frame);
  return f;
}

SlipContact make_slip_contact(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                              const FingertipStiffness& stiffness, double mu,
                              double twisting_coefficient, const LocalSurface& surface) {
  SlipContact c;
  c.frame = contact_frame(point, normal);
  c.stiffness = stiffness;
  c.mu = mu;
  c.twisting_coefficient = twisting_coefficient;
  c.surface = surface;
  return c;
}

ConstraintState constraint_state(const SlipGrasp& grasp, const std::vector<Wrench>& grasp_wrenches,
                                 const Wrench& external_wrench) {
  const ContactWrenches cw =
      contact_wrenches(grasp.frames(), stiffnesses(grasp), external_wrench, grasp_wrenches);
  ConstraintState s;
  for (size_t i = 0; i < grasp.contacts.size(); ++i) {
    s.push_back(contact_type_from_wrench(cw.contact_wrenches[i], grasp.contacts[i].mu,
                                         grasp.contacts[i].twisting_coefficient));
  }
  return s;
}

TwistCone grasp_permissible_twists(const SlipGrasp& grasp, const ConstraintState& state) {
  TwistCone cone = permissible_twists(grasp.frames(), state);
  return grasp.planar ? cone.intersect(planar_motion_cone()) : cone;
}

StateMotion state_motion(const SlipGrasp& grasp, const ConstraintState& state,
                         const Wrench& external_wrench) {
  const SlipMotion sm = slip_motion(grasp_permissible_twists(grasp, state), external_wrench);
  StateMotion out;
  out.outcome = sm.outcome;
  out.twist = sm.twist;
  if (sm.outcome == SlipOutcome::kUniqueTwist) {
    for (size_t i = 0; i < grasp.contacts.size(); ++i) {
      if (state[i] == ContactType::kNoContact) continue;
      const auto& c = grasp.contacts[i];
      if (!finite_motion_permitted(c.surface, c.frame, sm.twist, grasp.finite_step, 8,
                                   1e-9 * grasp.finite_step)) {
        out.finite_blocked = true;
        out.outcome = SlipOutcome::kHeld;
        break;
      }
    }
  }
  return out;
}

int constraint_state_code(const ConstraintState& state) {
  int code = 0;
  for (ContactType t : state) code = 10 * code + static_cast<int>(t);
  return code;
}

ConstraintStateMap constraint_state_map(const SlipGrasp& grasp,
                                        const std::vector<Wrench>& unit_grasp_wrenches,
                                        const std::vector<double>& magnitudes,
                                        const std::vector<Wrench>& external_wrenches) {
  check_unit_wrenches(grasp, unit_grasp_wrenches, "constraint_state_map");
  ConstraintStateMap map;
  map.magnitudes = magnitudes;
  map.external_wrenches = external_wrenches;
  const auto rows = static_cast<Eigen::Index>(external_wrenches.size());
  const auto cols = static_cast<Eigen::Index>(magnitudes.size());
  map.codes.resize(rows, cols);
  map.outcomes.resize(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Wrench& we = external_wrenches[static_cast<size_t>(r)];
    std::map<int, StateMotion> motions;  // one cone enumeration per distinct state
    for (Eigen::Index c = 0; c < cols; ++c) {
      std::vector<Wrench> wg;
      const double mg = magnitudes[static_cast<size_t>(c)];
      for (const auto& u : unit_grasp_wrenches) wg.push_back(mg * u);
      const ConstraintState s = constraint_state(grasp, wg, we);
      const int code = constraint_state_code(s);
      auto it = motions.find(code);
      if (it == motions.end()) it = motions.emplace(code, state_motion(grasp, s, we)).first;
      map.codes(r, c) = code;
      map.outcomes(r, c) = static_cast<int>(it->second.outcome);
      map.states.push_back(s);
      map.twists.push_back(it->second.outcome == SlipOutcome::kUniqueTwist ? it->second.twist
                                                                             : Twist::Zero());
    }
  }
  return map;
}

std::vector<double> grasp_force_boundaries(const SlipGrasp& grasp,
                                           const std::vector<Wrench>& unit_grasp_wrenches,
                                           const Wrench& external_wrench, double lo, double hi) {
  check_unit_wrenches(grasp, unit_grasp_wrenches, "grasp_force_boundaries");
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    throw std::invalid_argument("grasp_force_boundaries: need finite lo <= hi, got [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  // Contact wrenches are affine in m: w_i(m) = m g_i + e_i (eq. 5.9).
  const ContactWrenches cw = contact_wrenches(grasp.frames(), stiffnesses(grasp), external_wrench);
  std::vector<double> roots;
  for (size_t i = 0; i < grasp.contacts.size(); ++i) {
    const Wrench& g = unit_grasp_wrenches[i];
    const Wrench& e = cw.contact_wrenches[i];
    const double mu = grasp.contacts[i].mu, beta = grasp.contacts[i].twisting_coefficient;
    const Poly F{-e(2), -g(2)};
    const Poly tx{e(0), g(0)}, ty{e(1), g(1)}, mz{e(5), g(5)};
    real_roots(F, lo, hi, roots);
    const Poly F2 = mul(F, F);
    real_roots(add(add(mul(tx, tx), mul(ty, ty)), F2, -mu * mu), lo, hi, roots);  // eq. 6.2
    if (beta > 0.0) {
      const Poly M3 = mul(mz, mul(mz, mz));
      const Poly bF4 = add(Poly{0.0}, mul(F2, F2), beta * beta * beta);
      real_roots(add(M3, bF4, -1.0), lo, hi, roots);       // m_z = +beta F^(4/3)
      real_roots(add(M3, bF4, 1.0), lo, hi, roots);        // m_z = -beta F^(4/3)
      real_roots(mz, lo, hi, roots);
    } else {
      real_roots(mz, lo, hi, roots);
    }
  }
  std::sort(roots.begin(), roots.end());
  const auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(a));
  };
  roots.erase(std::unique(roots.begin(), roots.end(), same), roots.end());
  return roots;
}

std::vector<MagnitudeInterval> grasp_force_range(const SlipGrasp& grasp,
                                                 const std::vector<Wrench>& unit_grasp_wrenches,
                                                 const Wrench& external_wrench,
                                                 const ConstraintState& desired, double lo,
                                                 double hi) {
  if (desired.size() != grasp.contacts.size()) {
    throw std::invalid_argument("grasp_force_range: desired state " +
                                constraint_state_string(desired) + " has " +
                                std::to_string(desired.size()) + " contacts, the grasp " +
                                std::to_string(grasp.contacts.size()));
  }
  std::vector<double> cuts{lo};
  for (double r : grasp_force_boundaries(grasp, unit_grasp_wrenches, external_wrench, lo, hi)) {
    if (r > lo && r < hi) cuts.push_back(r);
  }
  cuts.push_back(hi);
  std::vector<MagnitudeInterval> out;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (b <= a) continue;
    const double mid = 0.5 * (a + b);
    std::vector<Wrench> wg;
    for (const auto& u : unit_grasp_wrenches) wg.push_back(mid * u);
    if (constraint_state(grasp, wg, external_wrench) != desired) continue;
    if (!out.empty() && out.back().hi == a) {
      out.back().hi = b;
    } else {
      out.push_back({a, b});
    }
  }
  return out;
}

}  // namespace dexhand::slip
