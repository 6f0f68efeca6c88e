#include "dexhand/sim/wrench_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dexhand::sim {

void WrenchProfile::check() const {
  if (!force.allFinite() || !torque.allFinite()) {
    throw std::invalid_argument("WrenchProfile: force and torque must be finite");
  }
  if (!std::isfinite(start) || !(duration >= 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("WrenchProfile: need a finite start and a finite duration >= 0");
  }
  if ((kind == Kind::kRamp || kind == Kind::kPulse) && !(duration > 0.0)) {
    throw std::invalid_argument("WrenchProfile: a ramp or a pulse needs duration > 0");
  }
  if (kind == Kind::kPiecewise) {
    if (times.empty() || times.size() != values.size()) {
      throw std::invalid_argument("WrenchProfile: piecewise needs as many times as values (at least one)");
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (!std::isfinite(times[i]) || !std::isfinite(values[i])) {
        throw std::invalid_argument("WrenchProfile: piecewise times and values must be finite");
      }
      if (i > 0 && !(times[i] > times[i - 1])) {
        throw std::invalid_argument("WrenchProfile: piecewise times must increase");
      }
    }
  }
}

double WrenchProfile::scale(double t) const {
  if (kind == Kind::kPiecewise) {
    // numpy.interp: held at both ends; inside, slope * (x - xp[j]) + fp[j].
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const auto j = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    const double slope = (values[j + 1] - values[j]) / (times[j + 1] - times[j]);
    return slope * (t - times[j]) + values[j];
  }
  if (t < start) return 0.0;
  switch (kind) {
    case Kind::kStep:
      return 1.0;
    case Kind::kRamp:
      return std::min(1.0, (t - start) / duration);
    case Kind::kPulse:
      return t < start + duration ? 1.0 : 0.0;
    default:
      return 0.0;
  }
}

}  // namespace dexhand::sim
