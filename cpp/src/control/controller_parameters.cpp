#include "dexhand/control/controller_parameters.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dexhand {

namespace {

using T = ConfigParameter::Type;
using S = ConfigSection;

// Row macros: section struct, section, member, type, [lo or (lo, hi] or hi), unit, doc.
// CC = closed-closed, OC = open-closed, CO = closed-open, OO = open-open.
#define ROW(Struct, section, member, type, lo, hi, lo_open, hi_open, unit, doc, in_file)        \
  ConfigParameter {                                                                           \
    section, #member, type, lo, hi, lo_open, hi_open, unit, doc, in_file,                     \
        [](void* s) -> void* { return &static_cast<Struct*>(s)->member; }                     \
  }
#define CC(St, sec, m, t, lo, hi, unit, doc) ROW(St, sec, m, t, lo, hi, false, false, unit, doc, true)
#define OC(St, sec, m, t, lo, hi, unit, doc) ROW(St, sec, m, t, lo, hi, true, false, unit, doc, true)
#define CO(St, sec, m, t, lo, hi, unit, doc) ROW(St, sec, m, t, lo, hi, false, true, unit, doc, true)
#define OO(St, sec, m, t, lo, hi, unit, doc) ROW(St, sec, m, t, lo, hi, true, true, unit, doc, true)
#define C_(...) CC(ControllerConfig, S::kController, __VA_ARGS__)
#define O_(...) OC(ControllerConfig, S::kController, __VA_ARGS__)

const char* section_prefix(ConfigSection s) {
  switch (s) {
    case S::kSlip: return "slip.";
    case S::kContact: return "contact.";
    case S::kEstimator: return "estimator.";
    case S::kController:
    default: return "";
  }
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void refuse(const std::string& key, const std::string& value, const std::string& allowed) {
  throw std::invalid_argument("controller config: " + key + " = " + value +
                              " is out of range (allowed: " + allowed + ")");
}

}  // namespace

std::string ConfigParameter::name() const { return std::string(section_prefix(section)) + member; }

bool ConfigParameter::accepts(double v) const noexcept {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  if ((type == Type::kInt || type == Type::kUnsigned) && v != std::floor(v)) return false;
  return true;
}

std::string ConfigParameter::range_text() const {
  if (type == Type::kString) return "a non-empty string";
  std::ostringstream s;
  if (type == Type::kInt || type == Type::kUnsigned) {
    s << "an integer in [" << number_text(lo) << ", " << number_text(hi) << "]";
  } else {
    if (type == Type::kVector3) s << "three numbers, each in ";
    s << (lo_open ? "(" : "[") << number_text(lo) << ", " << number_text(hi) << (hi_open ? ")" : "]");
  }
  if (std::string(unit) != "1") s << " " << unit;
  return s.str();
}

void ConfigParameter::check(double v) const {
  if (!accepts(v)) refuse(name(), number_text(v), range_text());
}

void* ConfigParameter::field_in(ControllerConfig& c) const {
  switch (section) {
    case S::kSlip: return field(&c.slip);
    case S::kContact: return field(&c.contact);
    case S::kEstimator: return field(&c.estimator);
    case S::kController:
    default: return field(&c);
  }
}

const std::vector<ConfigParameter>& controller_parameters() {
  static const std::vector<ConfigParameter> rows = {
      ROW(ControllerConfig, S::kController, dt, T::kDouble, 0.0, 0.01, true, false, "s",
          "tick period (the daemon sets it to 1 / daemon.rate_hz)", false),
      C_(object, T::kString, 0.0, 0.0, "1",
         "the grasped object: a bundled name (block, cassette, card, soda_can, sphere, pen) or a URDF path"),
      C_(gravity, T::kVector3, -100.0, 100.0, "m/s^2", "gravity in the palm frame (the wrist's orientation), |g| < 100"),
      C_(pretension, T::kDouble, 0.0, 100.0, "N", "tension in every tendon of the safe command, within the hand's [T_min, T_max)"),
      C_(max_tension_rate, T::kDouble, 1.0, 1e6, "N/s", "rate limit of each commanded tension"),
      C_(grasp_fingers, T::kUnsigned, 1.0, 15.0, "1", "fingers in the grasp, bit f for finger f: thumb 1, index 2, middle 4, ring 8"),
      O_(mu, T::kDouble, 0.0, 2.0, "1", "friction coefficient of the force distribution's cones (keep it below slip.threshold)"),
      C_(cone_sides, T::kInt, 3.0, 32.0, "1", "sides of the linearised friction pyramids"),
      C_(f_min, T::kDouble, 0.0, 100.0, "N", "least normal force per contact in the distribution (< f_max)"),
      O_(f_max, T::kDouble, 0.0, 200.0, "N", "most normal force per contact (> f_min)"),
      C_(grip, T::kDouble, 0.0, 200.0, "N", "nominal grip: desired normal force of the internal force, in [f_min, f_max]"),
      O_(kp_position, T::kDouble, 0.0, 1e5, "1/s^2", "K_u of the object position (seed 003)"),
      O_(kv_position, T::kDouble, 0.0, 1e4, "1/s", "K_v of the object position (seed 003)"),
      O_(kp_rotation, T::kDouble, 0.0, 1e5, "1/s^2", "K_u of the object orientation (seed 003)"),
      O_(kv_rotation, T::kDouble, 0.0, 1e4, "1/s", "K_v of the object orientation (seed 003)"),
      C_(ks_internal, T::kDouble, 0.0, 1e4, "1/s", "K_s of the internal force error (seed 003); ks_internal * dt < 1"),
      C_(ki_position, T::kDouble, 0.0, 1e6, "1/s^3", "integral action on the object position error; < kv_position * kp_position"),
      C_(ki_rotation, T::kDouble, 0.0, 1e6, "1/s^3", "integral action on the object rotation error; < kv_rotation * kp_rotation"),
      C_(grasp_stiffness, T::kDouble, 0.0, 1e5, "N/m", "fingertip stiffness per grasp finger in HOLD and MANIPULATE (seed 004 sec. 6)"),
      C_(grasp_damping, T::kDouble, 0.0, 1e3, "N s/m", "fingertip damping per grasp finger"),
      C_(grasp_stiffness_rolling, T::kInt, 0.0, 1.0, "1", "fingertip stiffness toward: 0 the contact point captured on the object at HOLD, 1 the current contact carried by the object's pose error (rolling fingertips)"),
      C_(line_contact_thickness, T::kDouble, 0.0, 0.01, "m", "a grasp contact opposing the other two across an object thinner than this is planned on their line by the force distribution (round tips on a thin plate; 0 = off)"),
      C_(line_roll_stiffness, T::kDouble, 0.0, 1e5, "N/m", "thin plate across one contact against two: null-space pull on the lone tip's centre toward the reference's tilt about the two's line, per m of arc (0 = off)"),
      C_(line_roll_damping, T::kDouble, 0.0, 1e3, "N s/m", "damping of that pull on the tilt rate about the line (0 = off)"),
      C_(object_rotation_stiffness, T::kDouble, 0.0, 100.0, "N m/rad", "object rotational stiffness added to the distributed wrench"),
      C_(object_rotation_damping, T::kDouble, 0.0, 10.0, "N m s/rad", "object rotational damping added to the distributed wrench"),
      C_(max_internal_correction, T::kDouble, 0.0, 100.0, "N", "bound on |K_s integral e_h|"),
      O_(max_object_acceleration, T::kDouble, 0.0, 1e3, "m/s^2", "bound on the commanded object acceleration (and rad/s^2)"),
      C_(qp_time_limit_us, T::kDouble, 0.0, 1e4, "us", "wall-clock bound on one force-distribution solve (0 = none)"),
      C_(tendon_rows, T::kInt, 0.0, 2.0, "1", "the force distribution keeps every grasp finger's tendons within their limits (rows of the QP): 1 hard (solved again without them when infeasible), 2 soft (one solve, exceeded least when they cannot all be met; unfinished), 0 off"),
      C_(tendon_margin, T::kDouble, 0.0, 45.0, "N", "tension kept free below T_max by the tendon-aware distribution"),
      C_(posture_kp, T::kDouble, 0.0, 100.0, "N m/rad", "null-space posture stiffness toward the posture captured at the mode change"),
      C_(posture_kd, T::kDouble, 0.0, 10.0, "N m s/rad", "null-space posture damping"),
      O_(damping_lambda, T::kDouble, 0.0, 1.0, "m/rad", "damping of the per-finger pseudo-inverses near a singularity"),
      C_(finger_kd, T::kDouble, 0.0, 10.0, "N m s/rad", "joint damping of the fingers not in the grasp"),
      O_(close_speed, T::kDouble, 0.0, 10.0, "m/s", "CLOSE: fingertip set-point speed toward the object"),
      O_(close_stiffness, T::kDouble, 0.0, 1e5, "N/m", "CLOSE: fingertip stiffness"),
      C_(close_damping, T::kDouble, 0.0, 1e3, "N s/m", "CLOSE: fingertip damping"),
      O_(close_max_force, T::kDouble, 0.0, 100.0, "N", "CLOSE: bound on a closing fingertip force"),
      O_(close_threshold, T::kDouble, 0.0, 100.0, "N", "CLOSE: the thumb's normal force that ends closing"),
      C_(close_debounce_ticks, T::kInt, 1.0, 10000.0, "1", "CLOSE: ticks the thumb's force must stay above the threshold"),
      C_(hybrid_stiffness, T::kDouble, 0.0, 1e5, "N/m", "HYBRID: stiffness along position-controlled axes (F = K dx)"),
      C_(hybrid_damping, T::kDouble, 0.0, 1e3, "N s/m", "HYBRID: damping"),
      CO(ControllerConfig, S::kController, hybrid_force_gain, T::kDouble, 0.0, 2.0, "1",
         "HYBRID: proportional gain on the force error (stable below 2)"),
      C_(joint_hold_kp, T::kDouble, 0.0, 100.0, "N m/rad", "HYBRID joint tasks (seed 001 P/T-fingers): stiffness of the position-controlled joints"),
      C_(joint_hold_kd, T::kDouble, 0.0, 10.0, "N m s/rad", "HYBRID joint tasks: damping of the position-controlled joints"),
      C_(joint_torque_damping, T::kDouble, 0.0, 10.0, "N m s/rad", "HYBRID joint tasks: viscous damping of the torque-controlled joints"),
      O_(stale_after, T::kDouble, 0.0, 1.0, "s", "a state older than this is stale: safe command (>= dt)"),
      C_(joint_margin, T::kDouble, 0.0, 3.2, "rad", "q beyond the joint limits by more is rejected"),
      O_(max_joint_velocity, T::kDouble, 0.0, 1e4, "rad/s", "|qd| above is rejected"),
      O_(max_tension_reading, T::kDouble, 0.0, 1e4, "N", "a tension reading above (or below -5 N) is rejected"),
      O_(max_object_distance, T::kDouble, 0.0, 10.0, "m", "an object farther from the palm is rejected"),
      C_(joint_limit_stiffness, T::kDouble, 0.0, 100.0, "N m/rad", "push back within 0.05 rad of a joint limit"),
      OO(SlipReflexConfig, S::kSlip, threshold, T::kDouble, 0.0, 5.0, "1", "|f_t| / f_n above which the slip reflex fires (seed 004: 0.35)"),
      CO(SlipReflexConfig, S::kSlip, hysteresis, T::kDouble, 0.0, 1.0, "1", "a firing finger releases below threshold * (1 - hysteresis)"),
      CC(SlipReflexConfig, S::kSlip, debounce_ticks, T::kInt, 1.0, 10000.0, "1", "ticks a crossing must persist before it counts"),
      CC(SlipReflexConfig, S::kSlip, raise_rate, T::kDouble, 0.0, 1e4, "N/s", "grip rise while any finger fires"),
      CC(SlipReflexConfig, S::kSlip, decay_rate, T::kDouble, 0.0, 1e4, "N/s", "grip decay toward the nominal grip after"),
      CC(SlipReflexConfig, S::kSlip, max_grip, T::kDouble, 0.0, 200.0, "N", "the grip never exceeds this; in [grip, f_max]"),
      CC(SlipReflexConfig, S::kSlip, min_normal_force, T::kDouble, 0.0, 100.0, "N", "contacts with a smaller normal force are not judged"),
      OC(ContactTrackerConfig, S::kContact, force_on, T::kDouble, 0.0, 100.0, "N", "estimated normal force above which a finger is in contact (> force_off)"),
      CC(ContactTrackerConfig, S::kContact, force_off, T::kDouble, 0.0, 100.0, "N", "... and below which it is out again"),
      OC(ContactTrackerConfig, S::kContact, max_gap, T::kDouble, 0.0, 1.0, "m", "a finger farther than this from the object is never in contact"),
      OC(TendonForceEstimatorConfig, S::kEstimator, singular_threshold, T::kDouble, 0.0, 1.0, "m/rad",
         "smallest singular value of a finger Jacobian below which it is near-singular"),
      CC(TendonForceEstimatorConfig, S::kEstimator, max_damping, T::kDouble, 0.0, 1.0, "m/rad", "damping at a singularity"),
      CC(TendonForceEstimatorConfig, S::kEstimator, filter_hz, T::kDouble, 0.0, 1000.0, "Hz", "low-pass cut-off of the force estimate (0 = off)"),
      ROW(TendonForceEstimatorConfig, S::kEstimator, dt, T::kDouble, 0.0, 0.01, true, false, "s",
          "tick period, equal to dt", false),
  };
  return rows;
}

#undef ROW
#undef CC
#undef OC
#undef CO
#undef OO
#undef C_
#undef O_

const ConfigParameter* find_controller_parameter(const std::string& name) {
  for (const auto& p : controller_parameters()) {
    if (p.name() == name) return &p;
  }
  return nullptr;
}

void check_controller_ranges(const ControllerConfig& config) {
  ControllerConfig& c = const_cast<ControllerConfig&>(config);  // read only
  for (const auto& p : controller_parameters()) {
    void* f = p.field_in(c);
    switch (p.type) {
      case T::kDouble: {
        const double v = *static_cast<const double*>(f);
        if (!p.accepts(v)) refuse(p.name(), number_text(v), p.range_text());
        break;
      }
      case T::kInt: {
        const int v = *static_cast<const int*>(f);
        if (!p.accepts(v)) refuse(p.name(), std::to_string(v), p.range_text());
        break;
      }
      case T::kUnsigned: {
        const unsigned v = *static_cast<const unsigned*>(f);
        if (!p.accepts(v)) refuse(p.name(), std::to_string(v), p.range_text());
        break;
      }
      case T::kString:
        if (static_cast<const std::string*>(f)->empty()) refuse(p.name(), "''", p.range_text());
        break;
      case T::kVector3: {
        const Eigen::Vector3d& v = *static_cast<const Eigen::Vector3d*>(f);
        for (int i = 0; i < 3; ++i) {
          if (!p.accepts(v[i])) {
            std::ostringstream s;
            s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
            refuse(p.name(), s.str(), p.range_text());
          }
        }
        break;
      }
    }
  }
}

void check_controller_rules(const ControllerConfig& c, const HandModel& hand) {
  auto rule = [](bool ok, const char* key, double value, const char* what) {
    if (!ok) refuse(key, number_text(value), what);
  };
  rule(c.gravity.norm() < 100.0, "gravity", c.gravity.norm(), "|g| < 100 m/s^2");
  rule(c.pretension >= hand.tension_min().maxCoeff() && c.pretension < hand.tension_max().minCoeff(),
       "pretension", c.pretension, "[tendon T_min, T_max) of the hand");
  rule(c.f_max > c.f_min, "f_max", c.f_max, "> f_min");
  rule(c.grip >= c.f_min && c.grip <= c.f_max, "grip", c.grip, "[f_min, f_max]");
  rule(c.ks_internal * c.dt < 1.0, "ks_internal", c.ks_internal, "ks_internal * dt < 1 (stable)");
  rule(c.ki_position < c.kv_position * c.kp_position, "ki_position", c.ki_position,
       "[0, kv_position * kp_position)");
  rule(c.ki_rotation < c.kv_rotation * c.kp_rotation, "ki_rotation", c.ki_rotation,
       "[0, kv_rotation * kp_rotation)");
  rule(c.stale_after >= c.dt, "stale_after", c.stale_after, ">= dt");
  // The rule controller_config.hpp and config/daemon.yaml state: forces planned inside the
  // cone |f_t|/f_n <= mu must not already read as slip.
  rule(c.mu < c.slip.threshold, "mu", c.mu,
       "below slip.threshold (planned forces must not read as slip)");
  rule(c.slip.max_grip >= c.grip && c.slip.max_grip <= c.f_max, "slip.max_grip", c.slip.max_grip,
       "[grip, f_max]");
  rule(c.contact.force_on > c.contact.force_off, "contact.force_on", c.contact.force_on,
       "> contact.force_off >= 0");
  rule(std::abs(c.estimator.dt - c.dt) < 1e-12, "estimator.dt", c.estimator.dt, "equal to dt");
}

}  // namespace dexhand
