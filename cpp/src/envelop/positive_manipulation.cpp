#include "dexhand/envelop/positive_manipulation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "exact_total_set.hpp"

namespace dexhand {

void check_projection_plane(const ProjectionPlane& p) {
  if (!p.push.allFinite() || !p.up.allFinite() || !p.edge1.allFinite() ||
      !p.edge2.allFinite() || !std::isfinite(p.friction_angle)) {
    throw std::invalid_argument("projection plane: non-finite entry");
  }
  if (std::abs(p.push.norm() - 1.0) > 1e-9 || std::abs(p.up.norm() - 1.0) > 1e-9 ||
      std::abs(p.push.dot(p.up)) > 1e-9) {
    throw std::invalid_argument("projection plane: push (c_1) and up (t_1) must be unit and "
                                "orthogonal");
  }
  if (!(p.friction_angle > 0.0 && p.friction_angle < M_PI / 2)) {
    throw std::invalid_argument("projection plane: P-finger friction angle " +
                                std::to_string(p.friction_angle) + " rad outside (0, pi/2)");
  }
}

DesiredRegion desired_region(const std::vector<ProjectionPlane>& planes) {
  if (planes.empty()) throw std::invalid_argument("desired_region: no projection plane");
  DesiredRegion r;
  r.force_normals.resize(3, 2 * static_cast<long>(planes.size()));
  r.moment_normals.resize(3, 0);
  for (size_t i = 0; i < planes.size(); ++i) {
    const ProjectionPlane& p = planes[i];
    check_projection_plane(p);
    const double phi = p.friction_angle;
    r.force_normals.col(2 * static_cast<long>(i)) = p.push;
    r.force_normals.col(2 * static_cast<long>(i) + 1) = -std::sin(phi) * p.push + std::cos(phi) * p.up;
  }
  return r;
}

namespace {

double to_bound(const internal::ExactRange& r, bool upper) {
  const double inf = std::numeric_limits<double>::infinity();
  if (upper) return r.unbounded_above ? inf : r.max.get_d();
  return r.unbounded_below ? -inf : r.min.get_d();
}

}  // namespace

ManipulationCheck positive_manipulation(const std::vector<FingerContacts>& fingers,
                                        const std::vector<Eigen::VectorXd>& taus,
                                        const Eigen::Vector3d& center,
                                        const ProjectionPlane& plane, int sides,
                                        PyramidKind kind, const Eigen::Vector3d& gravity_force) {
  check_projection_plane(plane);
  if (!gravity_force.allFinite()) throw std::invalid_argument("positive_manipulation: non-finite gravity_force");
  // Seed 001 after Theorem 2: the weight's part along the P-finger's surface joins the T-total force.
  const Eigen::Vector3d g_surface = gravity_force - gravity_force.dot(plane.push) * plane.push;
  const auto sets = internal::exact_total_sets(fingers, taus, center, sides, kind,
                                               "positive_manipulation");
  for (size_t i = 0; i < sets.size(); ++i) {
    if (sets[i].vertices.empty()) {
      throw std::invalid_argument("positive_manipulation: finger " + std::to_string(i) +
                                  " cannot balance its torques (empty contact force set)");
    }
  }
  const DesiredRegion region = desired_region({plane});
  ManipulationCheck out;
  out.force_in_region = true;
  for (long h = 0; h < region.force_normals.cols(); ++h) {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(6);
    a.head<3>() = region.force_normals.col(h);
    const internal::ExactRange r = internal::exact_range(sets, a);
    // The shift is a double, added exactly (a double is a rational).
    const mpq_class shift(a.head<3>().dot(g_surface));
    out.force_in_region = out.force_in_region && !r.unbounded_below && sgn(r.min + shift) >= 0;
  }
  // Moment about edge p (CCW about k): k^T (m_T + (c - p) x f_T) = [k x (c - p); k]^T w.
  const Eigen::Vector3d k = plane.push.cross(plane.up);
  auto moment_range = [&](const Eigen::Vector3d& p) {
    Eigen::VectorXd a(6);
    a.head<3>() = k.cross(center - p);
    a.tail<3>() = k;
    return internal::exact_range(sets, a);
  };
  const internal::ExactRange m1 = moment_range(plane.edge1);
  const internal::ExactRange m2 = moment_range(plane.edge2);
  out.moment_edge1_min = to_bound(m1, false);
  out.moment_edge1_max = to_bound(m1, true);
  out.moment_edge2_min = to_bound(m2, false);
  out.moment_edge2_max = to_bound(m2, true);
  const bool m1_neg = !m1.unbounded_above && sgn(m1.max) < 0;
  const bool m1_pos = !m1.unbounded_below && sgn(m1.min) > 0;
  const bool m2_neg = !m2.unbounded_above && sgn(m2.max) < 0;
  out.case1 = out.force_in_region && m1_neg && m2_neg;
  out.case2 = out.force_in_region && m1_pos && m2_neg;
  out.holds = out.case1 || out.case2;
  return out;
}

ManipulationCheck positive_manipulation(const std::vector<FingerContacts>& fingers,
                                        const std::vector<Eigen::VectorXd>& taus,
                                        const Eigen::Vector3d& center,
                                        const std::vector<ProjectionPlane>& planes, int sides,
                                        PyramidKind kind, const Eigen::Vector3d& gravity_force) {
  if (planes.empty()) throw std::invalid_argument("positive_manipulation: no projection plane");
  ManipulationCheck last;
  for (const auto& p : planes) {
    last = positive_manipulation(fingers, taus, center, p, sides, kind, gravity_force);
    if (!last.holds) return last;
  }
  return last;
}

}  // namespace dexhand
