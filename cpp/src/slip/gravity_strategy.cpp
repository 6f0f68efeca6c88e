#include "dexhand/slip/gravity_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "dexhand/spatial/virtual_coefficient.hpp"

namespace dexhand::slip {

Wrench gravity_wrench(double theta, double phi, double mass, double g) {
  Wrench w = Wrench::Zero();
  const double W = mass * g;
  w(0) = -W * std::cos(theta) * std::sin(phi);
  w(1) = -W * std::sin(theta);
  w(2) = -W * std::cos(theta) * std::cos(phi);
  return w;
}

Eigen::Matrix3d gravity_hand_rotation(double theta, double phi) {
  return (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

double gravity_work(double theta, double phi, double mass, const Twist& desired, double g) {
  return virtual_coefficient(gravity_wrench(theta, phi, mass, g), desired);
}

GravityAngles gravity_strategy_angles(const Twist& desired) {
  if (!desired.allFinite()) {
    throw std::invalid_argument("gravity_strategy_angles: twist is not finite");
  }
  const Eigen::Vector3d v = desired.head<3>();
  const double n = v.norm();
  if (n == 0.0) {
    throw std::invalid_argument(
        "gravity_strategy_angles: the desired twist does not move the centroid (v = 0), so "
        "gravity does no work on it in any hand orientation (seed 000 eq. 3.6)");
  }
  GravityAngles a;
  a.theta = std::asin(std::clamp(-v.y() / n, -1.0, 1.0));
  a.phi = std::atan2(-v.x(), -v.z());
  a.max_work_per_weight = n;
  return a;
}

}  // namespace dexhand::slip
