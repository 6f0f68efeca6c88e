#include "dexhand/control/hybrid_law.hpp"

#include <algorithm>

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

double hybrid_force_scale(const TendonAllocator& allocator, int f, const FingerVector& base,
                          const FingerVector& force) noexcept {
  const int o = f * kJointsPerFinger;
  // A^-1 is block diagonal by finger (tendon_allocator.hpp).
  const auto Ainv = allocator.difference_map().block<kJointsPerFinger, kJointsPerFinger>(o, o);
  const FingerVector d0 = Ainv * base, d1 = Ainv * force;
  double s = 1.0;
  for (int j = 0; j < kJointsPerFinger; ++j) {
    const double hf = allocator.headroom(2 * (o + j)), he = allocator.headroom(2 * (o + j) + 1);
    if (d1[j] > 0.0) s = std::min(s, (hf - d0[j]) / d1[j]);
    if (d1[j] < 0.0) s = std::min(s, (-he - d0[j]) / d1[j]);
  }
  return std::max(s, 0.0);
}

void hybrid_law(const TickContext& ctx, const ControllerConfig& config, const JointVector& posture,
                HybridTasks& tasks, LawOutput& out, const TendonAllocator* allocator) noexcept {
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
    const Eigen::Vector3d F_position = S * (config.hybrid_stiffness * dx - config.hybrid_damping * v);
    const Eigen::Vector3d F_force =
        (Eigen::Matrix3d::Identity() - S) *
        (f_des + config.hybrid_force_gain * (f_des - f_meas) - config.hybrid_damping * 0.1 * v);
    const FingerVector g = ctx.model.gravity.segment<kJointsPerFinger>(o) +
                           ctx.model.coriolis.segment<kJointsPerFinger>(o);
    const FingerVector base =
        g + ctx.Jc[f].transpose() * (R * F_position) +
        null_space_posture(ctx, config, f, finger_pinv(ctx, config, f), posture);
    const FingerVector tau_force = ctx.Jc[f].transpose() * (R * F_force);
    // The force axes get what the tendons can still pull after the position axes, gravity
    // and the posture (seed 004 eq. 1 within the tendon limits; see the header).
    const double s = allocator ? hybrid_force_scale(*allocator, f, base, tau_force) : 1.0;
    out.force_command[f] = R * (F_position + s * F_force);
    out.tau.segment<kJointsPerFinger>(o) = base + s * tau_force;
    out.tau_model.segment<kJointsPerFinger>(o) = g;
  }
}

}  // namespace dexhand
