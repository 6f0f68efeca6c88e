#pragma once
/// \file
/// WrenchProfile: an external force (at the object's centre of mass) and torque scaled by
/// a profile in time, the C++ twin of python/dexhand/sim/disturbances.py (Step, Ramp,
/// Pulse, Piecewise), so the C++ lock-step loop applies disturbances with no Python per
/// tick. Seed 004 §6.1 pulls the block "by an external force to the point of slippage",
/// §6.2 applies "an external torque to the block".

#include <vector>

#include <Eigen/Core>

namespace dexhand::sim {

struct WrenchProfile {
  enum class Kind { kStep, kRamp, kPulse, kPiecewise };
  Kind kind = Kind::kStep;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< N, at full scale
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N m, at full scale
  double start = 0.0;                                ///< s
  double duration = 0.0;                             ///< s (ramp, pulse)
  bool palm_frame = false;  ///< force and torque in the palm frame (turned with the wrist)
  std::vector<double> times, values;  ///< kPiecewise: increasing times (s), their scales

  /// \throws std::invalid_argument naming the field (the same rules as disturbances.py)
  void check() const;
  /// The profile at time \p t: step 0 / 1, ramp 0 -> 1 over duration then held, pulse 1 on
  /// [start, start + duration), piecewise linear interpolation held at both ends (numpy's
  /// interp, term for term).
  double scale(double t) const;
};

}  // namespace dexhand::sim
