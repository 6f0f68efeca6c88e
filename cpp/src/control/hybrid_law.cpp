#include "dexhand/control/hybrid_law.hpp"

#include <algorithm>

#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/hybrid_push_range.hpp"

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

bool hybrid_push_range(const TendonAllocator& allocator, int f, const FingerVector& base,
                       const FingerVector& push, double& lo, double& hi) noexcept {
  const int o = f * kJointsPerFinger;
  const auto Ainv = allocator.difference_map().block<kJointsPerFinger, kJointsPerFinger>(o, o);
  const FingerVector d0 = Ainv * base, d1 = Ainv * push;
  lo = 0.0;
  hi = 1.0;
  for (int j = 0; j < kJointsPerFinger; ++j) {
    const double hf = allocator.headroom(2 * (o + j)), he = allocator.headroom(2 * (o + j) + 1);
    // -he <= d0 + s d1 <= hf
    if (d1[j] > 0.0) {
      hi = std::min(hi, (hf - d0[j]) / d1[j]);
      lo = std::max(lo, (-he - d0[j]) / d1[j]);
    } else if (d1[j] < 0.0) {
      hi = std::min(hi, (-he - d0[j]) / d1[j]);
      lo = std::max(lo, (hf - d0[j]) / d1[j]);
    } else if (d0[j] > hf || d0[j] < -he) {
      return false;
    }
  }
  return lo <= hi;
}

void hybrid_law(const TickContext& ctx, const ControllerConfig& config, const JointVector& posture,
                HybridTasks& tasks, LawOutput& out, const TendonAllocator* allocator) noexcept {
  for (int f = 0; f < kNumFingers; ++f) {
    if (tasks.on_joints[f]) {
      joint_task_law(ctx, config, f, tasks.joint[f], out);
      continue;
    }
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
    const FingerVector g = ctx.model.gravity.segment<kJointsPerFinger>(o) +
                           ctx.model.coriolis.segment<kJointsPerFinger>(o);
    if (!allocator) {
      out.force_command[f] = R * F_task;
      out.tau.segment<kJointsPerFinger>(o) =
          g + ctx.Jc[f].transpose() * out.force_command[f] +
          null_space_posture(ctx, config, f, finger_pinv(ctx, config, f), posture);
      out.tau_model.segment<kJointsPerFinger>(o) = g;
      continue;
    }
    // Seed 004 eq. 1 within the tendon limits (see the header): the push along the normal
    // (force- or position-controlled) gets what the tendons can still pull after gravity,
    // the posture and the tangents; if even those exceed the limits, all but gravity is
    // scaled. Either way the joint torque keeps its direction, so the allocator never clips.
    // (Issue 16: that branch drops the push even where the push would bring the tangents
    // back within the limits, hybrid_push_range; keeping it there catches the index pivot at
    // seeds 1-3 but makes the can's pinch spin slide at the thumb, test_controlled_pinch
    // seed 0, so it is not done here: see controlled_pivot.py.)
    const Eigen::Vector3d F_normal(F_task[0], 0.0, 0.0);
    const Eigen::Vector3d F_tangent = F_task - F_normal;
    const FingerVector base = g + ctx.Jc[f].transpose() * (R * F_tangent) +
                              null_space_posture(ctx, config, f, finger_pinv(ctx, config, f), posture);
    const FingerVector push = ctx.Jc[f].transpose() * (R * F_normal);
    const double s_base = hybrid_force_scale(*allocator, f, g, base - g);
    if (s_base < 1.0) {
      out.force_command[f] = R * (s_base * F_tangent);
      out.tau.segment<kJointsPerFinger>(o) = g + s_base * (base - g);
    } else {
      const double s = hybrid_force_scale(*allocator, f, base, push);
      out.force_command[f] = R * (F_tangent + s * F_normal);
      out.tau.segment<kJointsPerFinger>(o) = base + s * push;
    }
    out.tau_model.segment<kJointsPerFinger>(o) = g;
  }
}

}  // namespace dexhand
