#pragma once
/// \file
/// GraspSequence: a task's phase machine on a GraspController, CLOSE -> HOLD (-> MANIPULATE
/// along an ObjectTrajectory), the C++ twin of python/dexhand/tasks/grasp_task.py
/// (GraspTask) and manipulate.py (ObjectTrajectoryTask), for the C++ lock-step loop. The
/// same decisions on the same numbers: a run through either is the same run.
///
/// After each controller step at time t (the tick's status and measured object state):
///   CLOSING: status.closing_done or t - t_start > close_timeout -> set_mode(HOLD), t_hold = t;
///   HOLDING with a trajectory, t - t_hold >= hold_before_then -> MANIPULATING;
///   MANIPULATING: the first time, base = the pose HOLD was regulating to (status errors are
///     desired - measured) and set_mode(MANIPULATE); every tick the reference at
///     s = t + dt - t_manipulate (the next tick's).

#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/sim/object_trajectory.hpp"

namespace dexhand::sim {

struct GraspSequenceOptions {
  double close_timeout = 1.0;     ///< s: a CLOSE that never reached its threshold goes to HOLD
  double hold_before_then = 0.5;  ///< s of HOLD before MANIPULATE
  double dt = 1e-3;               ///< s, the control period
};

/// The pose HOLD was regulating to, palm frame: the measured object pose corrected by the
/// status's errors (desired - measured), R = Rodrigues(rotation_error) R_meas and
/// p = p_meas + position_error. MANIPULATE's trajectories start from it, in GraspSequence and
/// in the Python task (tasks/manipulate.py ObjectTrajectoryTask calls this through
/// dexhand.sim.manipulation_base): one composition, so both loops start from the same bits.
Eigen::Isometry3d manipulation_base(const ControllerStatus& status, const ObjectState& object);

class GraspSequence {
 public:
  enum class Phase { kClosing = 0, kHolding = 1, kManipulating = 2 };

  /// Puts \p controller in CLOSE. \p trajectory may be null (CLOSE -> HOLD only).
  /// \throws std::invalid_argument on a negative time or dt <= 0
  GraspSequence(GraspController& controller, const GraspSequenceOptions& options,
                std::shared_ptr<const ObjectTrajectory> trajectory);

  /// The decisions of one tick, after the controller's step at \p t.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void after_step(double t, const ObjectState& object) noexcept;

  Phase phase() const { return phase_; }
  std::optional<double> t_start() const { return t_start_; }
  std::optional<double> t_hold() const { return t_hold_; }
  std::optional<double> t_manipulate() const { return t_manipulate_; }
  const Eigen::Isometry3d& base() const { return base_; }
  /// The reference set last (for the next tick): pose, at time t_reference().
  const Eigen::Isometry3d& reference() const { return reference_; }
  double t_reference() const { return t_reference_; }

 private:
  GraspController& controller_;
  GraspSequenceOptions options_;
  std::shared_ptr<const ObjectTrajectory> trajectory_;
  Phase phase_ = Phase::kClosing;
  std::optional<double> t_start_, t_hold_, t_manipulate_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d reference_ = Eigen::Isometry3d::Identity();
  double t_reference_ = 0.0;
};

}  // namespace dexhand::sim
