#include "dexhand/control/controller_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dexhand {

namespace {

void check(bool ok, const char* key, double value, const char* range) {
  if (ok) return;
  std::ostringstream s;
  s << "controller config: " << key << " = " << value << " is out of range (allowed: " << range
    << ")";
  throw std::invalid_argument(s.str());
}

void positive(double v, const char* key) { check(std::isfinite(v) && v > 0.0, key, v, "> 0"); }
void non_negative(double v, const char* key) {
  check(std::isfinite(v) && v >= 0.0, key, v, ">= 0");
}

}  // namespace

void ControllerConfig::validate(const HandModel& hand) const {
  check(std::isfinite(dt) && dt > 0.0 && dt <= 0.01, "dt", dt, "0 < dt <= 0.01 s");
  check(gravity.allFinite() && gravity.norm() < 100.0, "gravity", gravity.norm(),
        "finite, |g| < 100 m/s^2");
  check(pretension >= hand.tension_min().maxCoeff() && pretension < hand.tension_max().minCoeff(),
        "pretension", pretension, "[tendon T_min, T_max) of the hand");
  positive(max_tension_rate, "max_tension_rate");
  check(grasp_fingers > 0 && grasp_fingers < 16, "grasp_fingers", grasp_fingers,
        "a bit mask of fingers, 1..15");
  check(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "mu", mu, "0 < mu <= 2");
  check(cone_sides >= 3 && cone_sides <= 32, "cone_sides", cone_sides, "3..32");
  non_negative(f_min, "f_min");
  check(std::isfinite(f_max) && f_max > f_min, "f_max", f_max, "> f_min");
  check(std::isfinite(grip) && grip >= f_min && grip <= f_max, "grip", grip, "[f_min, f_max]");
  positive(kp_position, "kp_position");
  positive(kv_position, "kv_position");
  positive(kp_rotation, "kp_rotation");
  positive(kv_rotation, "kv_rotation");
  non_negative(ks_internal, "ks_internal");
  check(std::isfinite(ki_position) && ki_position >= 0.0 && ki_position < kv_position * kp_position,
        "ki_position", ki_position, "[0, kv_position * kp_position)");
  check(std::isfinite(ki_rotation) && ki_rotation >= 0.0 && ki_rotation < kv_rotation * kp_rotation,
        "ki_rotation", ki_rotation, "[0, kv_rotation * kp_rotation)");
  non_negative(qp_time_limit_us, "qp_time_limit_us");
  non_negative(grasp_stiffness, "grasp_stiffness");
  non_negative(grasp_damping, "grasp_damping");
  non_negative(object_rotation_stiffness, "object_rotation_stiffness");
  non_negative(object_rotation_damping, "object_rotation_damping");
  check(ks_internal * dt < 1.0, "ks_internal", ks_internal, "ks_internal * dt < 1 (stable)");
  non_negative(max_internal_correction, "max_internal_correction");
  positive(max_object_acceleration, "max_object_acceleration");
  non_negative(posture_kp, "posture_kp");
  non_negative(posture_kd, "posture_kd");
  positive(damping_lambda, "damping_lambda");
  non_negative(finger_kd, "finger_kd");
  positive(close_speed, "close_speed");
  positive(close_stiffness, "close_stiffness");
  non_negative(close_damping, "close_damping");
  positive(close_max_force, "close_max_force");
  positive(close_threshold, "close_threshold");
  check(close_debounce_ticks >= 1, "close_debounce_ticks", close_debounce_ticks, ">= 1");
  non_negative(hybrid_stiffness, "hybrid_stiffness");
  non_negative(hybrid_damping, "hybrid_damping");
  check(std::isfinite(hybrid_force_gain) && hybrid_force_gain >= 0.0 && hybrid_force_gain < 2.0,
        "hybrid_force_gain", hybrid_force_gain, "[0, 2)");
  check(std::isfinite(stale_after) && stale_after >= dt, "stale_after", stale_after, ">= dt");
  non_negative(joint_margin, "joint_margin");
  positive(max_joint_velocity, "max_joint_velocity");
  positive(max_tension_reading, "max_tension_reading");
  positive(max_object_distance, "max_object_distance");
  non_negative(joint_limit_stiffness, "joint_limit_stiffness");
  check(slip.threshold > 0.0 && slip.threshold < 5.0, "slip.threshold", slip.threshold, "(0, 5)");
  // The cross-field rule the config states (controller_config.hpp, config/daemon.yaml):
  // forces planned inside the cone |f_t|/f_n <= mu must not already look like slip.
  check(mu < slip.threshold, "mu", mu, "below slip.threshold (planned forces must not read as slip)");
  check(slip.hysteresis >= 0.0 && slip.hysteresis < 1.0, "slip.hysteresis", slip.hysteresis,
        "[0, 1)");
  check(slip.debounce_ticks >= 1, "slip.debounce_ticks", slip.debounce_ticks, ">= 1");
  non_negative(slip.raise_rate, "slip.raise_rate");
  non_negative(slip.decay_rate, "slip.decay_rate");
  check(slip.max_grip >= grip && slip.max_grip <= f_max, "slip.max_grip", slip.max_grip,
        "[grip, f_max]");
  check(contact.force_off >= 0.0 && contact.force_on > contact.force_off, "contact.force_on",
        contact.force_on, "> contact.force_off >= 0");
  positive(contact.max_gap, "contact.max_gap");
  positive(estimator.singular_threshold, "estimator.singular_threshold");
  non_negative(estimator.max_damping, "estimator.max_damping");
  non_negative(estimator.filter_hz, "estimator.filter_hz");
  check(std::abs(estimator.dt - dt) < 1e-12, "estimator.dt", estimator.dt, "equal to dt");
}

}  // namespace dexhand
