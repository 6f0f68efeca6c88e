#include "dexhand/control/grasp_reflex.hpp"

#include "dexhand/control/finger_law.hpp"

namespace dexhand {

void grasp_reflex(const TickContext& ctx, const ControllerConfig& config, double threshold,
                  const JointVector& posture, GraspReflexState& state, LawOutput& out) noexcept {
  if (!state.started) {
    for (int f = 0; f < kNumFingers; ++f) state.setpoint[f] = ctx.tip[f];
    state.started = true;
  }
  const double thumb_fn = ctx.normal_force[0];
  if (!state.done) {
    state.count = thumb_fn > threshold && ctx.in_contact[0] ? state.count + 1 : 0;
    if (state.count >= config.close_debounce_ticks) state.done = true;
  }
  for (int f = 0; f < kNumFingers; ++f) {
    if (!(config.grasp_fingers & (1u << f))) {
      free_finger_law(ctx, config, f, posture, out);
      continue;
    }
    const int o = f * kJointsPerFinger;
    Eigen::Vector3d& setpoint = state.setpoint[f];
    const Eigen::Vector3d to_object = ctx.object_pose.translation() - setpoint;
    const bool stop = state.done || ctx.normal_force[f] > threshold;
    if (!stop && to_object.norm() > 1e-3) {
      setpoint += config.close_speed * config.dt * to_object.normalized();
    }
    const FingerVector qd_f = ctx.qd.segment<kJointsPerFinger>(o);
    const Eigen::Vector3d v = ctx.Jc[f] * qd_f;
    Eigen::Vector3d F = config.close_stiffness * (setpoint - ctx.tip[f]) - config.close_damping * v;
    if (F.norm() > config.close_max_force) F *= config.close_max_force / F.norm();
    // Do not wind up: keep the set-point within reach of the force bound.
    const Eigen::Vector3d lag = setpoint - ctx.tip[f];
    const double max_lag = config.close_max_force / config.close_stiffness;
    if (lag.norm() > max_lag) setpoint = ctx.tip[f] + lag * (max_lag / lag.norm());
    out.force_command[f] = F;
    const FingerVector g = ctx.model.gravity.segment<kJointsPerFinger>(o) +
                           ctx.model.coriolis.segment<kJointsPerFinger>(o);
    out.tau.segment<kJointsPerFinger>(o) = g + ctx.Jc[f].transpose() * F - config.finger_kd * qd_f;
    out.tau_model.segment<kJointsPerFinger>(o) = g;
  }
}

}  // namespace dexhand
