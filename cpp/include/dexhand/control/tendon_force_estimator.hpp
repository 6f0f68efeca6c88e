#pragma once
/// \file
/// TendonForceEstimator: fingertip forces from the 32 measured tendon tensions
/// (seed 004 sec. 6: F = J^-T tau, tau from the tensions).

#include <array>

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct TendonForceEstimatorConfig {
  /// Below this smallest singular value of a finger's 3 x 4 linear Jacobian (m/rad) the
  /// finger is flagged near-singular and the inverse is damped (seed 004 warns that the
  /// tendon force values are unreliable near singularities).
  double singular_threshold = 0.01;
  /// Damping factor at a singularity (m/rad): lambda^2 grows from 0 at the threshold to
  /// this squared at sigma = 0 (Nakamura-Hanafusa damped least squares).
  double max_damping = 0.01;
  /// First-order low-pass cut-off on the force estimate (Hz); 0 disables the filter.
  double filter_hz = 50.0;
  /// Tick period (s).
  double dt = 1e-3;
};

class TendonForceEstimator {
 public:
  explicit TendonForceEstimator(const TendonForceEstimatorConfig& config = {});

  /// \brief One estimate per finger.
  /// \param[in] R            tendon routing matrix (16 x 32)
  /// \param[in] tension      measured tensions (dim 32, N)
  /// \param[in] tau_model    torques of the fingers' own dynamics M qdd + C qd + g (dim 16, N m)
  /// \param[in] jacobians    fingertip Jacobians [linear; angular], palm frame (4 x 6 x 4);
  ///                         the linear rows at the point where the finger touches
  /// \param[in] mass         joint-space mass matrix (16 x 16, block diagonal per finger)
  /// Fingertip force F (palm frame, N) is the force the finger applies to what it
  /// touches: R T - tau_model = Jv^T F + (torques that move the finger's redundant joint).
  /// A finger has 4 joints for 3 force components, so "J^-T" (seed 004) is taken as the
  /// dynamically consistent inverse F = (Jv M^-1 Jv^T)^-1 Jv M^-1 tau (Khatib), which
  /// ignores exactly the torques of the finger's null-space motion; damped near a
  /// singularity.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void update(const TendonMatrix& R, const TendonVector& tension, const JointVector& tau_model,
              const std::array<FingerJacobian, kNumFingers>& jacobians,
              const Eigen::Matrix<double, kNumJoints, kNumJoints>& mass) noexcept;

  /// update() with the fingers' M^-1 blocks given (\p mass_inverse, 4 x 4 each: the
  /// inverses of \p mass's diagonal blocks, e.g. TickContext::finger_mass_inverse), where
  /// the tick already has them; update() computes them with spd_inverse().
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void update_from_inverse(const TendonMatrix& R, const TendonVector& tension,
                           const JointVector& tau_model,
                           const std::array<FingerJacobian, kNumFingers>& jacobians,
                           const std::array<Eigen::Matrix4d, kNumFingers>& mass_inverse) noexcept;

  /// Clear the filter (after a fault or mode change).
  void reset() noexcept;

  const Eigen::Vector3d& force(int finger) const { return filtered_[finger]; }
  const Eigen::Vector3d& raw_force(int finger) const { return raw_[finger]; }
  bool near_singular(int finger) const { return near_singular_[finger]; }
  /// Smallest singular value of the finger's linear Jacobian at the last update (m/rad;
  /// 0 after reset), from the eigenvalues of Jv Jv^T (computed when asked).
  double sigma_min(int finger) const;

 private:
  TendonForceEstimatorConfig config_;
  double alpha_;
  bool primed_ = false;
  std::array<Eigen::Vector3d, kNumFingers> raw_, filtered_;
  std::array<bool, kNumFingers> near_singular_{};
  std::array<Eigen::Matrix3d, kNumFingers> JJt_;  // Jv Jv^T (m^2/rad^2), zero after reset()
  static double smallest_singular_value(const Eigen::Matrix3d& JJt) noexcept;
};

}  // namespace dexhand
