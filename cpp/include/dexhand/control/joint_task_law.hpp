#pragma once
/// \file
/// The joint-space law of seed 001's P- and T-fingers (HYBRID, set_finger_joint_task):
/// an enveloping grasp touches the object with inner links as well as the fingertip, so
/// its fingers are commanded on the joints, not at the tip. Each joint of a finger is
/// either position controlled (a P-finger, or a T-finger's abduction held in place) or
/// torque controlled (a T-finger's flexion joints at torques from Theorem 1's set T_c).

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/tick_context.hpp"

namespace dexhand {

/// One finger's joint task (joint order of the finger: abduction, mcp, pip, dip).
struct JointTask {
  /// Per joint, 1 = position controlled (toward \p position), 0 = torque controlled
  /// (\p torque); values in between blend the two. A P-finger is all ones.
  FingerVector selection = FingerVector::Ones();
  FingerVector position = FingerVector::Zero();  ///< rad
  FingerVector torque = FingerVector::Zero();    ///< N m, beyond the finger's own dynamics
};

/// \brief Seed 001's P/T law for finger \p f, per joint j (S = diag(selection)):
///   tau_j = g_j + (C qd)_j + S_j (joint_hold_kp (q*_j - q_j) - joint_hold_kd qd_j)
///           + (1 - S_j) (tau*_j - joint_torque_damping qd_j),
///   tau_model = g + C qd (what the link-contact estimator subtracts from R T: the rest,
///   tau* on the torque-controlled joints in a static grasp, is what the contacts take;
///   seed 001 eq. 2). force_command is zero (the forces are not commanded at the tip).
/// @note Real-time safe: no allocation, no locks, no I/O.
void joint_task_law(const TickContext& ctx, const ControllerConfig& config, int f,
                    const JointTask& task, LawOutput& out) noexcept;

}  // namespace dexhand
