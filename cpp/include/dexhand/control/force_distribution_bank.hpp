#pragma once
/// \file
/// ForceDistributionBank: one Grasp and one ForceDistribution (OSQP workspace) per subset
/// of the grasp fingers with two or more fingers, set up once at configuration, so that
/// the tick only updates the contacts of the subset that is in contact and solves
/// (seed 003, last section: a force distribution at every instant).

#include <array>
#include <limits>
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
  /// Each workspace gets kJointsPerFinger linear rows per finger (limits linear in the
  /// finger's contact force, FingerForceRows: the tendons'); false = cones and bounds only.
  bool finger_rows = false;
  /// The finger rows are soft (ForceDistributionSettings::soft_linear_rows): one solve,
  /// the least largest exceedance of a row when they cannot all be met
  /// (BankSolve::row_violation). false: hard rows, and when they make the QP infeasible a
  /// second solve without them (BankSolve::rows_dropped).
  bool soft_rows = true;
  double soft_row_cost = 100.0;  ///< N of objective per N of row exceedance (soft rows)
  /// Thin objects (m; 0 = off). In a set of three contacts where one contact's normal is
  /// within 8 deg of antiparallel to both others' and its point lies less than this from
  /// theirs along its normal (a thumb against index and middle across a card), that contact
  /// is planned at its foot on the line through the other two (the in-plane offset d is
  /// removed). Why (issue 14, measured on the 0.76 mm card): round tips on a thin plate push
  /// along the plate's normal through their centres, so the squeeze's twist about the line,
  /// F d, turns the plate until the centres line up (d -> 0, the tips rolling). Planned at the
  /// measured d, the QP adds friction to carry F d instead (it can only while |d| < mu t,
  /// 0.21 mm for the card in the 8-sided cones), which cancels that restoring twist: the card
  /// drifted 0.3 deg in tilt to d = 0.15-0.19 mm, and the 0.5 mrad joint noise (0.05 mm of d a
  /// tick) pushed the estimate past mu t on 10 % of the ticks (infeasible). Planned on the
  /// line, the true d stays within 0.03 mm and no tick is infeasible (seeds 0-3).
  double line_contact_thickness = 0.0;
};

/// The contact of three (an index into \p finger, whose first three entries name the
/// fingers) whose normal is within 8 deg of antiparallel to both others' and whose point
/// lies less than \p thickness (m) from theirs along its normal: the thumb across a card
/// from index and middle (ForceDistributionBankSettings::line_contact_thickness). -1 if
/// none, or if \p thickness is not > 0.
/// @note Real-time safe: no allocation, no locks, no I/O.
int opposed_contact(const std::array<int, kNumFingers>& finger,
                    const std::array<FingertipContact, kNumFingers>& contact, double thickness) noexcept;

/// Limits on one finger's contact force F (palm frame, N) that are linear in it:
/// lo <= map F <= hi, one row per joint of the finger (for the tendons: the flexor -
/// extensor tension difference of each joint, map = A_f^-1 J_c^T, the bounds what the
/// tendons can still pull once the finger's other torques are paid; tendon_allocator.hpp).
struct FingerForceRows {
  Eigen::Matrix<double, kJointsPerFinger, 3> map = Eigen::Matrix<double, kJointsPerFinger, 3>::Zero();
  Eigen::Matrix<double, kJointsPerFinger, 1> lo =
      Eigen::Matrix<double, kJointsPerFinger, 1>::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Matrix<double, kJointsPerFinger, 1> hi =
      Eigen::Matrix<double, kJointsPerFinger, 1>::Constant(std::numeric_limits<double>::infinity());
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
  /// Hard rows (!soft_rows) that could not all be met: the forces are the distribution
  /// without them (cones and bounds only), and some finger row (a tendon) is over its bound.
  bool rows_dropped = false;
  /// The largest exceedance of a finger row's bounds by the returned forces (units of the
  /// rows: N of tendon tension; >= 0, 0 when every row is met; 0 unless feasible). With
  /// soft rows the least such exceedance the cones and bounds allow.
  double row_violation = 0.0;
  /// min over the finger rows of the distance to the nearer bound, of the returned forces
  /// (units of the rows: N of tendon tension); negative when rows_dropped; +inf without rows.
  double row_slack = std::numeric_limits<double>::infinity();
};

/// The solver settings the bank gives a workspace with soft rows (adaptive rho on a count,
/// more active-set steps and polish solves; see the .cpp for the measurements). Tests use
/// them to check the bank's distributions outside it.
void soft_row_solver_settings(ForceDistributionSettings& s) noexcept;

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
  /// \param[in] rows        with settings().finger_rows, each finger's linear limits
  ///                        (entries of fingers outside \p mask are not read); nullptr or
  ///                        !finger_rows: none. Soft rows: exceeded as little as possible
  ///                        (BankSolve::row_violation); hard rows: if they make the QP
  ///                        infeasible, it is solved again without them (rows_dropped).
  /// \param[out] force      on success, the contact force of each finger of \p mask
  ///                        (palm frame, N); the other entries are left alone
  /// @note Real-time safe: no allocation, no locks, no I/O, never throws.
  BankSolve distribute(unsigned mask, const std::array<FingertipContact, kNumFingers>& contact,
                       const Eigen::Isometry3d& object_pose, double grip,
                       const Eigen::Matrix<double, 6, 1>& wrench,
                       std::array<Eigen::Vector3d, kNumFingers>& force,
                       const std::array<FingerForceRows, kNumFingers>* rows = nullptr) noexcept;

 private:
  struct Workspace;  // one Grasp + ForceDistribution per subset
  ForceDistributionBankSettings settings_;
  std::vector<std::unique_ptr<Workspace>> sets_;  // indexed by finger mask (nullptr if unused)
};

}  // namespace dexhand
