#pragma once
/// \file
/// The simulated hand's sensors, as the controller sees them: Hall-effect joint angles
/// (noise, fixed bias, quantisation) with velocities estimated from them, tendon tension
/// sensors (play-operator hysteresis, bias, noise) and a motion-capture stand-in for the
/// object (seed 004 sec. 6: "tendon sticking, hysteresis, sensor inaccuracies"). The loop's
/// implementation of python/dexhand/sim/sensors.py, which documents the models and stays
/// their readable reference (tests/python/test_sim_plant.py holds the two equal).
///
/// The noise is not drawn here: each read takes the standard normal draws of its tick
/// (from numpy generators, in blocks), so a seeded simulation draws exactly the streams
/// the Python models draw, and the two agree bit for bit on the noise.

#include <Eigen/Core>

#include "dexhand/control/hand_io.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand::sim {

/// Sensor noise settings (SensorParams in sensors.py documents each number).
struct SensorParams {
  double joint_noise_std = 0.0005;      ///< rad
  double joint_bias_std = 0.0;          ///< rad
  double joint_quantum = 0.0005;        ///< rad (0 = no quantisation)
  double velocity_cutoff_hz = 100.0;    ///< Hz (0 = raw backward difference)
  double tension_noise_std = 0.03;      ///< N
  double tension_bias_std = 0.1;        ///< N
  double tension_hysteresis = 0.2;      ///< N, half width of the play operator
  double object_position_noise_std = 0.0001;    ///< m
  double object_orientation_noise_std = 0.001;  ///< rad
  double object_velocity_noise_std = 0.0;       ///< m/s and rad/s
  /// \throws std::invalid_argument naming the field when one is negative or not finite.
  void check() const;
  /// Standard normal draws per tick of each sensor (what its read() consumes).
  int joint_draws() const { return joint_noise_std > 0.0 ? kNumJoints : 0; }
  int tension_draws() const { return tension_noise_std > 0.0 ? kNumTendons : 0; }
  int mocap_draws() const {
    return (object_position_noise_std > 0.0 || object_orientation_noise_std > 0.0 ? 6 : 0) +
           (object_velocity_noise_std > 0.0 ? 6 : 0);
  }
};

class JointSensors {
 public:
  /// \param[in] bias fixed per-joint bias (16, rad), drawn by the host once.
  JointSensors(const SensorParams& params, const JointVector& bias, double dt);
  /// Measured angles and estimated velocities from the true angles; once per tick.
  /// \param[in] normals joint_draws() standard normal draws of this tick.
  void read(const JointVector& q_true, const double* normals, JointVector& q, JointVector& qd);
  double alpha() const { return alpha_; }

 private:
  SensorParams params_;
  JointVector bias_;
  double dt_;
  double alpha_;
  bool first_ = true;
  JointVector last_q_ = JointVector::Zero();
  JointVector qd_ = JointVector::Zero();
};

class TensionSensors {
 public:
  /// \param[in] bias fixed per-tendon bias (32, N), drawn by the host once.
  TensionSensors(const SensorParams& params, const TendonVector& bias);
  /// Measured tensions from the true actuator tensions; once per tick.
  /// \param[in] normals tension_draws() standard normal draws of this tick.
  void read(const TendonVector& t_true, const double* normals, TendonVector& measured);
  /// The play operator's output of the last read (follows T with a dead band of +-h).
  const TendonVector& play() const { return play_; }

 private:
  SensorParams params_;
  TendonVector bias_;
  bool first_ = true;
  TendonVector play_ = TendonVector::Zero();
};

/// Object pose and twist in the palm frame, with optional noise.
class MotionCapture {
 public:
  explicit MotionCapture(const SensorParams& params) : params_(params) {}
  /// \param[in] quaternion (w, x, y, z), unit; normals: mocap_draws() draws of this tick.
  void read(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion,
            const Eigen::Vector3d& linear, const Eigen::Vector3d& angular, const double* normals,
            ObjectState& out) const;

 private:
  SensorParams params_;
};

/// Hamilton product of two (w, x, y, z) quaternions.
Eigen::Vector4d quaternion_multiply(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

}  // namespace dexhand::sim
