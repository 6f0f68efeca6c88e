#include "dexhand/sim/tendon_actuators.hpp"

#include "dexhand/sim/sim_parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand::sim {

void ActuatorParams::check() const {
  for (const auto& row : actuator_parameters()) row.check(this->*row.field, "ActuatorParams");
}

TendonActuators::TendonActuators(const TendonMatrix& R, const TendonVector& t_min,
                                 const TendonVector& t_max, const ActuatorParams& params)
    : R_(R), t_max_(t_max), params_(params), tension_(t_min), commanded_(t_min) {
  params_.check();
  friction_map_ = params_.friction_coefficient * R_.cwiseAbs();
  friction_offset_ = params_.friction_offset * R_.cwiseAbs().rowwise().sum();
}

const TendonVector& TendonActuators::command(const TendonVector& tension) {
  ++counters_.commands;
  bool bad = false;
  TendonVector next = tension;
  for (int i = 0; i < kNumTendons; ++i) {
    const double v = tension[i];
    if (!std::isfinite(v)) {
      ++counters_.nonfinite;
      next[i] = commanded_[i];  // keep the previous command of that tendon
    } else if (v < 0.0) {
      ++counters_.negative;
      next[i] = 0.0;
    } else if (v > t_max_[i]) {
      ++counters_.above_max;
      next[i] = t_max_[i];
    } else {
      continue;
    }
    ++counters_.per_tendon[static_cast<std::size_t>(i)];
    bad = true;
  }
  if (bad) ++counters_.rejected_commands;
  commanded_ = next;
  return commanded_;
}

const TendonVector& TendonActuators::update(double dt) {
  if (dt != dt_) {
    dt_ = dt;
    gain_ = params_.time_constant > 0.0 ? 1.0 - std::exp(-dt / params_.time_constant) : 1.0;
    rate_ = params_.max_rate * dt;
  }
  TendonVector step = (commanded_ - tension_) * gain_;
  if (std::isfinite(rate_)) step = step.cwiseMax(-rate_).cwiseMin(rate_);
  // The command is within [0, T_max] and the step moves toward it by at most the whole
  // distance, so T stays within [0, T_max] without a saturation.
  tension_ += step;
  return tension_;
}

void TendonActuators::torque_and_friction(JointVector& tau, JointVector& friction) const {
  tau.noalias() = R_ * tension_;
  friction.noalias() = friction_map_ * tension_;
  friction += friction_offset_;
}

ElastoPlasticFriction::ElastoPlasticFriction(const JointVector& inverse_inertia, double dt,
                                             double stiffness_ratio, double damping_ratio)
    : dt_(dt), stiffness_ratio_(stiffness_ratio), damping_ratio_(damping_ratio) {
  if (!(dt > 0.0)) throw std::invalid_argument("ElastoPlasticFriction: dt must be > 0");
  set_inertia(inverse_inertia);
}

void ElastoPlasticFriction::set_inertia(const JointVector& inverse_inertia) {
  const JointVector inertia = inverse_inertia.cwiseInverse();
  k_ = stiffness_ratio_ * inertia / (dt_ * dt_);
  inv_k_ = k_.cwiseInverse();
  c_ = damping_ratio_ * inertia / dt_;
}

JointVector ElastoPlasticFriction::torque(const JointVector& qd, const JointVector& bound) {
  const JointVector zmax = bound.cwiseProduct(inv_k_);
  z_ = (z_ + qd * dt_).cwiseMax(-zmax).cwiseMin(zmax);
  return -k_.cwiseProduct(z_) - c_.cwiseProduct(qd);
}

}  // namespace dexhand::sim
