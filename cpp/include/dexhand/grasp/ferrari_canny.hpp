#pragma once
/// \file
/// The Ferrari-Canny grasp quality (Ferrari and Canny 1992, recalled in seed 003): the
/// magnitude of the largest worst-case disturbance wrench the grasp resists, L1 variant
/// (the sum of the contact normal forces is at most 1). With linearised cones, the set of
/// object wrenches the contacts can apply is the convex hull of the primitive wrenches
/// G_i v_ij (v_ij the pyramid edges with f_n = 1); epsilon is the distance from the
/// origin to the boundary of that hull (0 if the origin is not strictly inside). The
/// hull is computed by qhull (libqhull_r).
///
/// Moments are divided by a length rho (m) so that epsilon is one number in N:
/// wrench coordinates [f; m / rho]. The default rho is the largest distance from the
/// object origin to a contact.

#include <Eigen/Core>

#include "dexhand/grasp/friction_cone.hpp"
#include "dexhand/grasp/grasp.hpp"

namespace dexhand {

struct FerrariCannyOptions {
  int cone_sides = 8;                           ///< L >= 3
  PyramidKind kind = PyramidKind::kInscribed;   ///< which pyramid linearises the cones
  double torque_length = 0.0;                   ///< rho (m); <= 0: the default above
};

/// \brief The primitive wrenches [f; m / rho] (6 x K), K = sum of num_pyramid_generators.
/// \throws std::invalid_argument if cone_sides < 3.
Eigen::MatrixXd primitive_wrenches(const Grasp& grasp, const FerrariCannyOptions& options = {});

/// The torque length rho the options resolve to for \p grasp (m).
double torque_length(const Grasp& grasp, const FerrariCannyOptions& options = {});

/// \brief Distance (in the units of \p W) from the origin to the boundary of the convex
/// hull of the columns of \p W (6 x K); 0 if the hull is flat (affine rank < 6, e.g.
/// every contact shares one normal, so n . f = 1 on every primitive wrench) or does not
/// contain the origin strictly. No force-closure decision: see ferrari_canny().
/// Not real-time safe (allocates; qhull).
/// \throws std::runtime_error only if qhull fails on a full-dimensional set both with
///         and without joggling (not seen).
double wrench_hull_epsilon(const Eigen::MatrixXd& W);

/// \brief Ferrari-Canny epsilon, L1 (N, with moments scaled by 1/rho). 0 exactly when the
/// grasp is not force closure (force_closure.hpp, the exact decision, also when it is
/// undecided), so that ferrari_canny > 0 iff is_force_closure. For a force-closure grasp:
/// wrench_hull_epsilon of the primitive wrenches with cone_sides sides; if that hull
/// misses the origin (closure needs finer pyramids), with the sides that certified closure
/// (whose inscribed hull contains the origin), then twice those (up to 64), for qhull's
/// rounding; a margin below that returns 0.
/// Never raises for a valid grasp. Not real-time safe (allocates; exact LPs; qhull).
/// \throws std::invalid_argument if cone_sides < 3.
double ferrari_canny(const Grasp& grasp, const FerrariCannyOptions& options = {});

}  // namespace dexhand
