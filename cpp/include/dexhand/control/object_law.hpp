#pragma once
/// \file
/// The object law of seed 003 (Li, Hsu and Sastry 1989, computed torque on the object):
/// the object acceleration the grasp must produce to follow a reference, and the wrench
/// the contact forces must apply for it, G f = M_o a + N_o - w_gravity.

#include <Eigen/Geometry>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/model/object_model.hpp"

namespace dexhand {

/// The desired object trajectory at this instant (palm frame).
struct ObjectReference {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Twist6 twist = Twist6::Zero();         ///< [v; w] (m/s, rad/s)
  Twist6 acceleration = Twist6::Zero();  ///< [v'; w'] (m/s^2, rad/s^2)
};

/// What persists between ticks: the integrals of the pose error (clamped, anti-windup).
struct ObjectLawState {
  Eigen::Vector3d position_integral = Eigen::Vector3d::Zero();  ///< integral of e_p (m s)
  Eigen::Vector3d rotation_integral = Eigen::Vector3d::Zero();  ///< integral of e_r (rad s)
  void reset() noexcept {
    position_integral.setZero();
    rotation_integral.setZero();
  }
};

struct ObjectLawOutput {
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  ///< e_p = p - p_ref (m)
  Eigen::Vector3d rotation_error = Eigen::Vector3d::Zero();  ///< e_r: rotation vector of R R_ref^T (rad)
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();   ///< a (m/s^2), commanded
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  ///< alpha (rad/s^2), commanded
  /// [f; m] (N, N m, palm axes, about the object origin) the contact forces must apply.
  Twist6 wrench = Twist6::Zero();
};

/// Rotation vector of R (the axis times the angle), R = exp([w]x).
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) noexcept;

/// \brief The rotational stiffness's shape, W = S / lambda_max(S) (3 x 3, symmetric, 0 <= W <= I),
/// with S = sum_i (|d_i|^2 I - d_i d_i^T) over the grasp fingers in contact (\p fingers, bit f
/// for finger f), d_i their contact points less the points' centroid (palm frame, m):
/// the moment block of G G^T for point contacts less its force coupling (the Schur
/// complement), i.e. the rotational stiffness that equal springs at the contacts give, scaled
/// so that the best-levered axis keeps the configured stiffness. About a line the contacts
/// lie on (a card pinched at its mid-line: contacts 0.76 mm apart across it, 27 mm along
/// it) W is ~0: the grasp has no lever there and the law does not ask for a torque it
/// cannot give. Identity with fewer than two contacts.
/// @note Real-time safe: no allocation, no locks, no I/O.
Eigen::Matrix3d contact_lever_weight(const TickContext& ctx, unsigned fingers) noexcept;

/// \brief Seed 003's object law:
///   a     = a_ref - K_v e_v - K_u e_p - K_i integral(e_p)   (a_ref and the reference
///   alpha = alpha_ref - K_v e_w - K_u e_r - K_i integral(e_r)  velocity feed-forward only
///                                                              if \p feed_forward),
/// each bounded by max_object_acceleration (the integral terms too, anti-windup), and
///   wrench = [m (a - g); I alpha + w x I w - W (K_rs e_r + D_rs e_w)]
/// (K_rs, D_rs: object_rotation_stiffness and _damping, an addition to seed 003; W:
/// contact_lever_weight of the grasp fingers in contact).
/// HOLD passes feed_forward = false: regulation to the captured pose, a_ref = 0.
/// @note Real-time safe: no allocation, no locks, no I/O.
void object_law(const TickContext& ctx, const ControllerConfig& config, const ObjectModel& object,
                const ObjectReference& reference, bool feed_forward, ObjectLawState& state,
                ObjectLawOutput& out) noexcept;

}  // namespace dexhand
