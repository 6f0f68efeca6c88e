#pragma once
/// \file
/// The finger laws: seed 003's computed torque for a grasp finger (its contact point
/// follows the object's acceleration, and it applies its commanded force), the
/// redundancy of 4 joints for 3 contact constraints resolved by the dynamically
/// consistent pseudo-inverse (Khatib) with a null-space posture task, and the free
/// finger (gravity compensation, posture, damping).

#include <array>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/object_law.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/grasp/internal_force_projector.hpp"

namespace dexhand {

/// \brief Dynamically consistent inverse of a 3 x 4 finger Jacobian (Khatib):
/// J^+ = M^-1 J^T (J M^-1 J^T + l^2 s I)^-1 (4 x 3), s = tr(M^-1) / 4 scaling the
/// damping \p lambda (m/rad). With it, a torque N^T tau0 (N = I - J^+ J) moves the
/// redundant joint and changes no contact force, and q'' = J^+ a meets J q'' = a (to the
/// damping).
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix<double, kJointsPerFinger, 3> consistent_pinv(const ContactJacobian& J,
                                                           const FingerMatrix& M,
                                                           double lambda) noexcept;

/// consistent_pinv() from M^-1 (\p Minv, 4 x 4) instead of M: the same J^+ (to rounding)
/// without factorising M again where M^-1 is known (TickContext::finger_mass_inverse).
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix<double, kJointsPerFinger, 3> consistent_pinv_from_inverse(const ContactJacobian& J,
                                                                        const FingerMatrix& Minv,
                                                                        double lambda) noexcept;

/// consistent_pinv() of finger \p f's contact Jacobian, damped by damping_lambda only
/// where the estimator flags the finger near-singular; M^-1 from ctx.finger_mass_inverse.
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix<double, kJointsPerFinger, 3> finger_pinv(const TickContext& ctx,
                                                       const ControllerConfig& config,
                                                       int f) noexcept;

/// \brief The posture task's torque in finger \p f's null space (dim 4, N m):
/// N^T (K_p (q_posture - q) - K_d qd), N = I - J^+ J with \p Jp = J^+.
/// @note Real-time safe: no allocation, no locks, no I/O.
FingerVector null_space_posture(const TickContext& ctx, const ControllerConfig& config, int f,
                                const Eigen::Matrix<double, kJointsPerFinger, 3>& Jp,
                                const JointVector& posture) noexcept;

/// \brief A finger out of the grasp: tau_f = g + C qd + K_p (q_posture - q) - K_d,finger qd,
/// tau_model_f = g + C qd, force command left alone.
/// @note Real-time safe: no allocation, no locks, no I/O.
void free_finger_law(const TickContext& ctx, const ControllerConfig& config, int f,
                     const JointVector& posture, LawOutput& out) noexcept;

/// Where each grasp finger's contact sits on the object, captured (in the object frame
/// of the reference) when the finger joins the grasp; the fingertip stiffness pulls it
/// back there.
struct GraspFingerState {
  std::array<Eigen::Vector3d, kNumFingers> contact_on_object = zero_per_finger<Eigen::Vector3d>();
  unsigned captured_mask = 0;
  /// A force on each finger's tip centre (palm frame, N) applied in its null space only
  /// (N^T Jv^T f: it rolls the tip and changes no contact force); the controller sets it
  /// each tick (line_roll_law.hpp), zero otherwise.
  std::array<Eigen::Vector3d, kNumFingers> centre_force = zero_per_finger<Eigen::Vector3d>();
  void reset() noexcept {
    captured_mask = 0;
    for (Eigen::Vector3d& f : centre_force) f.setZero();
  }
};

/// What a grasp finger's law adds to its distributed force, known before the distribution.
struct GraspFingerBias {
  Eigen::Vector3d stiffness_force = Eigen::Vector3d::Zero();  ///< K_g (c* - c) - D_g (Jc qd - v*), palm, N
  FingerVector model = FingerVector::Zero();    ///< M qdd + C qd + g (N m)
  FingerVector posture = FingerVector::Zero();  ///< N^T (posture + Jv^T centre_force) (N m)
};

/// \brief The terms of grasp_finger_law() that do not depend on the distributed force
/// (captures the contact's place on the object when the finger joins the grasp).
/// @note Real-time safe: no allocation, no locks, no I/O.
void grasp_finger_bias(const TickContext& ctx, const ControllerConfig& config, int f,
                       const ObjectReference& reference, const ObjectLawOutput& object,
                       const JointVector& posture, GraspFingerState& state,
                       GraspFingerBias& bias) noexcept;

/// \brief A grasp finger in contact (seed 003 computed torque, seed 004 sec. 6 stiffness):
///   f_c   = f_dist - K_s integral(e_h)_f + K_g (c* - c) - D_g (Jc qd - v*)
///   qdd   = J^+ (a_c - Jc' qd),  a_c = a + alpha x r + w x (w x r),  r = c - p
///   tau_f = M qdd + C qd + g + Jc^T f_c + N^T posture
/// with c* the captured contact point carried by the reference pose and v* its velocity;
/// Jc' qd by a finite difference of the contact Jacobian (0 on the first tick).
/// \param[in] correction the internal-force correction K_s integral(e_h) (dim 12)
/// Writes tau_f, tau_model_f = M qdd + C qd + g and the force command f_c of finger \p f;
/// reads the force command it had (the distribution's f_dist).
/// @note Real-time safe: no allocation, no locks, no I/O.
void grasp_finger_law(const TickContext& ctx, const ControllerConfig& config, int f,
                      const ObjectReference& reference, const ObjectLawOutput& object,
                      const FingerForces& correction, const JointVector& posture,
                      GraspFingerState& state, LawOutput& out) noexcept;

/// grasp_finger_law() on terms grasp_finger_bias() computed earlier in this tick (with the
/// same inputs), so that a caller that needed them first (the tendon rows of the
/// distribution) does not compute them twice.
/// @note Real-time safe: no allocation, no locks, no I/O.
void grasp_finger_law(const TickContext& ctx, int f, const GraspFingerBias& bias,
                      const FingerForces& correction, LawOutput& out) noexcept;

}  // namespace dexhand
