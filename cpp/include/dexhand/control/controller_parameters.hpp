#pragma once
/// \file
/// The parameter table of ControllerConfig (with its slip, contact and estimator
/// sections): one row per field with its name, type, allowed range, unit and a one-line
/// doc. ControllerConfig::validate(), the daemon's YAML reader, the Python binding and
/// the checked config/daemon.yaml all read this table; the rules that tie several fields
/// together are written once, in check_controller_rules().

#include <string>
#include <vector>

#include "dexhand/control/controller_config.hpp"

namespace dexhand {

/// A field's section of ControllerConfig.
enum class ConfigSection { kController, kSlip, kContact, kEstimator };

struct ConfigParameter {
  enum class Type { kDouble, kInt, kUnsigned, kString, kVector3 };
  ConfigSection section;
  const char* member;  ///< the field's name in its section's struct
  Type type;
  /// Allowed range of a number (of each component of a vector): lo < v (lo <= v if
  /// !lo_open), v < hi (v <= hi if !hi_open); integers must be whole. Strings: non-empty.
  double lo, hi;
  bool lo_open, hi_open;
  const char* unit;  ///< SI unit ("1" if none)
  const char* doc;   ///< one line
  /// Whether the daemon's file sets it (dt and estimator.dt follow daemon.rate_hz).
  bool in_file;
  void* (*field)(void* section_struct);

  /// "kp_position", "slip.threshold", ...
  std::string name() const;
  /// Whether \p v is in the range (and whole for integer types).
  bool accepts(double v) const noexcept;
  /// "(0, 100000] 1/s^2", "an integer in [3, 32]", ...
  std::string range_text() const;
  /// \throws std::invalid_argument "controller config: NAME = V is out of range (allowed:
  /// RANGE)" unless accepts(v): the one message of validate(), the YAML reader and the binding.
  void check(double v) const;
  /// The field in \p c.
  void* field_in(ControllerConfig& c) const;
};

/// Every field of ControllerConfig and its sections, in declaration order.
const std::vector<ConfigParameter>& controller_parameters();
/// The row named \p name ("slip.threshold"), or nullptr.
const ConfigParameter* find_controller_parameter(const std::string& name);

/// \brief The one-field ranges of the table, each field against its own row.
/// \throws std::invalid_argument "controller config: NAME = V is out of range (allowed: RANGE)".
void check_controller_ranges(const ControllerConfig& c);
/// \brief The rules that tie fields together (ks_internal dt < 1, ki < kv kp, f_min < f_max,
/// grip in [f_min, f_max], slip.max_grip in [grip, f_max], contact.force_on > force_off,
/// stale_after >= dt, estimator.dt = dt, pretension within the hand's tendon limits, ...).
/// \throws std::invalid_argument naming the field, its value and the rule.
void check_controller_rules(const ControllerConfig& c, const HandModel& hand);

}  // namespace dexhand
