#include "dexhand/control/slip_reflex.hpp"

#include <algorithm>
#include <cmath>

namespace dexhand {

SlipReflex::SlipReflex(const SlipReflexConfig& config) : config_(config) { reset(0.0); }

void SlipReflex::reset(double grip) noexcept {
  grip_ = grip;
  ratio_.fill(0.0);
  firing_.fill(false);
  count_.fill(0);
  num_events_ = 0;
}

bool SlipReflex::any_firing() const noexcept {
  return std::any_of(firing_.begin(), firing_.end(), [](bool b) { return b; });
}

double SlipReflex::slip_ratio(const Eigen::Vector3d& force, const Eigen::Vector3d& normal) noexcept {
  const double fn = force.dot(normal);
  if (!(fn > 0.0)) return 0.0;
  return (force - fn * normal).norm() / fn;
}

void SlipReflex::push(const SlipEvent& e) noexcept {
  if (num_events_ == kMaxEvents) {
    ++dropped_events_;
    return;
  }
  events_[num_events_++] = e;
}

double SlipReflex::update(const std::array<Eigen::Vector3d, kNumFingers>& force,
                          const std::array<Eigen::Vector3d, kNumFingers>& normal,
                          const std::array<bool, kNumFingers>& in_contact, double nominal,
                          double dt, double time) noexcept {
  const double release = config_.threshold * (1.0 - config_.hysteresis);
  for (int f = 0; f < kNumFingers; ++f) {
    const double fn = force[f].dot(normal[f]);
    const bool judged = in_contact[f] && fn >= config_.min_normal_force;
    ratio_[f] = judged ? slip_ratio(force[f], normal[f]) : 0.0;
    // Debounce: count ticks on the far side of the band; anything else resets the count.
    const bool crossing = firing_[f] ? (!judged || ratio_[f] < release)
                                     : (judged && ratio_[f] > config_.threshold);
    count_[f] = crossing ? count_[f] + 1 : 0;
    if (count_[f] >= config_.debounce_ticks) {
      count_[f] = 0;
      firing_[f] = !firing_[f];
      SlipEvent e;
      e.finger = f;
      e.ratio = ratio_[f];
      e.threshold = config_.threshold;
      e.action = firing_[f] ? SlipEvent::kRaiseGrip : SlipEvent::kRelease;
      e.grip_before = grip_;
      e.grip_after = grip_;
      e.time = time;
      if (firing_[f]) ++total_firings_;
      push(e);
    }
  }
  const double floor = std::min(nominal, config_.max_grip);
  if (grip_ < floor) grip_ = floor;
  if (any_firing()) {
    grip_ = std::min(config_.max_grip, grip_ + config_.raise_rate * dt);
  } else if (grip_ > floor) {
    grip_ = std::max(floor, grip_ - config_.decay_rate * dt);
  }
  return grip_;
}

}  // namespace dexhand
