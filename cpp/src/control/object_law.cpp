#include "dexhand/control/object_law.hpp"

namespace dexhand {

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) noexcept {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

void object_law(const TickContext& ctx, const ControllerConfig& config, const ObjectModel& object,
                const ObjectReference& ref, bool feed_forward, ObjectLawState& state,
                ObjectLawOutput& out) noexcept {
  const Eigen::Matrix3d Rb = ctx.object_pose.linear();
  const Eigen::Vector3d p = ctx.object_pose.translation();
  const Eigen::Vector3d v = ctx.object_twist.head<3>(), w = ctx.object_twist.tail<3>();
  const Eigen::Vector3d e_p = p - ref.pose.translation();
  const Eigen::Vector3d e_r = rotation_vector(Rb * ref.pose.linear().transpose());
  const Eigen::Vector3d e_v = v - ref.twist.head<3>(), e_w = w - ref.twist.tail<3>();
  out.position_error = e_p;
  out.rotation_error = e_r;
  Eigen::Vector3d a_lin = ref.acceleration.head<3>() - config.kv_position * e_v - config.kp_position * e_p;
  Eigen::Vector3d a_ang = ref.acceleration.tail<3>() - config.kv_rotation * e_w - config.kp_rotation * e_r;
  if (!feed_forward) {
    // HOLD: hold the captured pose, no feed-forward.
    a_lin = -config.kv_position * e_v - config.kp_position * e_p;
    a_ang = -config.kv_rotation * e_w - config.kp_rotation * e_r;
  }
  const double amax = config.max_object_acceleration;
  // Integral action against unmodelled pulls, clamped to what the acceleration bound allows.
  state.position_integral += config.dt * e_p;
  state.rotation_integral += config.dt * e_r;
  if (config.ki_position * state.position_integral.norm() > amax) {
    state.position_integral *= amax / (config.ki_position * state.position_integral.norm());
  }
  if (config.ki_rotation * state.rotation_integral.norm() > amax) {
    state.rotation_integral *= amax / (config.ki_rotation * state.rotation_integral.norm());
  }
  a_lin -= config.ki_position * state.position_integral;
  a_ang -= config.ki_rotation * state.rotation_integral;
  if (a_lin.norm() > amax) a_lin *= amax / a_lin.norm();
  if (a_ang.norm() > amax) a_ang *= amax / a_ang.norm();
  out.linear_acceleration = a_lin;
  out.angular_acceleration = a_ang;
  const Eigen::Matrix3d I_world = Rb * object.inertia * Rb.transpose();
  // M_obj nu_dot + N_obj = G f + w_gravity  ->  G f = M_obj a + w x I w - m g.
  out.wrench.head<3>() = object.mass * (a_lin - ctx.model.gravity_vector);
  out.wrench.tail<3>() = I_world * a_ang + w.cross(I_world * w) -
                         config.object_rotation_stiffness * e_r - config.object_rotation_damping * e_w;
}

}  // namespace dexhand
