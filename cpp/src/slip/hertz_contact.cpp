#include "dexhand/slip/hertz_contact.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand::slip {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

double hertz_compliance(double modulus, double poisson, double modulus2, double poisson2) {
  check(std::isfinite(modulus) && modulus > 0.0,
        "hertz: the fingertip's modulus " + std::to_string(modulus) + " Pa is not > 0");
  check(poisson >= 0.0 && poisson <= 0.5,
        "hertz: the fingertip's Poisson ratio " + std::to_string(poisson) + " is not in [0, 0.5]");
  check(modulus2 > 0.0, "hertz: the counter-surface's modulus " + std::to_string(modulus2) +
                            " Pa is not > 0");
  check(poisson2 >= 0.0 && poisson2 <= 0.5, "hertz: the counter-surface's Poisson ratio " +
                                                std::to_string(poisson2) + " is not in [0, 0.5]");
  double delta = (1.0 - poisson * poisson) / modulus;                          // eq. 6.11
  if (std::isfinite(modulus2)) delta += (1.0 - poisson2 * poisson2) / modulus2;  // eq. 6.8
  return delta;
}

double hertz_contact_radius(double force, double radius, double modulus, double poisson,
                            double modulus2, double poisson2) {
  check(std::isfinite(force) && force >= 0.0,
        "hertz_contact_radius: normal force " + std::to_string(force) + " N is not >= 0");
  check(std::isfinite(radius) && radius > 0.0,
        "hertz_contact_radius: fingertip radius " + std::to_string(radius) + " m is not > 0");
  const double delta = hertz_compliance(modulus, poisson, modulus2, poisson2);
  return std::cbrt(3.0 * force * radius * delta / 4.0);  // eq. 6.9
}

double hertz_peak_pressure(double force, double radius, double modulus, double poisson,
                           double modulus2, double poisson2) {
  const double a = hertz_contact_radius(force, radius, modulus, poisson, modulus2, poisson2);
  return a == 0.0 ? 0.0 : 3.0 * force / (2.0 * kPi * a * a);  // eq. 6.5
}

double hertz_max_twisting_moment(double force, double mu, double radius, double modulus,
                                 double poisson, double modulus2, double poisson2) {
  check(std::isfinite(mu) && mu >= 0.0,
        "hertz_max_twisting_moment: friction coefficient " + std::to_string(mu) + " is not >= 0");
  const double a = hertz_contact_radius(force, radius, modulus, poisson, modulus2, poisson2);
  return 3.0 * kPi * mu * a * force / 16.0;  // eq. 6.15
}

double hertz_twisting_coefficient(double mu, double radius, double modulus, double poisson,
                                  double modulus2, double poisson2) {
  check(std::isfinite(mu) && mu >= 0.0,
        "hertz_twisting_coefficient: friction coefficient " + std::to_string(mu) + " is not >= 0");
  check(std::isfinite(radius) && radius > 0.0,
        "hertz_twisting_coefficient: fingertip radius " + std::to_string(radius) + " m is not > 0");
  const double delta = hertz_compliance(modulus, poisson, modulus2, poisson2);
  return 3.0 * kPi * mu / 16.0 * std::cbrt(3.0 * radius * delta / 4.0);  // eq. 6.18
}

}  // namespace dexhand::slip
