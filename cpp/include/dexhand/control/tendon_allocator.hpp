#pragma once
/// \file
/// TendonAllocator: desired joint torques -> 32 tendon tensions with R T = tau,
/// T_min <= T <= T_max, minimising the total tension (tendons only pull).

#include "dexhand/model/hand_model.hpp"

namespace dexhand {

class TendonAllocator {
 public:
  /// \brief Prepare the allocation for \p model's routing matrix.
  ///
  /// The Utah-MIT routing pairs every flexor with an extensor whose moment arms are
  /// the negatives of the flexor's (urdf/README.md). Then R T = A d with A the 16 x 16
  /// matrix of flexor columns and d = T_flexor - T_extensor, so the minimum-tension
  /// solution is exact and closed-form: d = A^-1 tau, and per pair the smaller tension
  /// sits at the pretension. \throws std::invalid_argument if R has not that structure
  /// or \p pretension is outside the model's tension limits.
  /// \param[in] pretension tension kept in every tendon (N), >= the model's T_min.
  TendonAllocator(const HandModel& model, double pretension);

  /// \brief Tensions for \p tau (dim 16, N m) into \p T (dim 32, N).
  /// \return true if R T = tau within the limits; false if some tension had to be
  ///         clipped at T_max (then R T != tau, and the torque error is largest where
  ///         the demand exceeded what the tendons can pull).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  bool allocate(const JointVector& tau, TendonVector& T) const noexcept;

  /// The safe command: every tendon at the pretension (zero joint torque).
  TendonVector pretension_command() const noexcept { return TendonVector::Constant(pretension_); }

  double pretension() const { return pretension_; }
  /// A^-1 (16 x 16, 1/m): d = A^-1 tau is each joint's flexor - extensor tension
  /// difference (N); block diagonal by finger (a finger's tendons cross only its joints).
  const Eigen::Matrix<double, kNumJoints, kNumJoints>& difference_map() const { return A_inv_; }
  /// Tension above the pretension that tendon k can still pull: T_max,k - pretension (N).
  double headroom(int k) const { return t_max_[k] - pretension_; }

 private:
  Eigen::Matrix<double, kNumJoints, kNumJoints> A_inv_;
  TendonVector t_max_;
  double pretension_;
};

}  // namespace dexhand
