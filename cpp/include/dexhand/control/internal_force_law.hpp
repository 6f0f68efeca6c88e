#pragma once
/// \file
/// The internal-force law of seed 003: first-order tracking of the internal (squeezing)
/// part of the contact forces with gain K_s,
///   f_h,cmd = f_h,des - K_s integral(e_h),  e_h = P_N (f_measured - f_desired),
/// with P_N the projector onto N(G) from grasp/internal_force_projector.hpp.

#include <array>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/grasp/internal_force_projector.hpp"

namespace dexhand {

/// What persists between ticks: integral(e_h), kept internal (palm-frame contact forces
/// of the four fingers, N s).
struct InternalForceState {
  FingerForces integral = FingerForces::Zero();
  void reset() noexcept { integral.setZero(); }
};

struct InternalForceOutput {
  FingerForces error = FingerForces::Zero();       ///< e_h (N)
  FingerForces correction = FingerForces::Zero();  ///< K_s integral(e_h) (N), to subtract
};

/// \brief One tick of the law for the contacts of the fingers in \p active.
/// \param[in] desired    the forces the distribution asked for (palm frame, N)
/// \param[in] saturated  the tendons saturated last tick: the error is then not the
///                       law's to fix, and the integral holds (anti-windup)
/// The integral is re-projected onto N(G) of this tick's G (an integral built under an
/// older G would push on the object as the contacts move) and bounded by
/// |K_s integral| <= max_internal_correction by scaling (it stays internal).
/// @note Real-time safe: no allocation, no locks, no I/O.
void internal_force_law(const TickContext& ctx, const ControllerConfig& config, unsigned active,
                        const std::array<Eigen::Vector3d, kNumFingers>& desired, bool saturated,
                        InternalForceState& state, InternalForceOutput& out) noexcept;

}  // namespace dexhand
