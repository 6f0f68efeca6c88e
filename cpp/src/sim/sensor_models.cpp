#include "dexhand/sim/sensor_models.hpp"

#include "dexhand/sim/sim_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand::sim {

void SensorParams::check() const {
  for (const auto& row : sensor_parameters()) row.check(this->*row.field, "SensorParams");
}

JointSensors::JointSensors(const SensorParams& params, const JointVector& bias, double dt)
    : params_(params), bias_(bias), dt_(dt) {
  params_.check();
  const double fc = params_.velocity_cutoff_hz;
  alpha_ = fc <= 0.0 ? 1.0 : dt / (dt + 1.0 / (2.0 * M_PI * fc));
}

void JointSensors::read(const JointVector& q_true, const double* normals, JointVector& q,
                        JointVector& qd) {
  // The operations and their order are those of sensors.py (bit-identical results).
  q = params_.joint_bias_std > 0.0 ? JointVector(q_true + bias_) : q_true;
  if (params_.joint_noise_std > 0.0) {
    for (int i = 0; i < kNumJoints; ++i) q[i] += params_.joint_noise_std * normals[i];
  }
  if (params_.joint_quantum > 0.0) {
    const double inv = 1.0 / params_.joint_quantum;
    for (int i = 0; i < kNumJoints; ++i) q[i] = std::nearbyint(q[i] * inv) * params_.joint_quantum;
  }
  if (!first_) qd_ += alpha_ * ((q - last_q_) / dt_ - qd_);
  first_ = false;
  last_q_ = q;
  qd = qd_;
}

TensionSensors::TensionSensors(const SensorParams& params, const TendonVector& bias)
    : params_(params), bias_(bias) {
  params_.check();
}

void TensionSensors::read(const TendonVector& t_true, const double* normals,
                          TendonVector& measured) {
  const double h = params_.tension_hysteresis;
  if (first_ || h <= 0.0) {
    play_ = t_true;
  } else {
    play_ = play_.array().max(t_true.array() - h).min(t_true.array() + h).matrix();
  }
  first_ = false;
  measured = play_ + bias_;
  if (params_.tension_noise_std > 0.0) {
    for (int i = 0; i < kNumTendons; ++i) measured[i] += params_.tension_noise_std * normals[i];
  }
}

Eigen::Vector4d quaternion_multiply(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double w1 = a[0], x1 = a[1], y1 = a[2], z1 = a[3];
  const double w2 = b[0], x2 = b[1], y2 = b[2], z2 = b[3];
  return {w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
          w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2};
}

namespace {
// The unit quaternion (w, x, y, z) of a rotation vector (rad).
Eigen::Vector4d rotation_vector_quaternion(double v0, double v1, double v2) {
  const double a = std::pow(v0 * v0 + v1 * v1 + v2 * v2, 0.5);  // as sensors.py: x ** 0.5
  if (a < 1e-15) return {1.0, 0.5 * v0, 0.5 * v1, 0.5 * v2};
  const double s = std::sin(0.5 * a) / a;
  return {std::cos(0.5 * a), s * v0, s * v1, s * v2};
}
}  // namespace

void MotionCapture::read(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion,
                         const Eigen::Vector3d& linear, const Eigen::Vector3d& angular,
                         const double* normals, ObjectState& out) const {
  const double sp = params_.object_position_noise_std;
  const double so = params_.object_orientation_noise_std;
  const double sv = params_.object_velocity_noise_std;
  out.position = position;
  out.quaternion = quaternion;
  out.linear_velocity = linear;
  out.angular_velocity = angular;
  if (sp > 0.0 || so > 0.0) {
    if (sp > 0.0) {
      for (int i = 0; i < 3; ++i) out.position[i] += sp * normals[i];
    }
    if (so > 0.0) {
      // Unit times unit: unit (sensors.py does not renormalise either).
      out.quaternion = quaternion_multiply(
          rotation_vector_quaternion(so * normals[3], so * normals[4], so * normals[5]), quaternion);
    }
    normals += 6;
  }
  if (sv > 0.0) {
    for (int i = 0; i < 3; ++i) out.linear_velocity[i] += sv * normals[i];
    for (int i = 0; i < 3; ++i) out.angular_velocity[i] += sv * normals[3 + i];
  }
}

}  // namespace dexhand::sim
