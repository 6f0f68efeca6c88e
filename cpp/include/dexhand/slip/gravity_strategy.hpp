#pragma once
/// \file
/// The gravity strategy (seed 000 sec. 3.3.1): orient the hand so that gravity does the
/// most work along a desired twist of the object. Frames: the hand frame has z up
/// (gravity along -z, eq. 3.4); the object frame has its origin at the object's
/// centroid; the twist and the wrench are written in the object frame.

#include <Eigen/Core>

#include "dexhand/spatial/twist.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand::slip {

/// \brief Seed 000 eq. 3.5: gravity's wrench on an object of mass \p mass (kg) in the
/// object frame after the hand angles \p theta and \p phi (rad):
/// -m g [cos(theta) sin(phi), sin(theta), cos(theta) cos(phi), 0, 0, 0] (N; N m about the
/// centroid). theta = phi = 0 gives eq. 3.4.
Wrench gravity_wrench(double theta, double phi, double mass, double g = 9.81);

/// \brief The rotation of the object frame in the hand frame for which eq. 3.5 holds:
/// R = Rx(theta) Ry(-phi), so that R^T (0, 0, -m g) is the force of eq. 3.5.
Eigen::Matrix3d gravity_hand_rotation(double theta, double phi);

/// \brief Seed 000 eq. 3.6: the virtual work (W per unit twist) gravity does on the
/// desired twist \p desired ([v; w] at the centroid): -m g (cos(theta) sin(phi) v_x +
/// sin(theta) v_y + cos(theta) cos(phi) v_z).
double gravity_work(double theta, double phi, double mass, const Twist& desired,
                    double g = 9.81);

/// The angles of eq. 3.7.
struct GravityAngles {
  double theta = 0.0;  ///< rad, in [-pi/2, pi/2]
  double phi = 0.0;    ///< rad, in (-pi, pi]
  double max_work_per_weight = 0.0;  ///< |v| (m per unit twist): the work is m g |v|
};

/// \brief Seed 000 eq. 3.7: the hand angles at which gravity's work on \p desired is the
/// largest (the critical point with positive work): gravity along v, i.e.
/// theta = asin(-v_y/|v|), phi = atan2(-v_x, -v_z).
/// \throws std::invalid_argument if the twist moves the centroid by nothing (|v| = 0:
/// gravity does no work on it in any orientation) or is not finite.
GravityAngles gravity_strategy_angles(const Twist& desired);

}  // namespace dexhand::slip
