#pragma once
/// \file
/// The command shaper: joint torques -> the tendon command the hand gets (push back near
/// the joint limits, allocation to tendons, rate limit, tendon limits), and the safe
/// command (every tendon at the pretension).

#include <cstdint>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {

/// What the shaper keeps between ticks: the tensions it commanded last (the rate limit's
/// reference).
struct CommandShaperState {
  TendonVector tension_prev = TendonVector::Zero();
};

/// \brief The push back near the joint limits that shape_command() adds (dim 16, N m):
/// k_l (lo_j - q_j) below lo_j = q_min,j + 0.05 rad, -k_l (q_j - hi_j) above hi_j.
/// @note Real-time safe: no allocation, no locks, no I/O.
JointVector joint_limit_torque(const HandModel& hand, const ControllerConfig& config,
                               const JointVector& q) noexcept;

/// \brief Shape \p tau (dim 16, N m) at joint positions \p q into \p command.tension
/// (dim 32, N) and command.joint_torque = R T:
///   tau_j += k_l (lo_j - q_j) below lo_j = q_min,j + 0.05 rad (and symmetrically above),
///   T = allocate(tau); per finger f (tendons 8f..8f+7) T_f = T_prev,f + s_f (T_f - T_prev,f)
///   with s_f = min(1, max_tension_rate dt / max_k |T_k - T_prev,k|), the one largest s that
///   keeps every tendon of the finger within the rate limit (so the finger's joint torque
///   moves along the line from the last command to the one asked: the limit adds no torque
///   of its own); then T_min <= T <= T_max.
/// \param[out] saturated some tension was clipped at T_max in the allocation
/// \return kFaultNonFiniteCommand (and nothing written) if \p tau is not finite, else 0.
/// @note Real-time safe: no allocation, no locks, no I/O.
std::uint32_t shape_command(const HandModel& hand, const ControllerConfig& config,
                            const TendonAllocator& allocator, const JointVector& q,
                            const JointVector& tau, CommandShaperState& state,
                            HandCommand& command, bool& saturated) noexcept;

/// \brief The safe command: every tendon at the pretension (mirrored pairs at equal
/// tension: no joint torque); the rate limit restarts from it.
/// @note Real-time safe: no allocation, no locks, no I/O.
void safe_command(const TendonAllocator& allocator, CommandShaperState& state,
                  HandCommand& command) noexcept;

}  // namespace dexhand
