#pragma once
/// \file
/// The grasp reflex (CLOSE; seed 004 sec. 6.1), beside the slip reflex: the grasp
/// fingers' tips move toward the object until the thumb's normal force passes a
/// threshold; then every set-point stops, and the fingertip stiffness holds the force
/// reached.

#include <array>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/tick_context.hpp"

namespace dexhand {

/// What persists between ticks of CLOSE.
struct GraspReflexState {
  std::array<Eigen::Vector3d, kNumFingers> setpoint = zero_per_finger<Eigen::Vector3d>();  ///< fingertip set-points (palm frame, m)
  bool started = false;  ///< set-points taken from the fingertips
  bool done = false;     ///< the thumb's force passed the threshold (debounced)
  int count = 0;         ///< consecutive ticks above the threshold
  /// Start over (entering CLOSE: set-points from the fingertips at the next tick).
  void reset() noexcept {
    started = false;
    done = false;
    count = 0;
  }
  /// Close again from where the set-points are (a lost grasp).
  void reopen() noexcept {
    done = false;
    count = 0;
  }
};

/// \brief One tick of the grasp reflex. Per grasp finger (the others: free_finger_law):
///   c*  <- c* + v_close dt (p_object - c*)/|.|  unless stopped (done, or its own normal
///          force above \p threshold), with |c* - tip| <= F_max / K (no wind-up);
///   F   = K (c* - tip) - D Jc qd, |F| <= F_max;   tau_f = g + C qd + Jc^T F - K_d,finger qd.
/// done after close_debounce_ticks consecutive ticks of the thumb in contact with a
/// normal force above \p threshold (N).
/// @note Real-time safe: no allocation, no locks, no I/O.
void grasp_reflex(const TickContext& ctx, const ControllerConfig& config, double threshold,
                  const JointVector& posture, GraspReflexState& state, LawOutput& out) noexcept;

}  // namespace dexhand
