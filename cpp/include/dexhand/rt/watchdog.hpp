#pragma once
/// \file
/// Watchdog: decides each tick whether the hand's state is fresh, telling a lost hand
/// from a stall of the whole host. The daemon calls update() once per tick with the
/// monotonic times; it owns no clock and does no I/O, so the logic is tested offline.
///
/// - No fresh state for longer than timeout while the daemon itself ran on time ->
///   kStale (the daemon sends the safe command), unless the daemon may ride through:
///   then the watchdog is riding through (kRidingThrough; the daemon keeps sending its last
///   good command, unchanged) until timeout + ride_through, and trips only then. A state
///   within that window ends the ride-through (counted, with its length) without a trip.
/// - A tick that woke late by timeout or more is a host stall: counted, and the state
///   gets a fresh timeout from the end of the stall (the hand's driver stalled too).
/// - The first state ever ends the initial kStale with kNone (a task sent before stands).
/// - When state returns after kStale: resume the interrupted task if the gap was shorter
///   than resume_within, else go idle.
/// - estop() latches kEstop until reset() (TASK_COMMAND ESTOP / RESET).

#include <cstdint>

namespace dexhand {

struct WatchdogConfig {
  double timeout = 0.02;        ///< s without a fresh HAND_STATE before SAFE
  double resume_within = 0.2;   ///< s: a shorter gap resumes the task, a longer one idles
  /// s after the timeout that the last good command is held before SAFE (0: SAFE at the
  /// timeout). Bounded: timeout + ride_through <= resume_within and ride_through <= 0.5 s.
  /// Why: on a late packet a hand driver keeps applying its last set-point until its own
  /// command timeout (the simulated hand's: 250 ms, sim/lcm_hand_host.hpp), so holding the
  /// last command is what the hand does anyway; sending the pretension instead drops the
  /// grip for the stall, which is how issue 12's soak lost the block (this VM stalls the
  /// simulator by ~100 ms, up to ~190 ms). DESIGN.md's rule is kept: no stale state is
  /// stepped (the command held was computed from a fresh, checked state), and stale past
  /// the window still goes SAFE. Why 150 ms: above the ~100 ms stalls measured, below
  /// resume_within (200 ms) minus the timeout, so a gap that ends in IDLE was SAFE first.
  double ride_through = 0.15;
  /// \throws std::invalid_argument naming the key and its range.
  void validate() const;
};

class Watchdog {
 public:
  /// Numbers as in controller_stats_t.WATCHDOG_*.
  enum class State : std::int8_t { kOk = 0, kStale = 1, kEstop = 2, kRidingThrough = 3 };
  /// What the daemon must do after this tick's update().
  enum class Action : std::int8_t {
    kNone = 0,    ///< carry on (kOk: control; kStale / kEstop: keep the safe command)
    kTrip = 1,    ///< the state went stale: send the safe command from now on
    kResume = 2,  ///< the state came back after a short gap: resume the task
    kIdle = 3,    ///< the state came back after a long gap: go idle
    kRideThrough = 4,  ///< the timeout passed and the daemon may ride through: hold the
                       ///< last good command (it is repeated) until the window ends
  };

  explicit Watchdog(const WatchdogConfig& config = {});

  /// \param now_ns      this tick's wake-up time (monotonic ns)
  /// \param lateness_ns how late this tick woke past its deadline (ns)
  /// \param fresh_state a new HAND_STATE was taken this tick
  /// \param may_ride    the daemon's last command is one it may hold through a gap (a
  ///                    good command stepped from a valid state); false: trip at timeout
  /// @note Real-time safe: no allocation, no locks, no I/O.
  Action update(std::int64_t now_ns, std::int64_t lateness_ns, bool fresh_state,
                bool may_ride = false) noexcept;

  void estop() noexcept { estop_ = true; }
  /// Leave kEstop; the state freshness decides kOk or kStale from the next tick.
  void reset() noexcept { estop_ = false; }

  State state() const noexcept;
  bool stale() const noexcept { return stale_; }
  bool riding_through() const noexcept { return riding_; }
  std::int64_t trips() const noexcept { return trips_; }
  std::int64_t host_stalls() const noexcept { return host_stalls_; }
  std::int64_t resumes() const noexcept { return resumes_; }
  /// Gaps ridden through: a fresh state came within timeout + ride_through (no trip).
  std::int64_t ride_throughs() const noexcept { return ride_throughs_; }
  /// The longest gap (s) ridden through (from the last state to the state that ended it).
  double ride_through_max() const noexcept { return ride_through_max_; }
  /// The gap (s) that ended the last kStale period.
  double last_gap() const noexcept { return last_gap_; }
  const WatchdogConfig& config() const noexcept { return config_; }

 private:
  WatchdogConfig config_;
  std::int64_t timeout_ns_;
  std::int64_t resume_ns_;
  std::int64_t ride_ns_;
  bool stale_ = true;          // no state yet
  bool ever_ = false;          // a state has been seen
  bool estop_ = false;
  bool riding_ = false;        // past the timeout, holding the last command
  std::int64_t last_state_ns_ = 0;   // when the last fresh state was taken
  std::int64_t grace_from_ns_ = 0;   // end of the last host stall
  std::int64_t trips_ = 0, host_stalls_ = 0, resumes_ = 0, ride_throughs_ = 0;
  double last_gap_ = 0.0, ride_through_max_ = 0.0;
};

}  // namespace dexhand
