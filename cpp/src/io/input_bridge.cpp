#include "dexhand/io/input_bridge.hpp"

#include "dexhand/rt/periodic_loop.hpp"

namespace dexhand {

StateLimits StateLimits::from(const HandModel& hand, const ControllerConfig& config) {
  StateLimits l;
  l.enabled = true;
  l.lower = hand.lower_limits().array() - config.joint_margin;
  l.upper = hand.upper_limits().array() + config.joint_margin;
  l.max_joint_velocity = config.max_joint_velocity;
  l.max_tension = config.max_tension_reading;
  return l;
}

bool StateLimits::admits(const HandState& s) const noexcept {
  if (!enabled) return true;
  return !((s.q.array() < lower.array()).any() || (s.q.array() > upper.array()).any() ||
           (s.qd.cwiseAbs().array() > max_joint_velocity).any() ||
           (s.tension.array() < min_tension).any() || (s.tension.array() > max_tension).any());
}

InputBridge::InputBridge(MessageTransport& transport, const InputChannels& channels,
                         std::int64_t restart_after_ns, const StateLimits& limits)
    : InputBridge(transport, channels, OrderRules{restart_after_ns}, limits) {}

InputBridge::InputBridge(MessageTransport& transport, const InputChannels& channels,
                         const OrderRules& rules, const StateLimits& limits)
    : transport_(transport), rules_(rules), limits_(limits) {
  transport_.subscribe(channels.hand_state,
                       [this](const void* d, std::size_t n) { on_hand_state(d, n); });
  transport_.subscribe(channels.object_state,
                       [this](const void* d, std::size_t n) { on_object_state(d, n); });
  transport_.subscribe(channels.task_command,
                       [this](const void* d, std::size_t n) { on_task_command(d, n); });
}

bool InputBridge::count(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return true;
    case DecodeStatus::kMalformed: ++counters_.malformed; break;
    case DecodeStatus::kBadSize: ++counters_.bad_size; break;
    case DecodeStatus::kNonFinite: ++counters_.non_finite; break;
    case DecodeStatus::kOutOfRange: ++counters_.out_of_range; break;
  }
  return false;
}

namespace {
// a - b, clamped to the int64 range: a forged seq or utime near either end must not wrap
std::int64_t saturating_difference(std::int64_t a, std::int64_t b) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(a, b, &d)) return a < b ? INT64_MIN : INT64_MAX;
  return d;
}
}  // namespace

bool InputBridge::in_order(Order& o, std::int64_t seq, std::int64_t utime, std::int64_t now_ns) {
  if (o.any) {
    const std::int64_t dseq = saturating_difference(seq, o.seq);
    const std::int64_t dutime = saturating_difference(utime, o.utime);
    const bool back = dseq <= 0 || dutime < 0;
    const bool jump = dseq > rules_.max_seq_jump || dutime > rules_.max_utime_jump_us;
    if (back || jump) {
      const std::int64_t silent_ns = now_ns - o.received_ns;
      if (silent_ns < rules_.restart_after_ns) {
        ++counters_.out_of_order;
        if (jump && !back) ++counters_.seq_jumps;
        return false;
      }
      // What a restarted source sends (OrderRules, input_bridge.hpp): its seq from the
      // start, or its utime on from where it stopped by at most the silence (+ the jump).
      const bool from_start = seq >= 0 && seq <= rules_.max_seq_jump;
      const bool utime_goes_on =
          dutime >= 0 && dutime <= rules_.max_utime_jump_us + silent_ns / 1000;
      if (!from_start && !utime_goes_on) {
        ++counters_.out_of_order;
        ++counters_.restarts_refused;
        if (jump && !back) ++counters_.seq_jumps;
        return false;
      }
      ++counters_.source_restarts;
    }
  }
  o.any = true;
  o.seq = seq;
  o.utime = utime;
  o.received_ns = now_ns;
  return true;
}

void InputBridge::on_hand_state(const void* data, std::size_t size) {
  const std::int64_t now = monotonic_ns();
  if (!count(decode_hand_state(data, size, hs_.message))) return;
  if (!limits_.admits(hs_.message.state)) {
    ++counters_.out_of_range;  // before the order: it cannot move the source's seq
    return;
  }
  if (!in_order(hand_order_, hs_.message.state.seq, hs_.message.utime, now)) return;
  hs_.received_ns = now;
  hs_.kernel_realtime_ns = transport_.last_receive_realtime_ns();
  ++counters_.hand_states;
  hand_state_.write_from_producer(hs_);
  state_signal_.notify();
}

void InputBridge::on_object_state(const void* data, std::size_t size) {
  const std::int64_t now = monotonic_ns();
  if (!count(decode_object_state(data, size, os_.message))) return;
  if (!in_order(object_order_, os_.message.seq, os_.message.utime, now)) return;
  os_.received_ns = now;
  ++counters_.object_states;
  object_state_.write_from_producer(os_);
}

void InputBridge::on_task_command(const void* data, std::size_t size) {
  TaskRequest task;
  if (!count(decode_task_command(data, size, task))) return;
  ++counters_.tasks;
  last_task_utime_ = task.utime;
  if (!tasks_.push(task)) ++counters_.tasks_dropped;
}

}  // namespace dexhand
