#include "dexhand/control/hybrid_law.hpp"

#include "dexhand/control/finger_law.hpp"

namespace dexhand {

Eigen::Vector3d role_selection(FingerRole role) noexcept {
  switch (role) {
    case FingerRole::kMover: return {0.0, 1.0, 1.0};
    case FingerRole::kFulcrum:
    case FingerRole::kPFinger: return {1.0, 1.0, 1.0};
    case FingerRole::kFollower:
    case FingerRole::kTFinger:
    case FingerRole::kFree:
    default: return {0.0, 0.0, 0.0};
  }
}

HybridTasks::HybridTasks()
    : task_frame{Contact({0, 0, 0}, {1, 0, 0}), Contact({0, 0, 0}, {1, 0, 0}),
                 Contact({0, 0, 0}, {1, 0, 0}), Contact({0, 0, 0}, {1, 0, 0})} {}

void hybrid_law(const TickContext& ctx, const ControllerConfig& config, const JointVector& posture,
                HybridTasks& tasks, LawOutput& out) noexcept {
  for (int f = 0; f < kNumFingers; ++f) {
    if (tasks.role[f] == FingerRole::kFree) {
      free_finger_law(ctx, config, f, posture, out);
      continue;
    }
    const int o = f * kJointsPerFinger;
    tasks.task_frame[f].update(ctx.contact[f].point, ctx.contact[f].normal);
    const Eigen::Matrix3d R = tasks.task_frame[f].frame();
    const Eigen::Matrix3d S = tasks.selection[f].asDiagonal();
    const FingerVector qd_f = ctx.qd.segment<kJointsPerFinger>(o);
    const Eigen::Vector3d v = R.transpose() * (ctx.Jc[f] * qd_f);
    const Eigen::Vector3d dx = R.transpose() * (tasks.position[f] - ctx.tip[f]);
    const Eigen::Vector3d f_meas = R.transpose() * ctx.force[f];
    const Eigen::Vector3d f_des = tasks.force[f];
    const Eigen::Vector3d F_task =
        S * (config.hybrid_stiffness * dx - config.hybrid_damping * v) +
        (Eigen::Matrix3d::Identity() - S) *
            (f_des + config.hybrid_force_gain * (f_des - f_meas) - config.hybrid_damping * 0.1 * v);
    out.force_command[f] = R * F_task;
    const FingerVector g = ctx.model.gravity.segment<kJointsPerFinger>(o) +
                           ctx.model.coriolis.segment<kJointsPerFinger>(o);
    out.tau.segment<kJointsPerFinger>(o) =
        g + ctx.Jc[f].transpose() * out.force_command[f] +
        null_space_posture(ctx, config, f, finger_pinv(ctx, config, f), posture);
    out.tau_model.segment<kJointsPerFinger>(o) = g;
  }
}

}  // namespace dexhand
