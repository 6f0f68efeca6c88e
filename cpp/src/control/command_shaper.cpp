#include "dexhand/control/command_shaper.hpp"

#include "dexhand/control/input_check.hpp"

namespace dexhand {

JointVector joint_limit_torque(const HandModel& hand, const ControllerConfig& config,
                               const JointVector& q) noexcept {
  // Push back inside a 0.05 rad band at each end.
  const double band = 0.05;
  JointVector tau = JointVector::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    const double lo = hand.lower_limits()[j] + band, hi = hand.upper_limits()[j] - band;
    if (q[j] < lo) tau[j] += config.joint_limit_stiffness * (lo - q[j]);
    if (q[j] > hi) tau[j] -= config.joint_limit_stiffness * (q[j] - hi);
  }
  return tau;
}

std::uint32_t shape_command(const HandModel& hand, const ControllerConfig& config,
                            const TendonAllocator& allocator, const JointVector& q,
                            const JointVector& tau_in, CommandShaperState& state,
                            HandCommand& command, bool& saturated) noexcept {
  if (!tau_in.allFinite()) return kFaultNonFiniteCommand;
  const JointVector tau = tau_in + joint_limit_torque(hand, config, q);
  TendonVector T;
  saturated = !allocator.allocate(tau, T);
  // Rate limit, then the tendon limits.
  const double step = config.max_tension_rate * config.dt;
  T = T.array().max(state.tension_prev.array() - step).min(state.tension_prev.array() + step).matrix();
  T = T.cwiseMax(hand.tension_min()).cwiseMin(hand.tension_max());
  command.tension = T;
  command.joint_torque = hand.tendon_matrix() * T;
  state.tension_prev = T;
  return 0;
}

void safe_command(const TendonAllocator& allocator, CommandShaperState& state,
                  HandCommand& command) noexcept {
  command.tension = allocator.pretension_command();
  command.joint_torque.setZero();
  state.tension_prev = command.tension;
}

}  // namespace dexhand
