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

  /// Per-finger chain data for compute_all_terms(), extracted once: for each segment
  /// (at most kMaxSegments) its joint index in the finger (-1 if fixed), the joint axis
  /// and origin in the parent frame, the segment's rest transform and its inertia.
  static constexpr int kMaxSegments = 8;
  struct SegmentData {
    int joint = -1;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();    ///< in the parent frame
    KDL::Segment segment;
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();     ///< in the segment frame
    Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< about the COM, segment axes
  };
  std::array<std::array<SegmentData, kMaxSegments>, kNumFingers> segments;
  std::array<int, kNumFingers> num_segments{};
};

/// \brief Everything the controller needs from the model, in one pass per finger:
/// fingertip poses and Jacobians (as fingertip_jacobians()), and M, C(q, qd) qd, g (as
/// joint_dynamics()). A forward recursion over each chain gives the frames, the joint
/// axes and the link velocities and accelerations; a backward recursion gives the
/// Newton-Euler torques for C qd and g together; M is assembled from the link COM
/// Jacobians (M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i), which the same pass built.
/// Checked against the KDL solvers and pybullet (tests).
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
