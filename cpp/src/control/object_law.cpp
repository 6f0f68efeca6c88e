#include "dexhand/control/object_law.hpp"

#include <Eigen/Eigenvalues>

namespace dexhand {

Eigen::Matrix3d contact_lever_weight(const TickContext& ctx, unsigned fingers) noexcept {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    if ((fingers & (1u << f)) && ctx.in_contact[f]) {
      centroid += ctx.contact[f].point;
      ++n;
    }
  }
  if (n < 2) return Eigen::Matrix3d::Identity();
  centroid /= n;
  // S = sum_i [d_i]x^T [d_i]x: the moment block of G G^T (G of point contacts, seed 003
  // eq. 1) with the forces' part taken out (its Schur complement), about the centroid.
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (int f = 0; f < kNumFingers; ++f) {
    if ((fingers & (1u << f)) && ctx.in_contact[f]) {
      const Eigen::Vector3d d = ctx.contact[f].point - centroid;
      S += d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
    }
  }
  const double top = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S, Eigen::EigenvaluesOnly)
                         .eigenvalues()
                         .maxCoeff();
  if (!(top > 0.0)) return Eigen::Matrix3d::Identity();
  return S / top;
}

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
  // The stiffness's torque shaped by the contacts' lever arms (contact_lever_weight): none
  // about a line the contacts lie on (the card's, seed 004), which they cannot resist.
  const Eigen::Matrix3d W = contact_lever_weight(ctx, config.grasp_fingers);
  out.wrench.tail<3>() = I_world * a_ang + w.cross(I_world * w) -
                         W * (config.object_rotation_stiffness * e_r + config.object_rotation_damping * e_w);
}

}  // namespace dexhand
