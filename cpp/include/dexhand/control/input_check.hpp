#pragma once
/// \file
/// The input guard of every tick: a pure function from the measurements to fault bits.
/// Bad numbers (NaN, out of range, stale) never reach a law: a tick with any bit set
/// sends the safe command (DESIGN.md, rules of the real-time path).

#include <cstdint>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {

/// Why a tick sent the safe command (bits of ControllerStatus::faults).
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultNonFiniteState = 1u << 0,
  kFaultStateOutOfRange = 1u << 1,
  kFaultStaleState = 1u << 2,
  kFaultObjectInvalid = 1u << 3,
  kFaultNoFeasibleForces = 1u << 4,
  kFaultEstop = 1u << 5,
  kFaultNonFiniteCommand = 1u << 6,
};

/// Whether \p mode reads the object's state (CLOSE, HOLD, MANIPULATE, HYBRID).
bool mode_needs_object(Mode mode) noexcept;

/// \brief The faults of one tick's input (0 = accepted).
/// - kFaultNonFiniteState: q, qd, tensions or a clock not finite;
/// - kFaultStateOutOfRange: q beyond the joint limits by more than joint_margin, |qd| above
///   max_joint_velocity, a tension below -5 N or above max_tension_reading;
/// - kFaultStaleState: the state older than stale_after at \p time, or older than the last
///   accepted one (\p last_state_time);
/// - kFaultObjectInvalid (only if \p needs_object): not valid, not finite, farther than
///   max_object_distance, |quaternion| off 1 by more than 0.1, or stale (older than
///   stale_after at \p time and older than \p last_state_time: the object of the tick before
///   a plant's pause is as new as the last accepted state).
/// @note Real-time safe: no allocation, no locks, no I/O.
std::uint32_t check_input(const HandModel& hand, const ControllerConfig& config, bool needs_object,
                          const HandState& state, const ObjectState& object, double time,
                          double last_state_time) noexcept;

}  // namespace dexhand
