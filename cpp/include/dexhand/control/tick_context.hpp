#pragma once
/// \file
/// TickContext: what one control tick measured and computed before any law runs (the
/// model stage of DESIGN.md: q, qd, fingertips, contact Jacobians, contacts, estimated
/// forces, M, C qd, g, the object's pose and twist, the grip after the slip reflex).
/// The laws (object_law, internal_force_law, finger_law, grasp_reflex, hybrid_law) are
/// free functions that read it const and write their own outputs (LawOutput).

#include <array>

#include <Eigen/Geometry>

#include "dexhand/grasp/fingertip_contact.hpp"
#include "dexhand/model/hand_data.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {

/// Linear Jacobian of one finger's contact point (3 x 4, m/rad, palm frame).
using ContactJacobian = Eigen::Matrix<double, 3, kJointsPerFinger>;
using FingerVector = Eigen::Matrix<double, kJointsPerFinger, 1>;
using FingerMatrix = Eigen::Matrix<double, kJointsPerFinger, kJointsPerFinger>;
using Twist6 = Eigen::Matrix<double, 6, 1>;

/// One zero \p V per finger (Eigen's fixed-size types are not zeroed by `{}`).
template <class V>
std::array<V, kNumFingers> zero_per_finger() {
  std::array<V, kNumFingers> a;
  for (V& v : a) v.setZero();
  return a;
}

struct TickContext {
  /// \param[in] model_data the HandData that compute_all_terms() filled at q, qd this tick
  explicit TickContext(const HandData& model_data) : model(model_data) {}

  double time = 0.0;  ///< the controller's clock (s)
  double dt = 1e-3;   ///< tick period (s)
  JointVector q = JointVector::Zero();   ///< rad
  JointVector qd = JointVector::Zero();  ///< rad/s
  /// M (16 x 16), C qd, g (dim 16, N m), tip poses and Jacobians, gravity (palm frame).
  const HandData& model;
  std::array<Eigen::Vector3d, kNumFingers> tip = zero_per_finger<Eigen::Vector3d>();  ///< fingertip sphere centres (palm frame, m)
  /// Contact-point Jacobians this tick and last tick (contact_point_jacobian()).
  std::array<ContactJacobian, kNumFingers> Jc = zero_per_finger<ContactJacobian>();
  std::array<ContactJacobian, kNumFingers> Jc_prev = zero_per_finger<ContactJacobian>();
  bool have_prev_jacobian = false;  ///< Jc_prev is from the last commanded tick
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  ///< palm frame
  Twist6 object_twist = Twist6::Zero();  ///< [v; w] (m/s, rad/s), palm frame
  std::array<FingertipContact, kNumFingers> contact{};  ///< points, inward normals, gaps
  std::array<bool, kNumFingers> in_contact{};  ///< the ContactTracker's decision
  std::array<double, kNumFingers> normal_force{};  ///< estimated f . n (N)
  std::array<Eigen::Vector3d, kNumFingers> force = zero_per_finger<Eigen::Vector3d>();  ///< estimated fingertip forces (palm frame, N)
  std::array<bool, kNumFingers> near_singular{};  ///< the estimator's flags
  double grip = 0.0;  ///< N: the commanded grip after the slip reflex

  /// Inverses of the fingers' diagonal blocks of M (4 x 4 each, 1/(kg m^2)), of this
  /// tick's model: update_finger_mass_inverses() fills them after compute_all_terms(), once
  /// a tick, for the tendon force estimator and every finger_pinv() of the tick.
  std::array<FingerMatrix, kNumFingers> finger_mass_inverse = zero_per_finger<FingerMatrix>();

  /// Finger f's diagonal block of M (4 x 4).
  FingerMatrix finger_mass(int f) const noexcept {
    return model.mass.block<kJointsPerFinger, kJointsPerFinger>(f * kJointsPerFinger,
                                                                 f * kJointsPerFinger);
  }

  /// finger_mass_inverse from model.mass (spd_inverse() of each block).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void update_finger_mass_inverses() noexcept;
};

/// What the laws write: joint torques, the part of them that is the fingers' own
/// dynamics (M qdd + C qd + g, which the tendon force estimator subtracts next tick),
/// and the contact force each finger is commanded to apply (palm frame, N). A law
/// writes the entries of the fingers it controls and leaves the others.
struct LawOutput {
  JointVector tau = JointVector::Zero();        ///< N m
  JointVector tau_model = JointVector::Zero();  ///< N m
  std::array<Eigen::Vector3d, kNumFingers> force_command = zero_per_finger<Eigen::Vector3d>();  ///< palm frame, N
};

}  // namespace dexhand
