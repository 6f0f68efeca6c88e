#include "dexhand/sim/object_trajectory.hpp"

#include <cmath>
#include <stdexcept>

namespace dexhand::sim {

void min_jerk(double tau, double& s, double& ds, double& dds) {
  if (tau <= 0.0) {
    s = ds = dds = 0.0;
    return;
  }
  if (tau >= 1.0) {
    s = 1.0;
    ds = dds = 0.0;
    return;
  }
  // The same operations in the same order as manipulate.py (Python's ** is C's pow).
  s = std::pow(tau, 3) * (10 - 15 * tau + 6 * tau * tau);
  ds = 30 * tau * tau * std::pow(1 - tau, 2);
  dds = 60 * tau * (1 - tau) * (1 - 2 * tau);
}

namespace {
// Python's float floor division (Objects/floatobject.c float_floor_div), for positive operands.
double python_floordiv(double vx, double wx) {
  double mod = std::fmod(vx, wx);
  double div = (vx - mod) / wx;
  if (mod != 0.0 && ((wx < 0) != (mod < 0))) div -= 1.0;
  if (div == 0.0) return std::copysign(0.0, vx / wx);
  double floordiv = std::floor(div);
  if (div - floordiv > 0.5) floordiv += 1.0;
  return floordiv;
}

Eigen::Vector3d unit(const Eigen::Vector3d& v, const char* what) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument(std::string(what) + " must be a finite non-zero vector");
  return v / n;
}
}  // namespace

MinJerkThereAndBack::MinJerkThereAndBack(const Eigen::Vector3d& direction, double depth, double period, int cycles,
                                         double dwell)
    : direction_(unit(direction, "MinJerkThereAndBack: direction")),
      depth_(depth),
      period_(period),
      dwell_(dwell),
      cycles_(cycles) {
  if (!(period > 0.0) || !std::isfinite(period) || cycles < 0 || !(dwell >= 0.0) || !std::isfinite(depth)) {
    throw std::invalid_argument("MinJerkThereAndBack: need period > 0, cycles >= 0, dwell >= 0, a finite depth");
  }
}

void MinJerkThereAndBack::profile(double s, double& u, double& du, double& ddu) const {
  const double half = 0.5 * period_;
  const double cycle = period_ + dwell_;
  if (s < 0.0 || s >= cycles_ * cycle) {
    u = du = ddu = 0.0;
    return;
  }
  const double r = std::fmod(s, cycle);  // s >= 0: Python's % is fmod here
  if (r < half) {
    min_jerk(r / half, u, du, ddu);
    du /= half;
    ddu /= std::pow(half, 2);
    return;
  }
  if (r < half + dwell_) {
    u = 1.0;
    du = ddu = 0.0;
    return;
  }
  min_jerk((r - half - dwell_) / half, u, du, ddu);
  u = 1.0 - u;
  du = -du / half;
  ddu = -ddu / std::pow(half, 2);
}

void MinJerkThereAndBack::sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
                                 Vector6d& acceleration) const {
  double u, du, ddu;
  profile(s, u, du, ddu);
  pose = base;
  pose.translation() = base.translation() + depth_ * u * direction_;
  twist << depth_ * du * direction_, Eigen::Vector3d::Zero();
  acceleration << depth_ * ddu * direction_, Eigen::Vector3d::Zero();
}

TurnBackAndForth::TurnBackAndForth(const Eigen::Vector3d& axis, double amplitude, const Eigen::Vector3d& pivot,
                                   double period, int cycles)
    : axis_(unit(axis, "TurnBackAndForth: axis")),
      pivot_(pivot),
      amplitude_(amplitude),
      period_(period),
      cycles_(cycles) {
  if (!(period > 0.0) || !std::isfinite(period) || cycles < 0 || !std::isfinite(amplitude) || !pivot.allFinite()) {
    throw std::invalid_argument("TurnBackAndForth: need period > 0, cycles >= 0, a finite amplitude and pivot");
  }
  const Eigen::Vector3d& a = axis_;
  K_ << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
  K2_ = K_ * K_;
}

void TurnBackAndForth::profile(double s, double& u, double& du, double& ddu) const {
  const double leg = 0.25 * period_;
  const long n = s >= 0 ? static_cast<long>(python_floordiv(s, leg)) : -1;
  if (n < 0 || n >= 4L * cycles_) {
    u = du = ddu = 0.0;
    return;
  }
  min_jerk((s - static_cast<double>(n) * leg) / leg, u, du, ddu);
  const long k = n % 4;
  const double sign = k < 2 ? 1.0 : -1.0;
  if (k == 1 || k == 3) {  // returning to zero
    u = 1.0 - u;
    du = -du;
    ddu = -ddu;
  }
  u *= sign;
  du = sign * du / leg;
  ddu = sign * ddu / std::pow(leg, 2);
}

void TurnBackAndForth::sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
                              Vector6d& acceleration) const {
  double u, du, ddu;
  profile(s, u, du, ddu);
  const double th = amplitude_ * u;
  const Eigen::Vector3d w = amplitude_ * du * axis_, al = amplitude_ * ddu * axis_;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() + std::sin(th) * K_ + (1.0 - std::cos(th)) * K2_;
  const Eigen::Vector3d r = R * (base.translation() - pivot_);
  pose = base;
  pose.linear() = R * base.linear();
  pose.translation() = pivot_ + r;
  const Eigen::Vector3d v = w.cross(r);
  twist << v, w;
  acceleration << al.cross(r) + w.cross(v), al;
}

SteppedLevels::SteppedLevels(const Eigen::Vector3d& direction, const double* levels, int num_levels,
                             double step_time, double dwell)
    : direction_(unit(direction, "SteppedLevels: direction")), num_levels_(num_levels), step_time_(step_time),
      dwell_(dwell) {
  if (!(step_time > 0.0) || !std::isfinite(step_time) || !(dwell >= 0.0) || !std::isfinite(dwell) ||
      num_levels < 1 || num_levels > kMaxLevels) {
    throw std::invalid_argument("SteppedLevels: need step_time > 0, dwell >= 0 and 1 to 100 levels");
  }
  for (int k = 0; k < num_levels; ++k) {
    if (!std::isfinite(levels[k])) throw std::invalid_argument("SteppedLevels: a level is not finite");
    levels_[static_cast<std::size_t>(k)] = levels[k];
  }
}

void SteppedLevels::profile(double s, double& x, double& dx, double& ddx) const {
  const double leg = step_time_ + dwell_;
  double prev = 0.0;
  for (int k = 0; k < num_levels_; ++k) {
    const double r = s - k * leg;
    if (r < 0.0) break;
    const double level = levels_[static_cast<std::size_t>(k)];
    if (r < step_time_) {
      double u, du, ddu;
      min_jerk(r / step_time_, u, du, ddu);
      const double d = level - prev;
      x = prev + d * u;
      dx = d * du / step_time_;
      ddx = d * ddu / std::pow(step_time_, 2);
      return;
    }
    prev = level;
  }
  x = prev;
  dx = ddx = 0.0;
}

void SteppedLevels::sample(double s, const Eigen::Isometry3d& base, Eigen::Isometry3d& pose, Vector6d& twist,
                           Vector6d& acceleration) const {
  double x, dx, ddx;
  profile(s, x, dx, ddx);
  pose = base;
  pose.translation() = base.translation() + x * direction_;
  twist << dx * direction_, Eigen::Vector3d::Zero();
  acceleration << ddx * direction_, Eigen::Vector3d::Zero();
}

}  // namespace dexhand::sim
