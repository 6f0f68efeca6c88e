#pragma once
/// \file
/// Object trajectories for MANIPULATE, relative to the pose the manipulation starts from:
/// the C++ twins of the tasks' per-tick references (python/dexhand/tasks/manipulate.py
/// there_and_back, twiddle.py back_and_forth), so the C++ lock-step loop sets the
/// controller's reference with no Python per tick. Each gives the pose (palm frame), twist
/// [v; w] and its derivative at time s since the manipulation began.

#include <array>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dexhand::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Minimum jerk 0 -> 1 on tau in [0, 1]: s, ds/dtau, d2s/dtau2 (manipulate.py min_jerk).
void min_jerk(double tau, double& s, double& ds, double& dds);

class ObjectTrajectory {
 public:
  virtual ~ObjectTrajectory() = default;
  /// The reference at \p s (s) for a manipulation that started at \p base (palm frame).
  virtual void sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
                      Vector6d& acceleration) const = 0;
};

/// Pinch: ``depth`` m along the unit ``direction`` and back, minimum jerk over period/2
/// each way with ``dwell`` s between, ``cycles`` times; at rest after (there_and_back).
class MinJerkThereAndBack final : public ObjectTrajectory {
 public:
  /// \throws std::invalid_argument on a zero direction, period <= 0, cycles < 0, dwell < 0
  MinJerkThereAndBack(const Eigen::Vector3d& direction, double depth, double period, int cycles, double dwell);
  void sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
              Vector6d& acceleration) const override;
  /// The profile u(s) in [0, 1] and its two time derivatives.
  void profile(double s, double& u, double& du, double& ddu) const;

 private:
  Eigen::Vector3d direction_;
  double depth_, period_, dwell_;
  int cycles_;
};

/// Twiddle: a turn about the unit ``axis`` through ``pivot`` (palm frame, m), 0 -> +amp ->
/// 0 -> -amp -> 0 per period, each leg minimum jerk over period/4, ``cycles`` times
/// (twiddle.py back_and_forth and its trajectory: Rodrigues R = 1 + sin K + (1 - cos) K^2).
class TurnBackAndForth final : public ObjectTrajectory {
 public:
  /// \throws std::invalid_argument on a zero axis, period <= 0, cycles < 0
  TurnBackAndForth(const Eigen::Vector3d& axis, double amplitude, const Eigen::Vector3d& pivot, double period,
                   int cycles);
  void sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
              Vector6d& acceleration) const override;
  /// The angle profile in units of the amplitude and its two time derivatives.
  void profile(double s, double& u, double& du, double& ddu) const;

 private:
  Eigen::Vector3d axis_, pivot_;
  Eigen::Matrix3d K_, K2_;
  double amplitude_, period_;
  int cycles_;
};

/// Stepped pinch: through ``levels`` (m, from 0) along the unit ``direction``, each move
/// minimum jerk over ``step_time`` s, then ``dwell`` s at the level; at the last level after
/// (pinch.py stepped). At most kMaxLevels levels, held by value (no allocation: the daemon
/// builds one in its tick from TASK_COMMAND).
class SteppedLevels final : public ObjectTrajectory {
 public:
  static constexpr int kMaxLevels = 100;
  SteppedLevels() = default;
  /// \throws std::invalid_argument on a zero direction, step_time <= 0, dwell < 0, no
  ///         levels or more than kMaxLevels, a non-finite level
  SteppedLevels(const Eigen::Vector3d& direction, const double* levels, int num_levels, double step_time,
                double dwell);
  void sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
              Vector6d& acceleration) const override;
  /// The displacement (m) and its two time derivatives.
  void profile(double s, double& x, double& dx, double& ddx) const;

 private:
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  std::array<double, kMaxLevels> levels_{};
  int num_levels_ = 0;
  double step_time_ = 1.0, dwell_ = 0.0;
};

}  // namespace dexhand::sim
