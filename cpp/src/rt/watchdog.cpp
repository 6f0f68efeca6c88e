#include "dexhand/rt/watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dexhand {

void WatchdogConfig::validate() const {
  if (!(std::isfinite(timeout) && timeout >= 0.002 && timeout <= 1.0)) {
    std::ostringstream s;
    s << "watchdog.timeout = " << timeout << " is out of range (allowed: 0.002 .. 1 s)";
    throw std::invalid_argument(s.str());
  }
  if (!(std::isfinite(resume_within) && resume_within >= timeout && resume_within <= 60.0)) {
    std::ostringstream s;
    s << "watchdog.resume_within = " << resume_within
      << " is out of range (allowed: watchdog.timeout .. 60 s)";
    throw std::invalid_argument(s.str());
  }
  if (!(std::isfinite(ride_through) && ride_through >= 0.0 && ride_through <= 0.5)) {
    std::ostringstream s;
    s << "watchdog.ride_through = " << ride_through << " is out of range (allowed: 0 .. 0.5 s)";
    throw std::invalid_argument(s.str());
  }
  if (timeout + ride_through > resume_within) {
    std::ostringstream s;
    s << "watchdog.ride_through = " << ride_through << ": watchdog.timeout + ride_through = "
      << timeout + ride_through << " s exceeds watchdog.resume_within = " << resume_within
      << " s (allowed: ride_through <= resume_within - timeout)";
    throw std::invalid_argument(s.str());
  }
}

Watchdog::Watchdog(const WatchdogConfig& config)
    : config_(config),
      timeout_ns_(static_cast<std::int64_t>(config.timeout * 1e9)),
      resume_ns_(static_cast<std::int64_t>(config.resume_within * 1e9)),
      ride_ns_(static_cast<std::int64_t>(config.ride_through * 1e9)) {
  config_.validate();
}

Watchdog::State Watchdog::state() const noexcept {
  if (estop_) return State::kEstop;
  if (riding_) return State::kRidingThrough;
  return stale_ ? State::kStale : State::kOk;
}

Watchdog::Action Watchdog::update(std::int64_t now_ns, std::int64_t lateness_ns,
                                  bool fresh_state, bool may_ride) noexcept {
  if (lateness_ns >= timeout_ns_) {
    // The daemon itself did not run for as long as the timeout: the host stalled. The
    // hand's driver could not send either; give it a timeout from now.
    ++host_stalls_;
    grace_from_ns_ = now_ns;
  }
  if (fresh_state) {
    const std::int64_t gap = now_ns - last_state_ns_;
    const bool was_stale = stale_;
    const bool first = !ever_;
    const bool was_riding = riding_;
    last_state_ns_ = now_ns;
    ever_ = true;
    stale_ = false;
    riding_ = false;
    if (was_riding) {
      ++ride_throughs_;
      ride_through_max_ = std::max(ride_through_max_, static_cast<double>(gap) * 1e-9);
      return Action::kNone;  // the task never stopped
    }
    if (first) {
      last_gap_ = 0.0;
      return Action::kNone;  // nothing was interrupted: a task sent before stands
    }
    if (was_stale) {
      last_gap_ = static_cast<double>(gap) * 1e-9;
      if (gap < resume_ns_) {
        ++resumes_;
        return Action::kResume;
      }
      return Action::kIdle;
    }
    return Action::kNone;
  }
  // The window is measured from the last fresh state (or the end of a host stall) and
  // nothing else: no input other than a valid HAND_STATE taken by the daemon (a forged or
  // out-of-range one is refused before it gets here) extends it.
  const std::int64_t silent = now_ns - std::max(last_state_ns_, grace_from_ns_);
  if (!stale_ && silent > timeout_ns_) {
    if (!riding_ && may_ride && silent <= timeout_ns_ + ride_ns_) {
      riding_ = true;
      return Action::kRideThrough;
    }
    if (riding_ && silent <= timeout_ns_ + ride_ns_) return Action::kNone;
    riding_ = false;
    stale_ = true;
    ++trips_;
    return Action::kTrip;
  }
  return Action::kNone;
}

}  // namespace dexhand
