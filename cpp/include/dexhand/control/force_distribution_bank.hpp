#pragma once
/// \file
/// ForceDistributionBank: one Grasp and one ForceDistribution (OSQP workspace) per subset
/// of the grasp fingers with two or more fingers, set up once at configuration, so that
/// the tick only updates the contacts of the subset that is in contact and solves
/// (seed 003, last section: a force distribution at every instant).

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "dexhand/grasp/fingertip_contact.hpp"
#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/grasp.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct ForceDistributionBankSettings {
  unsigned grasp_fingers = 0x7;  ///< bit f for finger f; every subset of >= 2 gets a workspace
  double mu = 0.3;               ///< friction coefficient of the cones
  int cone_sides = 8;
  double time_limit_us = 200.0;  ///< OSQP's wall-clock bound per solve (0 = none)
  double f_min = 0.3;            ///< N, per contact
  double f_max = 12.0;           ///< N, per contact
};

/// One distribution's outcome for the controller's status.
struct BankSolve {
  bool solved = false;    ///< a workspace existed and a QP ran
  bool feasible = false;
  int osqp_status = 0;
  int iterations = 0;
  double solve_time_us = 0.0;  ///< the QP's own wall time (us)
  double margin = 0.0;         ///< N, 0 unless feasible
  double call_time_us = 0.0;   ///< wall time of the whole distribute() call (us)
};

class ForceDistributionBank {
 public:
  /// \throws std::runtime_error if an OSQP set-up fails.
  explicit ForceDistributionBank(const ForceDistributionBankSettings& settings);
  ~ForceDistributionBank();
  ForceDistributionBank(const ForceDistributionBank&) = delete;
  ForceDistributionBank& operator=(const ForceDistributionBank&) = delete;

  /// Whether \p mask has a workspace (a subset of the grasp fingers with >= 2 fingers).
  bool has(unsigned mask) const noexcept;

  /// \brief Forces for the fingers of \p mask that give the object the wrench \p wrench
  /// ([f; m], N and N m, palm axes, about the object origin): G lambda = wrench, each
  /// force in its friction pyramid, f_min <= f_n <= f_max, closest to the internal force
  /// [grip, 0, 0] per contact. With two fingers the moment about the line through them,
  /// which two hard fingers cannot resist, is removed from \p wrench first.
  /// \param[in] contact    each finger's contact point and inward normal (palm frame)
  /// \param[in] object_pose the object's pose (palm frame)
  /// \param[in] grip        desired normal force per contact (N)
  /// \param[out] force      on success, the contact force of each finger of \p mask
  ///                        (palm frame, N); the other entries are left alone
  /// @note Real-time safe: no allocation, no locks, no I/O, never throws.
  BankSolve distribute(unsigned mask, const std::array<FingertipContact, kNumFingers>& contact,
                       const Eigen::Isometry3d& object_pose, double grip,
                       const Eigen::Matrix<double, 6, 1>& wrench,
                       std::array<Eigen::Vector3d, kNumFingers>& force) noexcept;

 private:
  struct Workspace;  // one Grasp + ForceDistribution per subset
  ForceDistributionBankSettings settings_;
  std::vector<std::unique_ptr<Workspace>> sets_;  // indexed by finger mask (nullptr if unused)
};

}  // namespace dexhand
