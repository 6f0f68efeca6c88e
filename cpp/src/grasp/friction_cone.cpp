#include "dexhand/grasp/friction_cone.hpp"

#include <algorithm>
#include <cmath>

namespace dexhand {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double cone_margin(const Contact& c, const Eigen::Ref<const Eigen::VectorXd>& l) {
  const double fn = l[0];
  if (c.model() == ContactModel::kFrictionless) return fn;
  const double mu = c.mu();
  // A zero-width bound (mu = 0, mu_torsion = 0) pins its component to 0 and is not a
  // wall: a soft finger with mu_torsion = 0 is a hard finger, a hard finger with mu = 0
  // frictionless (as force_closure treats them). Their deviation: zero_width_deviation().
  // Otherwise the distance from a point to the surface of a circular cone of half-angle atan(mu).
  double d = mu > 0.0 ? (mu * fn - std::hypot(l[1], l[2])) / std::sqrt(1.0 + mu * mu) : fn;
  if (c.model() == ContactModel::kSoftFinger && c.mu_torsion() > 0.0) {
    const double mt = c.mu_torsion();
    d = std::min(d, (mt * fn - std::abs(l[3])) / std::sqrt(1.0 + mt * mt));
  }
  return d;
}

double zero_width_deviation(const Contact& c, const Eigen::Ref<const Eigen::VectorXd>& l) {
  double dev = 0.0;
  if (c.model() == ContactModel::kFrictionless) return dev;
  if (!(c.mu() > 0.0)) dev = std::max(std::abs(l[1]), std::abs(l[2]));
  if (c.model() == ContactModel::kSoftFinger && !(c.mu_torsion() > 0.0)) dev = std::max(dev, std::abs(l[3]));
  return dev;
}

bool in_friction_cone(const Contact& c, const Eigen::Ref<const Eigen::VectorXd>& l, double tol) {
  return cone_margin(c, l) >= -tol && zero_width_deviation(c, l) <= tol;
}

int num_pyramid_rows(ContactModel model, int sides) {
  switch (model) {
    case ContactModel::kFrictionless:
      return 0;
    case ContactModel::kHardFinger:
      return sides;
    case ContactModel::kSoftFinger:
      return sides + 2;
  }
  return 0;
}

void pyramid_rows(const Contact& c, int sides, PyramidKind kind, Eigen::Ref<Eigen::MatrixXd> rows) {
  rows.setZero();
  if (c.model() == ContactModel::kFrictionless) return;
  const double L = static_cast<double>(sides);
  const double slope = kind == PyramidKind::kInscribed ? c.mu() * std::cos(kPi / L) : c.mu();
  const double norm = std::sqrt(1.0 + slope * slope);
  for (int k = 0; k < sides; ++k) {
    const double th = 2.0 * kPi * (static_cast<double>(k) + 0.5) / L;
    rows(k, 0) = -slope / norm;
    rows(k, 1) = std::cos(th) / norm;
    rows(k, 2) = std::sin(th) / norm;
  }
  if (c.model() == ContactModel::kSoftFinger) {
    const double mt = c.mu_torsion();
    const double nt = std::sqrt(1.0 + mt * mt);
    rows(sides, 0) = -mt / nt;
    rows(sides, 3) = 1.0 / nt;
    rows(sides + 1, 0) = -mt / nt;
    rows(sides + 1, 3) = -1.0 / nt;
  }
}

int num_pyramid_generators(ContactModel model, int sides) {
  switch (model) {
    case ContactModel::kFrictionless:
      return 1;
    case ContactModel::kHardFinger:
      return sides;
    case ContactModel::kSoftFinger:
      return 2 * sides;
  }
  return 0;
}

Eigen::MatrixXd pyramid_generators(const Contact& c, int sides, PyramidKind kind) {
  const int n = num_pyramid_generators(c.model(), sides);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(c.size(), n);
  if (c.model() == ContactModel::kFrictionless) {
    V(0, 0) = 1.0;
    return V;
  }
  const double L = static_cast<double>(sides);
  const double slope = kind == PyramidKind::kInscribed ? c.mu() : c.mu() / std::cos(kPi / L);
  for (int j = 0; j < sides; ++j) {
    const double ph = 2.0 * kPi * static_cast<double>(j) / L;
    for (int s = 0; s < (c.model() == ContactModel::kSoftFinger ? 2 : 1); ++s) {
      const int col = c.model() == ContactModel::kSoftFinger ? 2 * j + s : j;
      V(0, col) = 1.0;
      V(1, col) = slope * std::cos(ph);
      V(2, col) = slope * std::sin(ph);
      if (c.model() == ContactModel::kSoftFinger) V(3, col) = s == 0 ? c.mu_torsion() : -c.mu_torsion();
    }
  }
  return V;
}

}  // namespace dexhand
