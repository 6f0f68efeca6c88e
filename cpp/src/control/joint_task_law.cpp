#include "dexhand/control/joint_task_law.hpp"

namespace dexhand {

void joint_task_law(const TickContext& ctx, const ControllerConfig& config, int f,
                    const JointTask& task, LawOutput& out) noexcept {
  constexpr int J = kJointsPerFinger;
  const int o = f * J;
  const FingerVector model = ctx.model.gravity.segment<J>(o) + ctx.model.coriolis.segment<J>(o);
  const FingerVector q = ctx.q.segment<J>(o), qd = ctx.qd.segment<J>(o);
  const FingerVector hold = config.joint_hold_kp * (task.position - q) - config.joint_hold_kd * qd;
  const FingerVector torque = task.torque - config.joint_torque_damping * qd;
  out.tau.segment<J>(o) = model + task.selection.cwiseProduct(hold) +
                          (FingerVector::Ones() - task.selection).cwiseProduct(torque);
  out.tau_model.segment<J>(o) = model;
  out.force_command[f].setZero();
}

}  // namespace dexhand
