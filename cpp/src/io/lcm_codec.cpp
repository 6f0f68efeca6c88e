#include "dexhand/io/lcm_codec.hpp"

#include <cmath>
#include <cstring>

#include "dexhand_lcm/controller_stats_t.hpp"
#include "dexhand_lcm/grasp_status_t.hpp"
#include "dexhand_lcm/hand_command_t.hpp"
#include "dexhand_lcm/hand_state_t.hpp"
#include "dexhand_lcm/object_state_t.hpp"
#include "dexhand_lcm/predicted_constraint_state_t.hpp"
#include "dexhand_lcm/slip_event_t.hpp"
#include "dexhand_lcm/task_command_t.hpp"

namespace dexhand {

namespace {

// LCM encodes big-endian; the length fields are read before decoding so that a
// hostile length never makes the generated code allocate.
std::int32_t read_i32(const void* data, std::size_t offset) {
  const auto* b = static_cast<const std::uint8_t*>(data) + offset;
  const std::uint32_t v = (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) |
                          (std::uint32_t{b[2]} << 8) | std::uint32_t{b[3]};
  return static_cast<std::int32_t>(v);
}

// Reads LCM's big-endian fields in order without allocating; a read past the end
// marks the reader bad (the sizes are checked before, so that is a bug, not an input).
class BigEndianReader {
 public:
  BigEndianReader(const void* data, std::size_t size)
      : p_(static_cast<const std::uint8_t*>(data)), n_(size) {}
  std::uint64_t u64() {
    if (pos_ + 8 > n_) return bad();
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p_[pos_ + static_cast<std::size_t>(i)];
    pos_ += 8;
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  std::int32_t i32() {
    if (pos_ + 4 > n_) return static_cast<std::int32_t>(bad());
    const std::int32_t v = read_i32(p_, pos_);
    pos_ += 4;
    return v;
  }
  std::int8_t i8() {
    if (pos_ + 1 > n_) return static_cast<std::int8_t>(bad());
    return static_cast<std::int8_t>(p_[pos_++]);
  }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
  /// Every byte read, none past the end.
  bool done() const { return ok_ && pos_ == n_; }

 private:
  std::uint64_t bad() {
    ok_ = false;
    pos_ = n_;
    return 0;
  }
  const std::uint8_t* p_;
  std::size_t n_, pos_ = 0;
  bool ok_ = true;
};

template <typename Msg>
bool decode_exact(Msg& msg, const void* data, std::size_t size) {
  return msg.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

bool finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

template <typename Msg>
void encode_into(const Msg& msg, std::vector<std::uint8_t>& buf) {
  buf.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
}

void copy3(const Eigen::Vector3d& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

}  // namespace

const char* decode_status_name(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kMalformed: return "malformed";
    case DecodeStatus::kBadSize: return "bad size";
    case DecodeStatus::kNonFinite: return "non-finite";
    case DecodeStatus::kOutOfRange: return "out of range";
  }
  return "?";
}

DecodeStatus decode_hand_state(const void* data, std::size_t size, HandStateMessage& out) {
  if (size < 28) return DecodeStatus::kMalformed;
  if (read_i32(data, 24) != kNumJoints) return DecodeStatus::kBadSize;
  if (size < 288) return DecodeStatus::kMalformed;
  if (read_i32(data, 284) != kNumTendons) return DecodeStatus::kBadSize;
  if (size != kHandStateBytes) return DecodeStatus::kMalformed;
  // Read in place (the generated decode resizes its vectors: an allocation per message,
  // and this runs in the daemon's tick).
  BigEndianReader r(data, size);
  if (r.i64() != dexhand_lcm::hand_state_t::getHash()) return DecodeStatus::kMalformed;
  HandStateMessage m;
  m.utime = r.i64();
  m.state.seq = r.i64();
  r.i32();  // num_joints, checked above
  for (int i = 0; i < kNumJoints; ++i) m.state.q[i] = r.f64();
  for (int i = 0; i < kNumJoints; ++i) m.state.qd[i] = r.f64();
  r.i32();  // num_tendons, checked above
  for (int k = 0; k < kNumTendons; ++k) m.state.tension[k] = r.f64();
  if (!r.done()) return DecodeStatus::kMalformed;
  if (!m.state.q.allFinite() || !m.state.qd.allFinite() || !m.state.tension.allFinite()) {
    return DecodeStatus::kNonFinite;
  }
  m.state.time = 0.0;
  out = m;
  return DecodeStatus::kOk;
}

DecodeStatus decode_hand_command(const void* data, std::size_t size, HandCommandMessage& out) {
  constexpr std::size_t kTendonsAt = 8 + 8 + 8 + 8, kJointsAt = kTendonsAt + 4 + 8 * kNumTendons;
  if (size < kTendonsAt + 4) return DecodeStatus::kMalformed;
  if (read_i32(data, kTendonsAt) != kNumTendons) return DecodeStatus::kBadSize;
  if (size < kJointsAt + 4) return DecodeStatus::kMalformed;
  if (read_i32(data, kJointsAt) != kNumJoints) return DecodeStatus::kBadSize;
  if (size != kHandCommandBytes) return DecodeStatus::kMalformed;
  BigEndianReader r(data, size);
  if (r.i64() != dexhand_lcm::hand_command_t::getHash()) return DecodeStatus::kMalformed;
  HandCommandMessage m;
  m.utime = r.i64();
  m.command.seq = r.i64();
  m.command.state_seq = r.i64();
  r.i32();  // num_tendons, checked above
  for (int k = 0; k < kNumTendons; ++k) m.command.tension[k] = r.f64();
  r.i32();  // num_joints, checked above
  for (int j = 0; j < kNumJoints; ++j) m.command.joint_torque[j] = r.f64();
  const std::int8_t mode = r.i8();
  if (!r.done()) return DecodeStatus::kMalformed;
  if (mode < static_cast<std::int8_t>(Mode::kIdle) || mode > static_cast<std::int8_t>(Mode::kSafe)) {
    return DecodeStatus::kOutOfRange;
  }
  m.command.mode = static_cast<Mode>(mode);
  out = m;
  if (!m.command.tension.allFinite() || !m.command.joint_torque.allFinite()) return DecodeStatus::kNonFinite;
  return DecodeStatus::kOk;
}

DecodeStatus decode_object_state(const void* data, std::size_t size, ObjectStateMessage& out) {
  if (size != kObjectStateBytes) return DecodeStatus::kMalformed;
  dexhand_lcm::object_state_t m;
  if (!decode_exact(m, data, size)) return DecodeStatus::kMalformed;
  if (!finite(m.position, 3) || !finite(m.quaternion, 4) || !finite(m.linear_velocity, 3) ||
      !finite(m.angular_velocity, 3)) {
    return DecodeStatus::kNonFinite;
  }
  const double qn = std::sqrt(m.quaternion[0] * m.quaternion[0] + m.quaternion[1] * m.quaternion[1] +
                              m.quaternion[2] * m.quaternion[2] + m.quaternion[3] * m.quaternion[3]);
  if (m.valid && std::abs(qn - 1.0) > 0.1) return DecodeStatus::kOutOfRange;
  out.utime = m.utime;
  out.seq = m.seq;
  out.object.time = 0.0;
  out.object.valid = m.valid;
  out.object.position = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
  out.object.quaternion =
      Eigen::Vector4d(m.quaternion[0], m.quaternion[1], m.quaternion[2], m.quaternion[3]);
  out.object.linear_velocity =
      Eigen::Vector3d(m.linear_velocity[0], m.linear_velocity[1], m.linear_velocity[2]);
  out.object.angular_velocity =
      Eigen::Vector3d(m.angular_velocity[0], m.angular_velocity[1], m.angular_velocity[2]);
  return DecodeStatus::kOk;
}

DecodeStatus decode_task_command(const void* data, std::size_t size, TaskRequest& out) {
  constexpr std::size_t kFingersAt = 8 + 8 + 1 + 1 + 8 * (3 + 4 + 6 + 1);
  // After the finger arrays: thresholds, task_id, trajectory kind, vector, point,
  // amplitude, period, cycles, dwell, num_levels.
  constexpr std::size_t kTail = 16 + 8 + 1 + 8 * (3 + 3 + 2) + 4 + 8 + 4;
  if (size < kFingersAt + 4) return DecodeStatus::kMalformed;
  const std::int32_t nf = read_i32(data, kFingersAt);
  if (nf != 0 && nf != kNumFingers) return DecodeStatus::kBadSize;
  const std::size_t levels_at = kFingersAt + 4 + static_cast<std::size_t>(nf) * (1 + 3 * 24) + kTail;
  if (size < levels_at) return DecodeStatus::kMalformed;
  const std::int32_t nl = read_i32(data, levels_at - 4);
  if (nl < 0 || nl > kMaxTrajectoryLevels) return DecodeStatus::kBadSize;
  if (size != levels_at + static_cast<std::size_t>(nl) * 8) return DecodeStatus::kMalformed;
  // In place, in task_command_t's field order (the generated decode allocates its
  // vectors, and this runs in the daemon's tick).
  BigEndianReader r(data, size);
  if (r.i64() != dexhand_lcm::task_command_t::getHash()) return DecodeStatus::kMalformed;
  const std::int64_t utime = r.i64();
  const std::int8_t request = r.i8();
  const std::int8_t mode = r.i8();
  double position[3], quaternion[4], twist[6];
  for (double& v : position) v = r.f64();
  for (double& v : quaternion) v = r.f64();
  for (double& v : twist) v = r.f64();
  const double grip_force = r.f64();
  r.i32();  // num_fingers, checked above
  std::int8_t role[kNumFingers] = {0, 0, 0, 0};
  double selection[kNumFingers][3] = {}, tip[kNumFingers][3] = {}, force[kNumFingers][3] = {};
  for (int f = 0; f < nf; ++f) role[f] = r.i8();
  for (auto* block : {selection, tip, force}) {
    for (int f = 0; f < nf; ++f) {
      for (double& v : block[f]) v = r.f64();
    }
  }
  const double slip_threshold = r.f64();
  const double grasp_force_threshold = r.f64();
  const std::int64_t task_id = r.i64();
  const std::int8_t trajectory = r.i8();
  double vec[3], point[3];
  for (double& v : vec) v = r.f64();
  for (double& v : point) v = r.f64();
  const double amplitude = r.f64();
  const double period = r.f64();
  const std::int32_t cycles = r.i32();
  const double dwell = r.f64();
  r.i32();  // num_levels, checked above
  double levels[kMaxTrajectoryLevels];
  for (int k = 0; k < nl; ++k) levels[k] = r.f64();
  if (!r.done()) return DecodeStatus::kMalformed;
  if (!finite(position, 3) || !finite(quaternion, 4) || !finite(twist, 6) ||
      !std::isfinite(grip_force) || !std::isfinite(slip_threshold) ||
      !std::isfinite(grasp_force_threshold) || !finite(vec, 3) || !finite(point, 3) ||
      !std::isfinite(amplitude) || !std::isfinite(period) || !std::isfinite(dwell) ||
      !finite(levels, static_cast<std::size_t>(nl))) {
    return DecodeStatus::kNonFinite;
  }
  for (int f = 0; f < nf; ++f) {
    if (!finite(selection[f], 3) || !finite(tip[f], 3) || !finite(force[f], 3)) {
      return DecodeStatus::kNonFinite;
    }
  }
  if (request < 0 || request > 2 || mode < 0 || mode > 5 || grip_force < 0.0 ||
      slip_threshold < 0.0 || grasp_force_threshold < 0.0) {
    return DecodeStatus::kOutOfRange;
  }
  for (int f = 0; f < nf; ++f) {
    if (role[f] < 0 || role[f] > 5) return DecodeStatus::kOutOfRange;
    for (double s : selection[f]) {
      if (s < 0.0 || s > 1.0) return DecodeStatus::kOutOfRange;
    }
    for (double v : tip[f]) {
      if (std::fabs(v) > 1.0) return DecodeStatus::kOutOfRange;  // m from the palm
    }
    for (double v : force[f]) {
      if (std::fabs(v) > 200.0) return DecodeStatus::kOutOfRange;  // N, the f_max bound
    }
  }
  // The trajectory's parameters, as object_trajectory.hpp's constructors require them
  // (so that building one in the tick cannot throw), and within what the hand can reach.
  if (trajectory < 0 || trajectory > 3) return DecodeStatus::kOutOfRange;
  if (trajectory != TaskRequest::kNoTrajectory) {
    const double n = std::sqrt(vec[0] * vec[0] + vec[1] * vec[1] + vec[2] * vec[2]);
    const bool steps = trajectory == TaskRequest::kSteps;
    if (mode != static_cast<std::int8_t>(Mode::kManipulate) || !(n > 1e-9) ||
        !(period > 0.0 && period <= 3600.0) || dwell < 0.0 || dwell > 3600.0 ||
        std::fabs(amplitude) > (trajectory == TaskRequest::kTurnBackAndForth ? 3.2 : 0.1) ||
        (!steps && (cycles < 0 || cycles > 100000)) || (steps && nl == 0)) {
      return DecodeStatus::kOutOfRange;
    }
    for (double v : point) {
      if (std::fabs(v) > 1.0) return DecodeStatus::kOutOfRange;
    }
    for (int k = 0; k < nl; ++k) {
      if (std::fabs(levels[k]) > 0.1) return DecodeStatus::kOutOfRange;
    }
  }
  out.utime = utime;
  out.request = static_cast<TaskRequest::Request>(request);
  out.mode = static_cast<Mode>(mode);
  out.object_position = Eigen::Vector3d(position[0], position[1], position[2]);
  out.object_quaternion = Eigen::Vector4d(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
  for (int i = 0; i < 6; ++i) out.object_twist[i] = twist[i];
  out.grip_force = grip_force;
  out.num_fingers = nf;
  for (int f = 0; f < nf; ++f) {
    out.finger_role[f] = role[f];
    out.selection[f] = Eigen::Vector3d(selection[f][0], selection[f][1], selection[f][2]);
    out.finger_position[f] = Eigen::Vector3d(tip[f][0], tip[f][1], tip[f][2]);
    out.finger_force[f] = Eigen::Vector3d(force[f][0], force[f][1], force[f][2]);
  }
  out.slip_threshold = slip_threshold;
  out.grasp_force_threshold = grasp_force_threshold;
  out.task_id = task_id;
  out.trajectory = static_cast<TaskRequest::Trajectory>(trajectory);
  out.trajectory_vector = Eigen::Vector3d(vec[0], vec[1], vec[2]);
  out.trajectory_point = Eigen::Vector3d(point[0], point[1], point[2]);
  out.trajectory_amplitude = amplitude;
  out.trajectory_period = period;
  out.trajectory_cycles = cycles;
  out.trajectory_dwell = dwell;
  out.num_levels = nl;
  for (int k = 0; k < nl; ++k) out.levels[static_cast<std::size_t>(k)] = levels[k];
  return DecodeStatus::kOk;
}

struct MessageEncoder::Impl {
  dexhand_lcm::hand_command_t command;
  dexhand_lcm::grasp_status_t status;
  dexhand_lcm::slip_event_t slip;
  dexhand_lcm::controller_stats_t stats;
  dexhand_lcm::predicted_constraint_state_t prediction;
  dexhand_lcm::hand_state_t state;
  dexhand_lcm::object_state_t object;
  dexhand_lcm::task_command_t task;
  std::vector<std::uint8_t> buf;
  Impl() {
    buf.reserve(4096);
    command.num_tendons = kNumTendons;
    command.tendon_tension.resize(kNumTendons);
    command.num_joints = kNumJoints;
    command.joint_torque.resize(kNumJoints);
    status.num_contacts = kNumFingers;
    status.contacts.resize(kNumFingers);
    state.num_joints = kNumJoints;
    state.q.resize(kNumJoints);
    state.qd.resize(kNumJoints);
    state.num_tendons = kNumTendons;
    state.tendon_tension.resize(kNumTendons);
  }
};

MessageEncoder::MessageEncoder() : impl_(std::make_unique<Impl>()) {}
MessageEncoder::~MessageEncoder() = default;

const std::vector<std::uint8_t>& MessageEncoder::hand_command(const HandCommand& c,
                                                              std::int64_t utime) {
  auto& m = impl_->command;
  m.utime = utime;
  m.seq = c.seq;
  m.state_seq = c.state_seq;
  for (int k = 0; k < kNumTendons; ++k) m.tendon_tension[static_cast<std::size_t>(k)] = c.tension[k];
  for (int j = 0; j < kNumJoints; ++j) m.joint_torque[static_cast<std::size_t>(j)] = c.joint_torque[j];
  m.mode = static_cast<std::int8_t>(c.mode);
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::grasp_status(const ControllerStatus& s, Mode mode,
                                                              std::int64_t utime,
                                                              const GraspStatusExtras& x) {
  auto& m = impl_->status;
  m.utime = utime;
  m.mode = static_cast<std::int8_t>(mode);
  for (int f = 0; f < kNumFingers; ++f) {
    auto& c = m.contacts[static_cast<std::size_t>(f)];
    const auto& in = s.contacts[static_cast<std::size_t>(f)];
    c.finger = static_cast<std::int8_t>(f);
    c.in_contact = in.in_contact;
    copy3(in.point, c.point);
    copy3(in.normal, c.normal);
    copy3(in.force, c.force);
    c.slip_ratio = in.slip_ratio;
  }
  m.grip_force = s.grip;
  copy3(s.position_error, m.object_position_error);
  copy3(s.rotation_error, m.object_orientation_error);
  m.qp_status = s.qp_status;
  m.qp_feasible = s.qp_feasible;
  m.qp_iterations = s.qp_iterations;
  m.state_seq = x.state_seq;
  m.num_grasp_contacts = s.num_contacts;
  m.task_id = x.task_id;
  m.task_result = x.task_result;
  m.trajectory = x.trajectory;
  m.trajectory_start_seq = x.trajectory_start_seq;
  copy3(x.trajectory_base_position, m.trajectory_base_position);
  for (int i = 0; i < 4; ++i) m.trajectory_base_quaternion[i] = x.trajectory_base_quaternion[i];
  m.slip_firings = s.slip_firings;
  m.qp_failures = s.qp_failures;
  m.safe_ticks = s.safe_ticks;
  m.rejected_inputs = s.rejected_inputs;
  m.saturated_ticks = x.saturated_ticks;
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::slip_event(const SlipEvent& e, std::int64_t utime) {
  auto& m = impl_->slip;
  m.utime = utime;
  m.finger = static_cast<std::int8_t>(e.finger);
  m.ratio = e.ratio;
  m.threshold = e.threshold;
  m.action = static_cast<std::int8_t>(e.action);
  m.grip_before = e.grip_before;
  m.grip_after = e.grip_after;
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::predicted_constraint_state(
    const slip::GraspSnapshot& snapshot, const slip::GraspPrediction& p,
    const slip::PredictionSettings& settings, std::int64_t utime, const PredictionCounters& counters) {
  auto& m = impl_->prediction;
  m.utime = utime;
  m.state_seq = snapshot.state_seq;
  m.snapshot_utime = snapshot.utime;
  m.mode = snapshot.mode;
  m.grip = snapshot.grip;
  m.status = static_cast<std::int8_t>(p.status);
  m.error = p.error.substr(0, 400);
  const int n = p.status == slip::GraspPrediction::Status::kAnalysed ? p.num_contacts : 0;
  m.num_contacts = n;
  m.finger.assign(static_cast<std::size_t>(n), 0);
  m.predicted.assign(static_cast<std::size_t>(n), 0);
  m.point.assign(static_cast<std::size_t>(n), std::vector<double>(3, 0.0));
  m.normal.assign(static_cast<std::size_t>(n), std::vector<double>(3, 0.0));
  m.normal_force.assign(static_cast<std::size_t>(n), 0.0);
  m.beta.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    m.finger[k] = static_cast<std::int8_t>(p.finger[k]);
    m.predicted[k] = static_cast<std::int8_t>(p.types[k]);
    for (int j = 0; j < 3; ++j) {
      m.point[k][static_cast<std::size_t>(j)] = p.point[k](j);
      m.normal[k][static_cast<std::size_t>(j)] = p.normal[k](j);
    }
    m.normal_force[k] = p.normal_force[k];
    m.beta[k] = p.beta[k];
  }
  m.predicted_code = p.code;
  m.outcome = static_cast<std::int8_t>(p.outcome);
  m.finite_blocked = p.finite_blocked;
  m.narrowed = p.narrowed;
  for (int j = 0; j < 6; ++j) {
    m.twist[j] = p.twist(j);
    m.load[j] = p.load(j);
  }
  m.pinch_frame = p.pinch_frame;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.frame_axes[3 * r + c] = p.frame_axes(r, c);
    m.frame_origin[r] = p.frame_origin(r);
    m.gravity[r] = snapshot.gravity(r);
    m.com[r] = snapshot.com(r);
  }
  m.mu = settings.mu;
  m.stiffness[0] = settings.tangential_stiffness;
  m.stiffness[1] = settings.normal_stiffness;
  m.stiffness[2] = settings.twist_stiffness;
  m.finite_step = settings.finite_step;
  m.mass = snapshot.mass;
  m.analysed = counters.analysed;
  m.failed = counters.failed;
  m.no_grasp = counters.no_grasp;
  m.analysis_us = counters.analysis_us;
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::controller_stats(const ControllerStatsSample& s) {
  auto& m = impl_->stats;
  m.utime = s.utime;
  m.ticks = s.ticks;
  m.overruns = s.overruns;
  m.deadline_misses = s.deadline_misses;
  m.late_ticks = s.late_ticks;
  m.host_stalls = s.host_stalls;
  m.compute_p50_us = s.compute_p50_us;
  m.compute_p99_us = s.compute_p99_us;
  m.compute_max_us = s.compute_max_us;
  m.wakeup_p50_us = s.wakeup_p50_us;
  m.wakeup_p99_us = s.wakeup_p99_us;
  m.wakeup_max_us = s.wakeup_max_us;
  m.rejected_inputs = s.rejected_inputs;
  m.rejected_malformed = s.rejected_malformed;
  m.rejected_bad_size = s.rejected_bad_size;
  m.rejected_non_finite = s.rejected_non_finite;
  m.rejected_out_of_range = s.rejected_out_of_range;
  m.rejected_out_of_order = s.rejected_out_of_order;
  m.rejected_by_controller = s.rejected_by_controller;
  m.limit_violations = s.limit_violations;
  m.rejected_datagrams = s.rejected_datagrams;
  m.tasks_dropped = s.tasks_dropped;
  m.skipped_states = s.skipped_states;
  m.watchdog_state = s.watchdog_state;
  m.realtime_missing = s.realtime_missing;
  m.watchdog_trips = s.watchdog_trips;
  m.ride_throughs = s.ride_throughs;
  m.ride_through_max_us = s.ride_through_max_us;
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::hand_state(const HandState& s, std::int64_t utime) {
  auto& m = impl_->state;
  m.utime = utime;
  m.seq = s.seq;
  for (int j = 0; j < kNumJoints; ++j) {
    m.q[static_cast<std::size_t>(j)] = s.q[j];
    m.qd[static_cast<std::size_t>(j)] = s.qd[j];
  }
  for (int k = 0; k < kNumTendons; ++k) m.tendon_tension[static_cast<std::size_t>(k)] = s.tension[k];
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::object_state(const ObjectState& o, std::int64_t seq,
                                                              std::int64_t utime) {
  auto& m = impl_->object;
  m.utime = utime;
  m.seq = seq;
  m.valid = o.valid;
  for (int i = 0; i < 3; ++i) {
    m.position[i] = o.position[i];
    m.linear_velocity[i] = o.linear_velocity[i];
    m.angular_velocity[i] = o.angular_velocity[i];
  }
  for (int i = 0; i < 4; ++i) m.quaternion[i] = o.quaternion[i];
  encode_into(m, impl_->buf);
  return impl_->buf;
}

const std::vector<std::uint8_t>& MessageEncoder::task_command(const TaskRequest& t) {
  auto& m = impl_->task;
  m.utime = t.utime;
  m.request = static_cast<std::int8_t>(t.request);
  m.mode = static_cast<std::int8_t>(t.mode);
  for (int i = 0; i < 3; ++i) m.object_position[i] = t.object_position[i];
  for (int i = 0; i < 4; ++i) m.object_quaternion[i] = t.object_quaternion[i];
  for (int i = 0; i < 6; ++i) m.object_twist[i] = t.object_twist[i];
  m.grip_force = t.grip_force;
  m.num_fingers = t.num_fingers;
  m.finger_role.assign(t.finger_role.begin(), t.finger_role.begin() + t.num_fingers);
  m.selection.clear();
  for (int f = 0; f < t.num_fingers; ++f) {
    m.selection.push_back({t.selection[f][0], t.selection[f][1], t.selection[f][2]});
  }
  m.finger_position.clear();
  m.finger_force.clear();
  for (int f = 0; f < t.num_fingers; ++f) {
    const auto& p = t.finger_position[f];
    const auto& fo = t.finger_force[f];
    m.finger_position.push_back({p[0], p[1], p[2]});
    m.finger_force.push_back({fo[0], fo[1], fo[2]});
  }
  m.slip_threshold = t.slip_threshold;
  m.grasp_force_threshold = t.grasp_force_threshold;
  m.task_id = t.task_id;
  m.trajectory = static_cast<std::int8_t>(t.trajectory);
  copy3(t.trajectory_vector, m.trajectory_vector);
  copy3(t.trajectory_point, m.trajectory_point);
  m.trajectory_amplitude = t.trajectory_amplitude;
  m.trajectory_period = t.trajectory_period;
  m.trajectory_cycles = t.trajectory_cycles;
  m.trajectory_dwell = t.trajectory_dwell;
  m.num_levels = t.num_levels;
  m.levels.assign(t.levels.begin(), t.levels.begin() + t.num_levels);
  encode_into(m, impl_->buf);
  return impl_->buf;
}

}  // namespace dexhand
