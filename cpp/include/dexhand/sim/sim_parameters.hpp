#pragma once
/// \file
/// The parameter tables of the simulator's plant structs (ActuatorParams, SensorParams):
/// one row per field with its name, member, allowed range, unit and a one-line doc.
/// ActuatorParams::check(), SensorParams::check() and the Python binding (the dicts
/// SimulatedHand takes, python/bindings/bind_sim.cpp) read these tables; a field added to a
/// struct without a row fails tests/cpp/sim/test_sim_parameters.cpp. There are no rules
/// tying several fields together today; one would be written here, beside the tables.

#include <string>
#include <vector>

#include "dexhand/sim/sensor_models.hpp"
#include "dexhand/sim/tendon_actuators.hpp"

namespace dexhand::sim {

/// One field of \p Params (all fields are doubles).
template <class Params>
struct SimParameter {
  const char* member;     ///< the field's name in the struct and in the binding's dict
  double Params::*field;  ///< the field
  /// Allowed range: lo <= v, and v <= hi (hi_closed) or v < hi. NaN is never accepted;
  /// hi = inf with hi_closed accepts inf (max_rate = inf is "no slew limit").
  double lo, hi;
  bool hi_closed;
  const char* unit;  ///< SI unit ("1" if none)
  const char* doc;   ///< one line

  bool accepts(double v) const noexcept { return v >= lo && (hi_closed ? v <= hi : v < hi); }
  /// "[0, inf] N/s", "[0, inf) rad" (inf excluded: finite).
  std::string range_text() const;
  /// \throws std::invalid_argument "STRUCT.MEMBER must be in RANGE, got V" unless
  /// accepts(v): the one message of check() and of the binding.
  void check(double v, const char* struct_name) const;
};

/// Every field of ActuatorParams, in declaration order.
const std::vector<SimParameter<ActuatorParams>>& actuator_parameters();
/// Every field of SensorParams, in declaration order.
const std::vector<SimParameter<SensorParams>>& sensor_parameters();

}  // namespace dexhand::sim
