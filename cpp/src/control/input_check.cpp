#include "dexhand/control/input_check.hpp"

#include <cmath>

namespace dexhand {

bool mode_needs_object(Mode mode) noexcept {
  return mode == Mode::kClose || mode == Mode::kHold || mode == Mode::kManipulate ||
         mode == Mode::kHybrid;
}

std::uint32_t check_input(const HandModel& hand, const ControllerConfig& config, bool needs_object,
                          const HandState& s, const ObjectState& o, double time,
                          double last_state_time) noexcept {
  std::uint32_t faults = 0;
  if (!s.q.allFinite() || !s.qd.allFinite() || !s.tension.allFinite() || !std::isfinite(s.time) ||
      !std::isfinite(time)) {
    faults |= kFaultNonFiniteState;
  } else {
    const double m = config.joint_margin;
    if ((s.q.array() < hand.lower_limits().array() - m).any() ||
        (s.q.array() > hand.upper_limits().array() + m).any() ||
        (s.qd.cwiseAbs().array() > config.max_joint_velocity).any() ||
        (s.tension.array() < -5.0).any() ||
        (s.tension.array() > config.max_tension_reading).any()) {
      faults |= kFaultStateOutOfRange;
    }
    if (time - s.time > config.stale_after || s.time < last_state_time) {
      faults |= kFaultStaleState;
    }
  }
  if (needs_object) {
    const double qn = o.quaternion.norm();
    // Stale object: older than stale_after and older than the last accepted state. A plant
    // publishes a tick's hand state before its object state, so the first state after a
    // pause longer than stale_after meets the object of the tick before the pause, which is
    // exactly as new as the last accepted state: not stale (issue 12: one SAFE tick after
    // every such pause undid the watchdog's ride-through). A tracker that stops while the
    // hand goes on is still refused stale_after later. last_state_time -1e300: none yet.
    const bool as_new_as_last = last_state_time > -1e299 && o.time >= last_state_time;
    if (!o.valid || !o.position.allFinite() || !o.quaternion.allFinite() ||
        !o.linear_velocity.allFinite() || !o.angular_velocity.allFinite() ||
        o.position.norm() > config.max_object_distance || std::abs(qn - 1.0) > 0.1 ||
        (time - o.time > config.stale_after && !as_new_as_last)) {
      faults |= kFaultObjectInvalid;
    }
  }
  return faults;
}

}  // namespace dexhand
