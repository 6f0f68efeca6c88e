#include "dexhand/sim/grasp_sequence.hpp"

#include <cmath>
#include <stdexcept>

namespace dexhand::sim {

namespace {
// world.py quat_to_matrix of (x, y, z, w), from dexhand's (w, x, y, z), term for term.
Eigen::Matrix3d quat_to_matrix(const Eigen::Vector4d& wxyz) {
  const double w = wxyz[0], x = wxyz[1], y = wxyz[2], z = wxyz[3];
  const double n = x * x + y * y + z * z + w * w;
  const double s = 2.0 / n;
  Eigen::Matrix3d R;
  R << 1 - s * (y * y + z * z), s * (x * y - z * w), s * (x * z + y * w),  //
      s * (x * y + z * w), 1 - s * (x * x + z * z), s * (y * z - x * w),   //
      s * (x * z - y * w), s * (y * z + x * w), 1 - s * (x * x + y * y);
  return R;
}

// manipulate.py rotation_about(axis, angle): Rodrigues about the normalised axis.
Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d a = axis / axis.norm();
  Eigen::Matrix3d K;
  K << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * K + (1.0 - std::cos(angle)) * (K * K);
}
}  // namespace

Eigen::Isometry3d manipulation_base(const ControllerStatus& status, const ObjectState& object) {
  const Eigen::Matrix3d R_meas = quat_to_matrix(object.quaternion);
  const double angle = status.rotation_error.norm();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = angle > 1e-12 ? Eigen::Matrix3d(rotation_about(status.rotation_error, angle) * R_meas) : R_meas;
  base.translation() = object.position + status.position_error;
  return base;
}

GraspSequence::GraspSequence(GraspController& controller, const GraspSequenceOptions& options,
                             std::shared_ptr<const ObjectTrajectory> trajectory)
    : controller_(controller), options_(options), trajectory_(std::move(trajectory)) {
  if (!(options.close_timeout >= 0.0) || !(options.hold_before_then >= 0.0) || !(options.dt > 0.0)) {
    throw std::invalid_argument("GraspSequence: need close_timeout >= 0, hold_before_then >= 0, dt > 0 (s)");
  }
  controller_.set_mode(Mode::kClose);
}

void GraspSequence::after_step(double t, const ObjectState& object) noexcept {
  if (!t_start_) t_start_ = t;
  const ControllerStatus& st = controller_.status();
  if (phase_ == Phase::kClosing && (st.closing_done || t - *t_start_ > options_.close_timeout)) {
    controller_.set_mode(Mode::kHold);
    phase_ = Phase::kHolding;
    t_hold_ = t;
  } else if (phase_ == Phase::kHolding && trajectory_ && t - *t_hold_ >= options_.hold_before_then) {
    phase_ = Phase::kManipulating;
  }
  if (phase_ != Phase::kManipulating) return;
  if (!t_manipulate_) {
    base_ = manipulation_base(st, object);
    t_manipulate_ = t;
    controller_.set_mode(Mode::kManipulate);
  }
  t_reference_ = t + options_.dt;
  const double s = t + options_.dt - *t_manipulate_;
  Vector6d twist, accel;
  trajectory_->sample(s, base_, reference_, twist, accel);
  controller_.set_object_reference(reference_, twist, accel);
}

}  // namespace dexhand::sim
