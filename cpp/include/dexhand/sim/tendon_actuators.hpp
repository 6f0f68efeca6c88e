#pragma once
/// \file
/// The simulated hand's 32 tendon actuators and tendon friction: the loop's implementation
/// of the models that python/dexhand/sim/actuators.py documents and keeps as the readable
/// reference (tests/python/test_sim_plant.py holds the two equal tick by tick).
///
/// Per tick: command check (non-finite entries keep the previous command, negative ones
/// become 0, ones above T_max become T_max; all counted), a first-order pneumatic lag with
/// a slew limit, then tau = R T and the Coulomb friction bound |R| (f0 + mu T) on the joints
/// (seed 004 sec. 6 names tendon sticking and hysteresis).

#include <array>
#include <cstdint>

#include "dexhand/model/hand_model.hpp"

namespace dexhand::sim {

/// Actuator and tendon-friction parameters (all assumed; ActuatorParams in actuators.py
/// documents each number).
struct ActuatorParams {
  double time_constant = 0.005;        ///< s, first-order lag (0 = none)
  double max_rate = 5000.0;            ///< N/s, slew limit (inf = none)
  double friction_offset = 0.02;       ///< N, tension-independent Coulomb friction per tendon
  double friction_coefficient = 0.03;  ///< friction force per newton of tension
  double joint_damping = 3e-4;         ///< N m s/rad, viscous, applied explicitly
  /// \throws std::invalid_argument naming the field when one is negative or NaN.
  void check() const;
  bool has_friction() const { return friction_offset > 0.0 || friction_coefficient > 0.0; }
};

/// How many command entries were not applied as sent (since construction).
struct CommandCounters {
  std::int64_t nonfinite = 0;
  std::int64_t negative = 0;
  std::int64_t above_max = 0;
  std::int64_t commands = 0;
  std::int64_t rejected_commands = 0;  ///< commands with at least one bad entry
  std::array<std::int64_t, kNumTendons> per_tendon{};
  std::int64_t total() const { return nonfinite + negative + above_max; }
};

class TendonActuators {
 public:
  /// \param[in] R tendon routing (16 x 32, tau = R T); t_min / t_max tension limits (32, N).
  /// The actuators start at t_min. \throws std::invalid_argument on bad parameters.
  TendonActuators(const TendonMatrix& R, const TendonVector& t_min, const TendonVector& t_max,
                  const ActuatorParams& params);

  /// Check and latch a command (32, N); returns what will be applied.
  const TendonVector& command(const TendonVector& tension);
  /// Advance the actuators by dt (s) toward the latched command; returns T (32, N).
  const TendonVector& update(double dt);
  /// tau = R T (16, N m) and the joint friction bound |R| (f0 + mu T) (16, N m).
  void torque_and_friction(JointVector& tau, JointVector& friction) const;

  const TendonVector& tension() const { return tension_; }
  const TendonVector& commanded() const { return commanded_; }
  /// Jump the actuators to a tension (as if it had been reached before now).
  void set_tension(const TendonVector& tension) { tension_ = tension; }
  const CommandCounters& counters() const { return counters_; }
  const ActuatorParams& params() const { return params_; }
  const TendonMatrix& R() const { return R_; }

 private:
  TendonMatrix R_;
  TendonMatrix friction_map_;  ///< mu |R|
  JointVector friction_offset_;  ///< f0 |R| 1
  TendonVector t_max_;
  ActuatorParams params_;
  TendonVector tension_;
  TendonVector commanded_;
  CommandCounters counters_;
  double dt_ = -1.0;
  double gain_ = 1.0;
  double rate_ = 0.0;
};

/// Coulomb friction with sticking for an explicit time step (a bristle model): per joint
/// the deflection z follows the joint, z += qd dt, held within +-F / k; the torque is
/// -k z - c qd. k = stiffness_ratio I / dt^2 and c = damping_ratio I / dt with
/// I = 1 / (M^-1)_jj keep the explicit 1 ms step stable (actuators.py derives it).
class ElastoPlasticFriction {
 public:
  ElastoPlasticFriction(const JointVector& inverse_inertia, double dt, double stiffness_ratio = 0.1,
                        double damping_ratio = 0.05);
  /// New gains from diag(M^-1(q)) (16, 1/(kg m^2)), as the posture changes.
  void set_inertia(const JointVector& inverse_inertia);
  /// Friction torque (16, N m) for true joint velocities and bounds F (a zero bound relaxes
  /// the bristle: joints resting on a limit get none).
  JointVector torque(const JointVector& qd, const JointVector& bound);
  const JointVector& deflection() const { return z_; }

 private:
  double dt_;
  double stiffness_ratio_;
  double damping_ratio_;
  JointVector k_, inv_k_, c_;
  JointVector z_ = JointVector::Zero();
};

}  // namespace dexhand::sim
