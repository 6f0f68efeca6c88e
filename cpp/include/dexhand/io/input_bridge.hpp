#pragma once
/// \file
/// InputBridge: the daemon's receiving side. On the LCM thread it decodes HAND_STATE,
/// OBJECT_STATE and TASK_COMMAND (lcm_codec checks), drops what is malformed, stale or
/// out of order, stamps the receive time, and hands the newest state to the 1 kHz loop
/// through lock-free boxes. A refused input changes nothing but a counter: the loop goes on
/// with the last good state until the watchdog's timeout.
///
/// Order rules (per source: HAND_STATE, OBJECT_STATE):
///  - seq must grow and utime must not go back;
///  - seq may not jump ahead by more than max_seq_jump, nor utime by more than
///    max_utime_jump_us (a forged state with a huge seq would otherwise lock the real
///    source out: every later real state would read as out of order);
///  - a source that was silent for restart_after and comes back breaking either rule
///    counts as restarted only when the state it comes back with is one a restarted
///    source sends: seq counting from the start (0 <= seq <= max_seq_jump), or utime
///    going on from the last accepted one by no more than the silence plus
///    max_utime_jump_us (utime is the measurement's clock, which a restart does not set
///    back). A state that is neither (a replayed log's: a past utime and a seq from
///    mid-run; a forged one: far ahead) is refused however long the silence, and counted
///    in restarts_refused. Why both: a replay is what a lab sends by accident
///    (lcm-logplayer on the hand's URL); before, one back-stepped or replayed state after
///    a silence of restart_after was taken as a restart, and the real stream was then
///    refused as out of order until restart_after had passed again.
/// The daemon sets restart_after to watchdog.resume_within, not the timeout: a gap the
/// watchdog resumes a task from (this VM stalls a live simulator by up to ~190 ms) is one
/// in which only the same stream's continuation is accepted, so a grasp never resumes on
/// another source's states; after a longer gap the daemon is IDLE (except after a stall
/// of the whole host, which the watchdog forgives, rt/watchdog.hpp).
/// A HAND_STATE is also checked against StateLimits (the controller's own input ranges)
/// before it counts for the order, so an out-of-range state cannot move the order either.

#include <atomic>
#include <cstdint>
#include <string>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/io/lcm_codec.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/io/message_transport.hpp"
#include "dexhand/rt/latest_value.hpp"
#include "dexhand/rt/spsc_ring.hpp"
#include "dexhand/rt/wakeup_signal.hpp"

namespace dexhand {

struct InputChannels {
  std::string hand_state = "HAND_STATE";
  std::string object_state = "OBJECT_STATE";
  std::string task_command = "TASK_COMMAND";
};

/// A decoded input with the monotonic time (ns) it was received at.
struct StampedHandState {
  HandStateMessage message;
  std::int64_t received_ns = 0;
  /// The kernel's receive time (CLOCK_REALTIME, ns) when the transport knows it, else 0.
  std::int64_t kernel_realtime_ns = 0;
};
struct StampedObjectState {
  ObjectStateMessage message;
  std::int64_t received_ns = 0;
};

/// The HAND_STATE ranges the bridge refuses outside of (GraspController::check_input's
/// state ranges, from the hand and ControllerConfig); empty limits check nothing.
struct StateLimits {
  bool enabled = false;
  JointVector lower = JointVector::Zero(), upper = JointVector::Zero();  ///< rad, with margin
  double max_joint_velocity = 0.0;                                       ///< rad/s
  double min_tension = -5.0, max_tension = 0.0;                          ///< N
  /// From the hand's joint limits widened by config.joint_margin, and config's ranges.
  static StateLimits from(const HandModel& hand, const ControllerConfig& config);
  bool admits(const HandState& s) const noexcept;
};

struct OrderRules {
  std::int64_t restart_after_ns = 100'000'000;  ///< silence after which a source may restart
  ///< (the daemon: watchdog.resume_within)
  std::int64_t max_seq_jump = 1000;             ///< seq may grow by at most this at once
  std::int64_t max_utime_jump_us = 1'000'000;   ///< utime may grow by at most this at once
};

/// Counters of the inputs (read from any thread).
struct InputCounters {
  std::atomic<std::int64_t> hand_states{0}, object_states{0}, tasks{0};
  std::atomic<std::int64_t> malformed{0}, bad_size{0}, non_finite{0}, out_of_range{0};
  std::atomic<std::int64_t> out_of_order{0};      ///< seq not above the last, or utime back
  std::atomic<std::int64_t> seq_jumps{0};         ///< seq or utime far ahead (part of out_of_order)
  std::atomic<std::int64_t> source_restarts{0};   ///< a silent source restarted (OrderRules)
  /// A silent source came back neither from the start nor at a consistent utime (a replay
  /// or a forgery): refused (part of out_of_order).
  std::atomic<std::int64_t> restarts_refused{0};
  std::atomic<std::int64_t> tasks_dropped{0};     ///< task ring full
  /// Every input refused (malformed + bad size + non-finite + out of range + out of order).
  std::int64_t rejected() const {
    return malformed.load() + bad_size.load() + non_finite.load() + out_of_range.load() +
           out_of_order.load();
  }
};

class InputBridge {
 public:
  /// Subscribes the channels on \p transport (which must outlive the bridge).
  /// \param restart_after_ns a source silent this long may restart its seq from anywhere.
  InputBridge(MessageTransport& transport, const InputChannels& channels,
              std::int64_t restart_after_ns = 100'000'000, const StateLimits& limits = {});
  InputBridge(MessageTransport& transport, const InputChannels& channels, const OrderRules& rules,
              const StateLimits& limits = {});

  /// The LCM thread: wait up to \p timeout_ms and dispatch. \return as MessageTransport.
  int handle(int timeout_ms) { return transport_.handle(timeout_ms); }
  /// The loop itself, when the transport allows it (MessageTransport::handle_ready):
  /// dispatch up to \p max_messages queued messages without waiting.
  /// @note Real-time safe on udpm: the handlers decode in place and write lock-free boxes.
  int handle_ready(int max_messages) noexcept { return transport_.handle_ready(max_messages); }

  // The loop's side (single consumer each).
  LatestValue<StampedHandState>& hand_state() { return hand_state_; }
  LatestValue<StampedObjectState>& object_state() { return object_state_; }
  SpscRing<TaskRequest, 64>& tasks() { return tasks_; }
  /// Notified after every accepted HAND_STATE (the loop may wait on it).
  WakeupSignal& state_signal() { return state_signal_; }

  const InputCounters& counters() const { return counters_; }
  /// States the loop never saw because a newer one replaced them.
  std::int64_t skipped_states() const { return hand_state_.overwritten(); }

  // The handlers (public for tests that feed bytes without a transport).
  void on_hand_state(const void* data, std::size_t size);
  void on_object_state(const void* data, std::size_t size);
  void on_task_command(const void* data, std::size_t size);

 private:
  bool count(DecodeStatus status);
  struct Order {
    std::int64_t seq = -1, utime = -1, received_ns = 0;
    bool any = false;
  };
  bool in_order(Order& order, std::int64_t seq, std::int64_t utime, std::int64_t now_ns);

  MessageTransport& transport_;
  OrderRules rules_;
  StateLimits limits_;
  InputCounters counters_;
  LatestValue<StampedHandState> hand_state_;
  LatestValue<StampedObjectState> object_state_;
  SpscRing<TaskRequest, 64> tasks_;
  WakeupSignal state_signal_;
  Order hand_order_, object_order_;
  std::int64_t last_task_utime_ = -1;
  StampedHandState hs_;
  StampedObjectState os_;
};

}  // namespace dexhand
