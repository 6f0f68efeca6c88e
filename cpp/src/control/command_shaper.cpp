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
  // Rate limit per finger, then the tendon limits. A finger's 8 tendons (its 4 joints'
  // flexor/extensor pairs, 8f..8f+7) move by one s in [0, 1] toward the allocation, so the
  // finger's joint torque moves along the line from the last command to the one asked.
  // Clipping each tendon on its own broke that: under a step every tendon rose by the same
  // 4 N a tick, the flexors' common 6 mm abduction arm was no longer balanced by the
  // abduction extensor, and the HYBRID tip walked ~1 mm along palm y (issue 14,
  // test_hybrid_tendon_limit.py).
  const double step = config.max_tension_rate * config.dt;
  for (int f = 0; f < kNumFingers; ++f) {
    constexpr int n = 2 * kJointsPerFinger;
    const int k0 = n * f;
    const auto prev = state.tension_prev.segment<n>(k0);
    const double change = (T.segment<n>(k0) - prev).cwiseAbs().maxCoeff();
    if (change > step) T.segment<n>(k0) = prev + (step / change) * (T.segment<n>(k0) - prev);
  }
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
