#include "dexhand/slip/contact_type_relation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand::slip {

ContactType coulomb_contact_type_2d(double tangential, double normal, double mu) {
  if (!std::isfinite(tangential) || !std::isfinite(normal)) {
    throw std::invalid_argument("coulomb_contact_type_2d: a force is not finite");
  }
  if (!std::isfinite(mu) || mu < 0.0) {
    throw std::invalid_argument("coulomb_contact_type_2d: mu " + std::to_string(mu) +
                                " is not >= 0");
  }
  if (normal >= 0.0) return ContactType::kNoContact;                          // eq. 6.2, type 3
  if (std::abs(tangential) < mu * std::abs(normal)) return ContactType::kPointWithFriction;  // 1
  return ContactType::kPointWithoutFriction;                                  // 2
}

ContactType contact_type_from_wrench(const Wrench& w, double mu, double twisting_coefficient) {
  if (!w.allFinite()) throw std::invalid_argument("contact_type_from_wrench: wrench is not finite");
  if (!std::isfinite(mu) || mu < 0.0) {
    throw std::invalid_argument("contact_type_from_wrench: mu " + std::to_string(mu) +
                                " is not >= 0");
  }
  if (!std::isfinite(twisting_coefficient) || twisting_coefficient < 0.0) {
    throw std::invalid_argument("contact_type_from_wrench: twisting coefficient " +
                                std::to_string(twisting_coefficient) + " is not >= 0");
  }
  const double F = -w(2);
  if (F <= 0.0) return ContactType::kNoContact;
  if (std::hypot(w(0), w(1)) >= mu * F) return ContactType::kPointWithoutFriction;
  if (std::abs(w(5)) >= twisting_coefficient * std::pow(F, 4.0 / 3.0)) {  // eq. 6.17
    return ContactType::kPointWithFriction;
  }
  return ContactType::kSoftFinger;
}

}  // namespace dexhand::slip
