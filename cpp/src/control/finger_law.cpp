#include "dexhand/control/finger_law.hpp"

#include "dexhand/control/spd_inverse.hpp"

namespace dexhand {

namespace {
using Mat43 = Eigen::Matrix<double, kJointsPerFinger, 3>;
}  // namespace

Mat43 consistent_pinv(const ContactJacobian& J, const FingerMatrix& M, double lambda) noexcept {
  return consistent_pinv_from_inverse(J, spd_inverse(M), lambda);
}

Mat43 consistent_pinv_from_inverse(const ContactJacobian& J, const FingerMatrix& Minv,
                                   double lambda) noexcept {
  const double scale = Minv.trace() / kJointsPerFinger;
  const Mat43 MinvJt = Minv * J.transpose();
  Eigen::Matrix3d A = J * MinvJt;
  A.diagonal().array() += lambda * lambda * scale;
  return MinvJt * spd_inverse(A);
}

Mat43 finger_pinv(const TickContext& ctx, const ControllerConfig& config, int f) noexcept {
  const double lambda = ctx.near_singular[f] ? config.damping_lambda : 0.0;
  return consistent_pinv_from_inverse(ctx.Jc[f], ctx.finger_mass_inverse[f], lambda);
}

FingerVector null_space_posture(const TickContext& ctx, const ControllerConfig& config, int f,
                                const Mat43& Jp, const JointVector& posture) noexcept {
  // The finger's fourth joint: a posture torque projected by N^T = I - J^T J^+T, which
  // changes no contact force (dynamically consistent, Khatib).
  const int o = f * kJointsPerFinger;
  const FingerMatrix Nf = FingerMatrix::Identity() - Jp * ctx.Jc[f];
  const FingerVector task = config.posture_kp * (posture.segment<kJointsPerFinger>(o) -
                                                 ctx.q.segment<kJointsPerFinger>(o)) -
                            config.posture_kd * ctx.qd.segment<kJointsPerFinger>(o);
  return Nf.transpose() * task;
}

void free_finger_law(const TickContext& ctx, const ControllerConfig& config, int f,
                     const JointVector& posture, LawOutput& out) noexcept {
  const int o = f * kJointsPerFinger;
  const JointVector& g = ctx.model.gravity;
  const JointVector& c = ctx.model.coriolis;
  out.tau.segment<kJointsPerFinger>(o) =
      g.segment<kJointsPerFinger>(o) + c.segment<kJointsPerFinger>(o) +
      config.posture_kp * (posture.segment<kJointsPerFinger>(o) - ctx.q.segment<kJointsPerFinger>(o)) -
      config.finger_kd * ctx.qd.segment<kJointsPerFinger>(o);
  out.tau_model.segment<kJointsPerFinger>(o) = g.segment<kJointsPerFinger>(o) + c.segment<kJointsPerFinger>(o);
}

void grasp_finger_bias(const TickContext& ctx, const ControllerConfig& config, int f,
                       const ObjectReference& ref, const ObjectLawOutput& object,
                       const JointVector& posture, GraspFingerState& state,
                       GraspFingerBias& bias) noexcept {
  const int o = f * kJointsPerFinger;
  const Eigen::Vector3d& c = ctx.contact[f].point;
  if (!(state.captured_mask & (1u << f))) {
    state.contact_on_object[f] = ref.pose.inverse() * c;
    state.captured_mask |= 1u << f;
  }
  // Fingertip stiffness toward the contact's place on the reference pose (seed 004 sec. 6).
  const FingerVector qd_f = ctx.qd.segment<kJointsPerFinger>(o);
  // Rolling (grasp_stiffness_rolling): the contact as it is now, moved by the object's pose
  // error, so the spring sees the pose error at the contact and not the fingertips' roll.
  const Eigen::Vector3d target = config.grasp_stiffness_rolling
                                     ? Eigen::Vector3d(ref.pose * (ctx.object_pose.inverse() * c))
                                     : Eigen::Vector3d(ref.pose * state.contact_on_object[f]);
  const Eigen::Vector3d v_target =
      ref.twist.head<3>() + ref.twist.tail<3>().cross(target - ref.pose.translation());
  bias.stiffness_force = config.grasp_stiffness * (target - c) -
                         config.grasp_damping * (ctx.Jc[f] * qd_f - v_target);
  const Eigen::Vector3d r = c - ctx.object_pose.translation();
  const Eigen::Vector3d w = ctx.object_twist.tail<3>();
  const Eigen::Vector3d& a_lin = object.linear_acceleration;
  const Eigen::Vector3d& a_ang = object.angular_acceleration;
  // Acceleration of the object point at the contact: a + alpha x r + w x (w x r).
  const Eigen::Vector3d a_c = a_lin + a_ang.cross(r) + w.cross(w.cross(r));
  const Eigen::Vector3d Jdot_qd =
      ctx.have_prev_jacobian ? Eigen::Vector3d((ctx.Jc[f] - ctx.Jc_prev[f]) * qd_f / config.dt)
                             : Eigen::Vector3d::Zero();
  const FingerMatrix M = ctx.finger_mass(f);
  const Mat43 Jp = finger_pinv(ctx, config, f);
  const FingerVector qdd = Jp * (a_c - Jdot_qd);
  bias.model = M * qdd + ctx.model.coriolis.segment<kJointsPerFinger>(o) +
               ctx.model.gravity.segment<kJointsPerFinger>(o);
  bias.posture = null_space_posture(ctx, config, f, Jp, posture);
  if (!state.centre_force[f].isZero()) {
    // The tip centre's pull, in the null space: the tip rolls, the contact force is unchanged.
    const FingerMatrix Nf = FingerMatrix::Identity() - Jp * ctx.Jc[f];
    bias.posture.noalias() +=
        Nf.transpose() * (ctx.model.tip_jacobian[f].topRows<3>().transpose() * state.centre_force[f]);
  }
}

void grasp_finger_law(const TickContext& ctx, const ControllerConfig& config, int f,
                      const ObjectReference& ref, const ObjectLawOutput& object,
                      const FingerForces& correction, const JointVector& posture,
                      GraspFingerState& state, LawOutput& out) noexcept {
  GraspFingerBias bias;
  grasp_finger_bias(ctx, config, f, ref, object, posture, state, bias);
  grasp_finger_law(ctx, f, bias, correction, out);
}

void grasp_finger_law(const TickContext& ctx, int f, const GraspFingerBias& bias,
                      const FingerForces& correction, LawOutput& out) noexcept {
  const int o = f * kJointsPerFinger;
  const Eigen::Vector3d fc = out.force_command[f] - correction.segment<3>(3 * f) + bias.stiffness_force;
  out.force_command[f] = fc;
  out.tau.segment<kJointsPerFinger>(o) = bias.model + ctx.Jc[f].transpose() * fc + bias.posture;
  out.tau_model.segment<kJointsPerFinger>(o) = bias.model;
}

}  // namespace dexhand
