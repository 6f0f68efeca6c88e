#pragma once
/// \file
/// The translation between the dexhand_lcm messages (DESIGN.md, lcm_types/) and the
/// controller's values, with the checks every input passes before it may reach the
/// loop: exact size (num_joints 16, num_tendons 32, num_fingers 4, read before decoding
/// so a hostile length never allocates), the type's fingerprint, finite values and
/// enumerations in range. Ordering (seq, utime) is the InputBridge's job.
///
/// With the daemon's direct I/O the tick itself decodes the inputs and encodes
/// HAND_COMMAND: decode_hand_state and decode_task_command read in place (the generated
/// decode allocates its vectors), decode_object_state's type has fixed arrays, and a
/// MessageEncoder allocates only for the first message of each type.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/slip/grasp_prediction.hpp"

namespace dexhand {

/// Why an input was refused.
enum class DecodeStatus : std::int8_t {
  kOk = 0,
  kMalformed = 1,   ///< wrong fingerprint, truncated or trailing bytes
  kBadSize = 2,     ///< num_joints / num_tendons / num_fingers not the hand's
  kNonFinite = 3,   ///< NaN or Inf in a value
  kOutOfRange = 4,  ///< an enumeration, quaternion or threshold out of its range
};
const char* decode_status_name(DecodeStatus status);

/// HAND_STATE as decoded: the state plus the message's stamps.
struct HandStateMessage {
  std::int64_t utime = 0;
  HandState state;  ///< state.time is left 0; the daemon stamps its own clock
};

/// OBJECT_STATE as decoded.
struct ObjectStateMessage {
  std::int64_t utime = 0;
  std::int64_t seq = 0;
  ObjectState object;
};

/// HAND_COMMAND as decoded (what a hand driver receives: the simulated hand's C++ host).
struct HandCommandMessage {
  std::int64_t utime = 0;
  HandCommand command;  ///< command.time is left 0
};

/// TASK_COMMAND as decoded (numbers as in task_command_t). Fixed size: the tick decodes it
/// in place (levels at most kMaxTrajectoryLevels, task_command_t.MAX_LEVELS).
constexpr int kMaxTrajectoryLevels = 100;
struct TaskRequest {
  enum Request : std::int8_t { kMode = 0, kEstop = 1, kReset = 2 };
  /// task_command_t.TRAJECTORY_*.
  enum Trajectory : std::int8_t { kNoTrajectory = 0, kThereAndBack = 1, kTurnBackAndForth = 2, kSteps = 3 };
  std::int64_t utime = 0;
  Request request = kMode;
  Mode mode = Mode::kIdle;
  Eigen::Vector3d object_position = Eigen::Vector3d::Zero();
  Eigen::Vector4d object_quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  ///< 0 = keep
  Eigen::Matrix<double, 6, 1> object_twist = Eigen::Matrix<double, 6, 1>::Zero();
  double grip_force = 0.0;             ///< N; 0 = keep
  int num_fingers = 0;                 ///< 0 (no roles) or 4
  std::array<std::int8_t, kNumFingers> finger_role{};
  // Zeros spelled out: `{}` default-constructs Eigen vectors, which leaves them
  // uninitialised (a task encoded from a default TaskRequest carried stack garbage, now and
  // then a NaN that the decoder refused: test_input_bridge's ObjectAndTaskRoundTrip flaked).
  std::array<Eigen::Vector3d, kNumFingers> selection = zero_per_finger<Eigen::Vector3d>();
  std::array<Eigen::Vector3d, kNumFingers> finger_position = zero_per_finger<Eigen::Vector3d>();  ///< HYBRID, palm frame (m)
  std::array<Eigen::Vector3d, kNumFingers> finger_force = zero_per_finger<Eigen::Vector3d>();     ///< HYBRID, task frame (N)
  double slip_threshold = 0.0;         ///< 0 = keep
  double grasp_force_threshold = 0.0;  ///< N; 0 = keep
  std::int64_t task_id = 0;            ///< echoed in GRASP_STATUS once applied
  // MANIPULATE's trajectory (checked by the decoder: the constructors cannot throw).
  Trajectory trajectory = kNoTrajectory;
  Eigen::Vector3d trajectory_vector = Eigen::Vector3d::Zero();  ///< direction or axis (unit)
  Eigen::Vector3d trajectory_point = Eigen::Vector3d::Zero();   ///< pivot, palm frame (m)
  double trajectory_amplitude = 0.0;   ///< m or rad
  double trajectory_period = 0.0;      ///< s (STEPS: per step)
  int trajectory_cycles = 0;
  double trajectory_dwell = 0.0;       ///< s
  int num_levels = 0;
  std::array<double, kMaxTrajectoryLevels> levels{};  ///< STEPS (m)
};

/// What GRASP_STATUS carries beyond the controller's status (the daemon's bookkeeping).
struct GraspStatusExtras {
  std::int64_t state_seq = -1;      ///< HAND_STATE seq the last step answered
  std::int64_t task_id = 0;         ///< last task applied
  std::int8_t task_result = 0;      ///< grasp_status_t.TASK_*
  std::int8_t trajectory = 0;       ///< TaskRequest::Trajectory running
  std::int64_t trajectory_start_seq = -1;
  Eigen::Vector3d trajectory_base_position = Eigen::Vector3d::Zero();
  Eigen::Vector4d trajectory_base_quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);  ///< w, x, y, z
  std::int64_t saturated_ticks = 0;  ///< ticks with status.allocation_saturated
};

/// The numbers of CONTROLLER_STATS.
struct ControllerStatsSample {
  std::int64_t utime = 0;
  std::int64_t ticks = 0, overruns = 0, deadline_misses = 0, late_ticks = 0, host_stalls = 0;
  double compute_p50_us = 0, compute_p99_us = 0, compute_max_us = 0;
  double wakeup_p50_us = 0, wakeup_p99_us = 0, wakeup_max_us = 0;
  std::int64_t rejected_inputs = 0, skipped_states = 0;
  std::int64_t rejected_malformed = 0, rejected_bad_size = 0, rejected_non_finite = 0,
               rejected_out_of_range = 0, rejected_out_of_order = 0, rejected_by_controller = 0,
               limit_violations = 0, rejected_datagrams = 0, tasks_dropped = 0;
  std::int8_t watchdog_state = 0;
  std::int32_t realtime_missing = 0;  ///< RealtimeMissing bits (rt/realtime_host.hpp)
  std::int64_t watchdog_trips = 0, ride_throughs = 0;
  double ride_through_max_us = 0;     ///< us, the longest gap ridden through
};

/// Byte sizes of the fixed-size inputs.
constexpr std::size_t kHandStateBytes = 8 + 8 + 8 + 4 + 2 * 8 * kNumJoints + 4 + 8 * kNumTendons;
constexpr std::size_t kObjectStateBytes = 8 + 8 + 8 + 1 + 8 * (3 + 4 + 3 + 3);
constexpr std::size_t kHandCommandBytes = 8 + 8 + 8 + 8 + 4 + 8 * kNumTendons + 4 + 8 * kNumJoints + 1;

DecodeStatus decode_hand_state(const void* data, std::size_t size, HandStateMessage& out);
DecodeStatus decode_object_state(const void* data, std::size_t size, ObjectStateMessage& out);
/// Reads in place (no allocation). kNonFinite still fills \p out: a hand driver hands
/// the entries to its own per-entry checks (the simulated hand clamps and counts them);
/// a mode outside the enumeration is kOutOfRange (out not filled).
DecodeStatus decode_hand_command(const void* data, std::size_t size, HandCommandMessage& out);
DecodeStatus decode_task_command(const void* data, std::size_t size, TaskRequest& out);

/// Encoders keep their message and byte buffer between calls (no allocation after the
/// first message of each type). One per thread.
/// The analysis thread's counters and time, carried in PREDICTED_CONSTRAINT_STATE.
struct PredictionCounters {
  std::int64_t analysed = 0, failed = 0, no_grasp = 0;
  double analysis_us = 0.0;
};

class MessageEncoder {
 public:
  MessageEncoder();
  ~MessageEncoder();
  MessageEncoder(const MessageEncoder&) = delete;
  MessageEncoder& operator=(const MessageEncoder&) = delete;

  const std::vector<std::uint8_t>& hand_command(const HandCommand& command, std::int64_t utime);
  const std::vector<std::uint8_t>& grasp_status(const ControllerStatus& status, Mode mode,
                                                std::int64_t utime,
                                                const GraspStatusExtras& extras = {});
  const std::vector<std::uint8_t>& slip_event(const SlipEvent& event, std::int64_t utime);
  const std::vector<std::uint8_t>& controller_stats(const ControllerStatsSample& stats);
  /// predicted_constraint_state_t of one analysis (not real-time: sized per message).
  const std::vector<std::uint8_t>& predicted_constraint_state(
      const slip::GraspSnapshot& snapshot, const slip::GraspPrediction& prediction,
      const slip::PredictionSettings& settings, std::int64_t utime,
      const PredictionCounters& counters);

  // For tests and tools: encode inputs the way a hand driver or task script would.
  const std::vector<std::uint8_t>& hand_state(const HandState& state, std::int64_t utime);
  const std::vector<std::uint8_t>& object_state(const ObjectState& object, std::int64_t seq,
                                                std::int64_t utime);
  const std::vector<std::uint8_t>& task_command(const TaskRequest& task);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexhand
