#include "dexhand/slip/preferred_twists.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "dexhand/spatial/virtual_coefficient.hpp"

namespace dexhand::slip {

const char* slip_outcome_name(SlipOutcome outcome) {
  switch (outcome) {
    case SlipOutcome::kHeld: return "held";
    case SlipOutcome::kUniqueTwist: return "unique twist";
    case SlipOutcome::kMultipleTwists: return "multiple twists";
  }
  return "unknown";
}

TwistCone preferred_twists(const Wrench& external_wrench) {
  if (!external_wrench.allFinite()) {
    throw std::invalid_argument("preferred_twists: external wrench is not finite");
  }
  return TwistCone(ConeRows(external_wrench.transpose()));
}

SlipMotion slip_motion(const TwistCone& permissible, const Wrench& external_wrench) {
  if (!external_wrench.allFinite()) {
    throw std::invalid_argument("slip_motion: external wrench is not finite");
  }
  SlipMotion out;
  const TwistCone pref = preferred_twists(external_wrench);
  if (pref.num_rows() == 0) {  // zero wrench: Tp = {t : 0 > 0} is empty
    out.closure = permissible.generators();
    return out;
  }
  const TwistCone closure = permissible.intersect(pref);
  // The probe is the rounded wrench row that the closure itself holds.
  const Wrench probe = pref.rows().row(0).transpose();
  out.closure = closure.generators(probe);
  const auto& g = out.closure;
  bool any_positive = false;
  for (int s : g.lineality_probe_sign) any_positive |= s != 0;
  for (int s : g.ray_probe_sign) any_positive |= s > 0;
  if (!any_positive) return out;  // held
  if (g.lineality.empty() && g.rays.size() == 1) {
    out.outcome = SlipOutcome::kUniqueTwist;
    out.twist = g.rays[0];
  } else {
    out.outcome = SlipOutcome::kMultipleTwists;
  }
  return out;
}

std::vector<int> optimal_external_wrench(const std::vector<Wrench>& candidates,
                                         const Twist& desired, double tol) {
  if (candidates.empty()) {
    throw std::invalid_argument("optimal_external_wrench: no candidate wrenches");
  }
  std::vector<double> work;
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& w : candidates) {
    work.push_back(virtual_coefficient(w, desired));
    best = std::max(best, work.back());
  }
  std::vector<int> out;
  for (size_t i = 0; i < work.size(); ++i) {
    if (work[i] >= best - tol) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace dexhand::slip
