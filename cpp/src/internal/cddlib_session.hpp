#pragma once
/// \file
/// The one way into cddlib (its GMP-rational build) for every module that uses it:
/// grasp/exact_lp, slip/twist_cone and envelop/exact_polyhedron. cddlib keeps global
/// constants (dd_zero, dd_one, ...) that dd_set_global_constants() sets, and it is not
/// documented as thread-safe; so the constants are set once per process (setting them
/// again re-initialises the rationals under any call in flight) and calls go one at a
/// time under one lock, whichever module makes them.

#include <mutex>

namespace dexhand::internal {

/// \brief Set cddlib's global constants on first use; return the lock to hold for the call.
/// Recursive, so a function that holds it may call another that takes it.
/// Not real-time safe (offline analysis only).
std::unique_lock<std::recursive_mutex> cddlib_session();

}  // namespace dexhand::internal
