#pragma once
/// \file
/// The range of a finger's push along its contact normal that keeps its tendon tensions
/// within their limits when the rest of its command alone does not (issue 16: on the Utah
/// thumb a tangential lift loads the abduction flexor, which the push relieves).

#include "dexhand/control/tendon_allocator.hpp"
#include "dexhand/control/tick_context.hpp"

namespace dexhand {

/// \brief The range [lo, hi] within [0, 1] of s for which finger \p f's tendon tensions for
/// tau_f = base + s * push are within the limits: the 2 x 4 linear inequalities
/// -headroom_ext <= d0_j + s d1_j <= headroom_flex (d = A_f^-1 tau_f) of hybrid_force_scale,
/// with their lower bounds too. \return false if no s in [0, 1] is within.
/// \param base, push  the finger's joint torques (dim 4, N m).
/// NOT used by hybrid_law yet: keeping the push there where it brings the tangents back
/// catches the index pivot (seeds 1-3) but makes the can's pinch spin slide at the thumb
/// (test_controlled_pinch seed 0); see controlled_pivot.py's STATUS.
/// @note Real-time safe: no allocation, no locks, no I/O.
bool hybrid_push_range(const TendonAllocator& allocator, int f, const FingerVector& base,
                       const FingerVector& push, double& lo, double& hi) noexcept;

}  // namespace dexhand
