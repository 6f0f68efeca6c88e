#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand {

Eigen::Matrix3d skew(const Eigen::Vector3d& x) noexcept {
  Eigen::Matrix3d S;
  S << 0.0, -x.z(), x.y(),  //
      x.z(), 0.0, -x.x(),   //
      -x.y(), x.x(), 0.0;
  return S;
}

Matrix6d screw_transform(const Eigen::Matrix3d& R, const Eigen::Vector3d& x) {
  // Seed 000 eq. 2.14: the lower-left block's entries are (x cross l, x cross m,
  // x cross n) = [x] R, e.g. l_z y - l_y z in its first row.
  Matrix6d T;
  T << R, Eigen::Matrix3d::Zero(), skew(x) * R, R;
  return T;
}

Matrix6d screw_transform_inverse(const Eigen::Matrix3d& R, const Eigen::Vector3d& x) {
  // Seed 000 eq. 2.16: rows l^T, m^T, n^T, and lower-left -R^T [x], whose first row
  // is (x cross l)^T -> (l_z y - l_y z, l_x z - l_z x, l_y x - l_x y).
  Matrix6d T;
  T << R.transpose(), Eigen::Matrix3d::Zero(), -R.transpose() * skew(x), R.transpose();
  return T;
}

SpatialTransform::SpatialTransform() : R_(Eigen::Matrix3d::Identity()), x_(Eigen::Vector3d::Zero()) {}

SpatialTransform::SpatialTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& x)
    : R_(R), x_(x) {}

SpatialTransform SpatialTransform::from_pose(const Eigen::Matrix4d& pose) {
  return SpatialTransform(pose.topLeftCorner<3, 3>(), pose.topRightCorner<3, 1>());
}

Eigen::Matrix4d SpatialTransform::pose() const {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p.topLeftCorner<3, 3>() = R_;
  p.topRightCorner<3, 1>() = x_;
  return p;
}

SpatialTransform SpatialTransform::inverse() const {
  return SpatialTransform(R_.transpose(), -(R_.transpose() * x_));
}

SpatialTransform SpatialTransform::operator*(const SpatialTransform& o) const {
  return SpatialTransform(R_ * o.R_, R_ * o.x_ + x_);
}

Matrix6d SpatialTransform::twist_matrix() const {
  // Seed 000 eq. 2.17 with [w; v] -> [v; w]: swap both the row and the column blocks of T.
  Matrix6d X;
  X << R_, skew(x_) * R_, Eigen::Matrix3d::Zero(), R_;
  return X;
}

Matrix6d SpatialTransform::wrench_matrix() const { return screw_transform(R_, x_); }

Twist SpatialTransform::apply_to_twist(const Twist& t) const {
  const Eigen::Vector3d w = R_ * t.tail<3>();
  return make_twist(R_ * t.head<3>() + x_.cross(w), w);
}

Wrench SpatialTransform::apply_to_wrench(const Wrench& w) const {
  const Eigen::Vector3d f = R_ * w.head<3>();
  return make_wrench(f, R_ * w.tail<3>() + x_.cross(f));
}

Twist SpatialTransform::inverse_apply_to_twist(const Twist& t) const {
  const Eigen::Vector3d w = t.tail<3>();
  return make_twist(R_.transpose() * (t.head<3>() - x_.cross(w)), R_.transpose() * w);
}

Wrench SpatialTransform::inverse_apply_to_wrench(const Wrench& w) const {
  const Eigen::Vector3d f = w.head<3>();
  return make_wrench(R_.transpose() * f, R_.transpose() * (w.tail<3>() - x_.cross(f)));
}

}  // namespace dexhand
