#include "dexhand/sim/sim_parameters.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dexhand::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

template <class Params>
std::string SimParameter<Params>::range_text() const {
  std::ostringstream s;
  s << "[" << lo << ", ";
  if (std::isinf(hi)) {
    s << "inf";
  } else {
    s << hi;
  }
  s << (hi_closed ? "]" : ")");
  s << " " << unit;
  return s.str();
}

template <class Params>
void SimParameter<Params>::check(double v, const char* struct_name) const {
  if (accepts(v)) return;
  std::ostringstream s;
  s << struct_name << "." << member << " must be in " << range_text() << ", got " << v;
  throw std::invalid_argument(s.str());
}

template struct SimParameter<ActuatorParams>;
template struct SimParameter<SensorParams>;

// The numbers' reasons are in python/dexhand/sim/actuators.py and sensors.py (module docs).
const std::vector<SimParameter<ActuatorParams>>& actuator_parameters() {
  using P = ActuatorParams;
  static const std::vector<SimParameter<P>> rows = {
      {"time_constant", &P::time_constant, 0.0, kInf, true, "s", "pneumatic first-order lag (0 = none)"},
      {"max_rate", &P::max_rate, 0.0, kInf, true, "N/s", "slew limit of the actuator tension (inf = none)"},
      {"friction_offset", &P::friction_offset, 0.0, kInf, true, "N",
       "tension-independent Coulomb friction of each tendon"},
      {"friction_coefficient", &P::friction_coefficient, 0.0, kInf, true, "1",
       "tendon friction force per newton of tension"},
      {"joint_damping", &P::joint_damping, 0.0, kInf, true, "N m s/rad",
       "viscous joint damping, applied explicitly as -b qd"},
  };
  return rows;
}

const std::vector<SimParameter<SensorParams>>& sensor_parameters() {
  using P = SensorParams;
  static const std::vector<SimParameter<P>> rows = {
      {"joint_noise_std", &P::joint_noise_std, 0.0, kInf, false, "rad", "Hall-effect angle noise std"},
      {"joint_bias_std", &P::joint_bias_std, 0.0, kInf, false, "rad", "std of each joint's fixed angle bias"},
      {"joint_quantum", &P::joint_quantum, 0.0, kInf, false, "rad", "angle quantisation step (0 = none)"},
      {"velocity_cutoff_hz", &P::velocity_cutoff_hz, 0.0, kInf, false, "Hz",
       "low-pass cutoff of the velocity difference (0 = raw backward difference)"},
      {"tension_noise_std", &P::tension_noise_std, 0.0, kInf, false, "N", "tension sensor noise std"},
      {"tension_bias_std", &P::tension_bias_std, 0.0, kInf, false, "N", "std of each tendon's fixed tension bias"},
      {"tension_hysteresis", &P::tension_hysteresis, 0.0, kInf, false, "N", "half width of the play operator"},
      {"object_position_noise_std", &P::object_position_noise_std, 0.0, kInf, false, "m", "mocap position noise std"},
      {"object_orientation_noise_std", &P::object_orientation_noise_std, 0.0, kInf, false, "rad",
       "mocap orientation noise std"},
      {"object_velocity_noise_std", &P::object_velocity_noise_std, 0.0, kInf, false, "m/s and rad/s",
       "mocap velocity noise std"},
  };
  return rows;
}

}  // namespace dexhand::sim
