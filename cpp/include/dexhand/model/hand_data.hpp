#pragma once
/// \file
/// HandData: the preallocated workspace of a HandModel, and the algorithms that fill it
/// (forward kinematics, fingertip Jacobians, joint-space dynamics). Build it once from
/// the model; the functions below then allocate nothing.

#include <array>
#include <memory>

#include <Eigen/Core>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/segment.hpp>

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct HandData {
  /// Allocates every solver and buffer for \p model; gravity -9.81 m/s^2 along the
  /// palm's -z (palm facing up).
  explicit HandData(const HandModel& model);

  /// Fingertip poses in the palm frame (4 x 4 homogeneous), per finger.
  std::array<Pose, kNumFingers> tip_pose;
  /// Fingertip Jacobians (6 x 4): [linear; angular] velocity of the F_tip origin, palm frame.
  std::array<FingerJacobian, kNumFingers> tip_jacobian;
  /// Joint-space mass matrix (16 x 16, block diagonal: the fingers share only the fixed palm).
  Eigen::Matrix<double, kNumJoints, kNumJoints> mass;
  /// Coriolis and centrifugal torques C(q, qd) qd (N m), dim 16.
  JointVector coriolis;
  /// Gravity torques g(q) (N m), dim 16: the torque that gravity exerts is -g.
  JointVector gravity;
  /// Gravity acceleration in the palm frame (m/s^2).
  Eigen::Vector3d gravity_vector;

  // KDL workspaces, per finger.
  std::array<std::unique_ptr<KDL::ChainFkSolverPos_recursive>, kNumFingers> fk;
  std::array<std::unique_ptr<KDL::ChainJntToJacSolver>, kNumFingers> jac;
  std::array<std::unique_ptr<KDL::ChainDynParam>, kNumFingers> dyn;
  std::array<KDL::JntArray, kNumFingers> q, qd, kdl_coriolis, kdl_gravity;
  std::array<KDL::Jacobian, kNumFingers> kdl_jacobian;
  std::array<KDL::JntSpaceInertiaMatrix, kNumFingers> kdl_mass;

  /// Per-finger constants for compute_all_terms(), extracted once from the KDL chain.
  /// One body per movable joint: the joint's own segment with every fixed segment after it
  /// merged in (segments fixed to the palm, before the first joint, carry no dynamics).
  /// Lengths in m, masses in kg, inertias in kg m^2.
  struct JointBody {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis, previous body's frame
    Eigen::Vector3d origin = Eigen::Vector3d::Zero(); ///< a point on the axis, previous body's frame
    /// This body's frame at q = 0 in the previous body's frame: rotation, and its origin
    /// less \ref origin (the frame at q is T(origin) Rot(axis, q) T(-origin) X0).
    Eigen::Matrix3d rest_rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d rest_offset = Eigen::Vector3d::Zero();
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< in this body's frame
    Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< about the COM, body axes
  };
  std::array<std::array<JointBody, kJointsPerFinger>, kNumFingers> bodies;
  /// The chain's tip frame (F_tip) in the last body's frame.
  std::array<Eigen::Matrix3d, kNumFingers> tip_rotation;
  std::array<Eigen::Vector3d, kNumFingers> tip_offset;
};

/// \brief Everything the controller needs from the model, in one pass per finger:
/// fingertip poses and Jacobians (as fingertip_jacobians()), and M, C(q, qd) qd, g (as
/// joint_dynamics()), for the 4-joint chains only, on the constants HandData extracted
/// (no KDL call per tick). A forward recursion gives the frames (Rodrigues' rotation per
/// joint), joint axes and points, and the link velocities and velocity-product
/// accelerations (qdd = 0); a backward recursion gives C qd and g as the recursive
/// Newton-Euler torques (RNEA, moments taken about each joint point) and M by the
/// composite-rigid-body rule (CRBA: the composite beyond joint j about its own COM,
/// M_ij = z_i . (I_c z_j + (c_c - p_i) x m_c z_j x (c_c - p_j)), i <= j). Featherstone,
/// Rigid Body Dynamics Algorithms, ch. 5-6, in the palm frame. Equal to KDL's solvers to
/// rounding (tests/cpp/model: random states, 1e-12) and to pybullet (tests/python/test_model.py).
/// @note Real-time safe: no allocation, no locks, no I/O.
void compute_all_terms(const HandModel& model, HandData& data, const JointVector& q,
                       const JointVector& qd) noexcept;

/// \brief Set the gravity acceleration (palm frame, m/s^2), e.g. when the wrist turns.
/// @note Not real-time safe: rebuilds KDL's dynamics solvers (it allocates).
void set_gravity(const HandModel& model, HandData& data, const Eigen::Vector3d& g);

/// \brief Fingertip poses of all fingers into data.tip_pose.
/// \param[in] q joint positions (dim 16, rad), sizes checked by the caller.
/// @note Real-time safe: no allocation, no locks, no I/O.
void forward_kinematics(const HandModel& model, HandData& data, const JointVector& q);

/// \brief Fingertip Jacobians of all fingers into data.tip_jacobian (and poses).
/// @note Real-time safe: no allocation, no locks, no I/O.
void fingertip_jacobians(const HandModel& model, HandData& data, const JointVector& q);

/// \brief Mass matrix, Coriolis and gravity torques into data.mass, data.coriolis,
/// data.gravity, so that tau = M(q) qdd + C(q, qd) qd + g(q).
/// \param[in] q  joint positions (dim 16, rad)
/// \param[in] qd joint velocities (dim 16, rad/s)
/// @note Real-time safe: no allocation, no locks, no I/O.
void joint_dynamics(const HandModel& model, HandData& data, const JointVector& q,
                    const JointVector& qd);

}  // namespace dexhand
