#pragma once
/// \file
/// The hybrid force/position law (HYBRID; seed 004 eq. 1) with finger roles: per finger,
/// a selection S (1 = position controlled) in its task frame [n, t, o] (the contact
/// frame) picks stiffness control F = K dx (seed 004 sec. 6) on some axes and force
/// control on the others.

#include <array>
#include <cstdint>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/joint_task_law.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/grasp/contact.hpp"

namespace dexhand {

/// Finger roles for HYBRID (seed 004 twiddle; seed 001 P- and T-fingers); numbers as in
/// task_command_t.ROLE_*. Each role is a preset of the selection matrix S (1 = position
/// controlled) in the finger's task frame [n, t, o] (its contact frame).
enum class FingerRole : std::int8_t {
  kFree = 0,      ///< not controlled beyond gravity compensation and damping
  kMover = 1,     ///< S = diag(0, 1, 1): force along the normal, position along the tangents
  kFollower = 2,  ///< S = diag(0, 0, 0) with zero tangential force: compliant, keeps contact
  kFulcrum = 3,   ///< S = diag(1, 1, 1): stiff
  kPFinger = 4,   ///< seed 001: position controlled, S = diag(1, 1, 1)
  kTFinger = 5,   ///< seed 001: torque (force) controlled, S = diag(0, 0, 0)
};

/// The preset selection diagonal (1 = position controlled) of a role, in [n, t, o].
Eigen::Vector3d role_selection(FingerRole role) noexcept;

/// The fingers' hybrid tasks (commands) and their task frames (state: the contact frame
/// moves continuously from tick to tick, Contact::update()).
struct HybridTasks {
  HybridTasks();
  std::array<FingerRole, kNumFingers> role{};
  std::array<Eigen::Vector3d, kNumFingers> selection = zero_per_finger<Eigen::Vector3d>();  ///< diag(S), in [0, 1]
  std::array<Eigen::Vector3d, kNumFingers> position = zero_per_finger<Eigen::Vector3d>();   ///< desired fingertip (palm frame, m)
  std::array<Eigen::Vector3d, kNumFingers> force = zero_per_finger<Eigen::Vector3d>();      ///< desired force (task frame, N)
  std::array<Contact, kNumFingers> task_frame;
  /// Fingers commanded on their joints instead (seed 001 P/T-fingers; set by
  /// GraspController::set_finger_joint_task, cleared by set_finger_task).
  std::array<bool, kNumFingers> on_joints{};
  std::array<JointTask, kNumFingers> joint{};
};

/// \brief Seed 004 eq. 1 per finger with a role other than kFree (kFree: free_finger_law;
/// a finger with on_joints set: joint_task_law):
///   F = S (K dx - D v) + (I - S) (f_d + k_f (f_d - f_measured) - 0.1 D v)   (task frame)
///   tau_f = g + C qd + Jc^T R F + N^T posture,  tau_model_f = g + C qd,
/// with R = [n t o] the task frame, dx = R^T (x_d - tip), v = R^T Jc qd; K, D and k_f are
/// hybrid_stiffness, hybrid_damping and hybrid_force_gain.
///
/// With \p allocator, the push along the normal (F_n, force- or position-controlled) is
/// scaled by the largest s in [0, 1] for which the finger's tendon tensions stay within
/// their limits (hybrid_force_scale) with gravity, the posture and the tangential axes
/// kept whole; if those alone exceed the limits, everything but gravity is scaled.
/// out.force_command is the scaled force. Why: the allocator clips
/// each tendon alone, and on the Utah-MIT routing every flexor also crosses the
/// abduction joint (6 mm arm), so a clipped abduction extensor leaves the flexors'
/// abduction torque unbalanced: a torque on the abduction that no axis asked for.
/// Measured (tests/python/test_hybrid_tendon_limit.py): the soda-can pinch at 11 N walked
/// the middle tip +10.9 mm along palm y into the +20 deg abduction limit in 30 ms.
/// @note Real-time safe: no allocation, no locks, no I/O.
void hybrid_law(const TickContext& ctx, const ControllerConfig& config, const JointVector& posture,
                HybridTasks& tasks, LawOutput& out,
                const TendonAllocator* allocator = nullptr) noexcept;

/// \brief The largest s in [0, 1] with finger \p f's tendon tensions for
/// tau_f = base + s * force within the limits (T = pretension + max(+-d, 0) per joint pair,
/// d = A_f^-1 tau_f; tendon_allocator.hpp): the exact bound of 2 x 4 linear inequalities
/// -headroom_ext <= d0_j + s d1_j <= headroom_flex. 0 if even s = 0 is outside the limits
/// at a joint that the force part cannot bring back (then the allocator clips as before).
/// \param base, force  the finger's joint torques (dim 4, N m): the part kept whole and
///        the part that is scaled.
/// @note Real-time safe: no allocation, no locks, no I/O.
double hybrid_force_scale(const TendonAllocator& allocator, int f, const FingerVector& base,
                          const FingerVector& force) noexcept;

}  // namespace dexhand
