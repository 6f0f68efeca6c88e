#include "dexhand/slip/grasp_force.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

#include "dexhand/slip/contact_type.hpp"
#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand::slip {
namespace {

void check_finite(const Eigen::MatrixXd& m, const char* what, const char* fn) {
  if (!m.allFinite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
}

// Orientation sign of an axis: +1 if it points into the object (a . n < 0) or along
// the tangent plane, -1 otherwise.
double into_object(const Eigen::Vector3d& axis, const Eigen::Vector3d& normal) {
  return axis.dot(normal) > 0.0 ? -1.0 : 1.0;
}

void finish(GraspForce& g, const Eigen::MatrixXd& points, const Eigen::MatrixXd& normals) {
  const auto n = g.forces.rows();
  g.wrenches.clear();
  g.contact_wrenches.clear();
  g.all_pressing = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d f = g.forces.row(i).transpose();
    const Eigen::Vector3d p = points.row(i).transpose();
    const Eigen::Vector3d nrm = normals.row(i).transpose();
    const Wrench w = force_at_point(f, p);
    g.wrenches.push_back(w);
    g.contact_wrenches.push_back(contact_frame(p, nrm).inverse_apply_to_wrench(w));
    if (f.dot(nrm.normalized()) > 1e-12 * (1.0 + f.norm())) g.all_pressing = false;
  }
}

}  // namespace

GraspForce grasp_force_two(const Eigen::Matrix<double, 2, 3>& points,
                           const Eigen::Matrix<double, 2, 3>& normals, double magnitude) {
  const char* fn = "grasp_force_two";
  check_finite(points, "a contact point", fn);
  check_finite(normals, "a normal", fn);
  if (!std::isfinite(magnitude)) {
    throw std::invalid_argument("grasp_force_two: magnitude is not finite");
  }
  const Eigen::Vector3d x1 = points.row(0).transpose(), x2 = points.row(1).transpose();
  const double d = (x1 - x2).norm();  // eq. 4.8
  if (d == 0.0) throw std::invalid_argument("grasp_force_two: the two contact points coincide");
  const Eigen::Vector3d n1 = normals.row(0).transpose();
  Eigen::Vector3d a1 = (x1 - x2) / d;  // eq. 4.7, one of the two signs
  if (std::abs(a1.dot(n1)) <= 1e-12 * n1.norm()) {
    throw std::invalid_argument(
        "grasp_force_two: contact 1's normal is perpendicular to the line through the contacts, "
        "so no squeeze along it presses on contact 1");
  }
  if (a1.dot(n1) > 0.0) a1 = -a1;  // eq. 4.7: the axis with a negative dot product with the normal
  GraspForce g;
  g.forces.resize(2, 3);
  g.forces.row(0) = 0.5 * magnitude * a1.transpose();  // eq. 4.11
  g.forces.row(1) = -0.5 * magnitude * a1.transpose();
  g.magnitudes = Eigen::Vector2d::Constant(0.5 * magnitude);
  finish(g, points, normals);
  return g;
}

GraspForce grasp_force_three(const Eigen::Matrix3d& points, const Eigen::Matrix3d& normals,
                             const Eigen::Vector3d& focus, double magnitude,
                             bool focus_at_infinity) {
  const char* fn = "grasp_force_three";
  check_finite(points, "a contact point", fn);
  check_finite(normals, "a normal", fn);
  check_finite(focus, "the focus", fn);
  if (!std::isfinite(magnitude)) {
    throw std::invalid_argument("grasp_force_three: magnitude is not finite");
  }
  std::vector<Eigen::Vector3d> x(3), nrm(3);
  for (int i = 0; i < 3; ++i) x[i] = points.row(i).transpose(), nrm[i] = normals.row(i).transpose();
  const Eigen::Vector3d c = (x[0] + x[1] + x[2]) / 3.0;  // the grasp frame's origin
  double scale = 0.0;
  for (int i = 0; i < 3; ++i) scale = std::max(scale, (x[i] - c).norm());
  if (scale == 0.0) {
    throw std::invalid_argument("grasp_force_three: the three contact points coincide");
  }
  const double tol = 1e-9 * scale;
  Eigen::Vector3d plane_normal = (x[1] - x[0]).cross(x[2] - x[0]);
  const bool collinear = plane_normal.norm() <= 1e-9 * scale * scale;

  GraspForce g;
  g.forces.resize(3, 3);
  g.magnitudes.resize(3);

  if (focus_at_infinity) {
    if (collinear) {
      throw std::invalid_argument(
          "grasp_force_three: a focus at infinity needs contacts that span a plane (these "
          "are collinear)");
    }
    plane_normal.normalize();
    if (std::abs(focus.dot(plane_normal)) > 1e-9 * focus.norm() || focus.norm() == 0.0) {
      throw std::invalid_argument(
          "grasp_force_three: the focus direction at infinity is zero or not in the grasp plane");
    }
    const Eigen::Vector3d v = focus.normalized();
    const Eigen::Vector3d vperp = plane_normal.cross(v);
    Eigen::Matrix3d M;
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) {
      s(i) = into_object(v, nrm[i]);
      M(0, i) = s(i);                              // force balance along v
      M(1, i) = s(i) * (x[i] - c).dot(vperp);      // moment balance about the plane normal
      M(2, i) = 1.0;                               // eq. 4.18
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
    if (!lu.isInvertible() || std::abs(M.determinant()) <= 1e-12 * scale) {
      throw std::invalid_argument(
          "grasp_force_three: parallel forces along this direction cannot balance (singular "
          "limit of eq. 4.23)");
    }
    const Eigen::Vector3d m = lu.solve(Eigen::Vector3d(0, 0, magnitude));
    for (int i = 0; i < 3; ++i) g.forces.row(i) = m(i) * s(i) * v.transpose();
    g.magnitudes = m;
    finish(g, points, normals);
    return g;
  }

  std::vector<Eigen::Vector3d> d(3);
  for (int i = 0; i < 3; ++i) {
    d[i] = focus - x[i];
    if (d[i].norm() <= tol) {
      throw std::invalid_argument("grasp_force_three: the focus coincides with contact " +
                                  std::to_string(i + 1));
    }
  }

  if (collinear) {
    int a = 0, b = 1;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if ((x[i] - x[j]).norm() > (x[a] - x[b]).norm()) a = i, b = j;
    const Eigen::Vector3d e = (x[b] - x[a]).normalized();
    const Eigen::Vector3d off = (focus - x[a]) - (focus - x[a]).dot(e) * e;
    if (off.norm() > tol) {
      plane_normal = e.cross(off);  // the focus and the line span the grasp plane
    } else {
      // Eq. 4.24: forces along the line.
      double sum_pos = 0.0, sum_neg = 0.0;
      Eigen::Vector3d s, dist;
      std::vector<Eigen::Vector3d> axis(3);
      for (int i = 0; i < 3; ++i) {
        axis[i] = d[i].normalized();
        s(i) = into_object(axis[i], nrm[i]);
        dist(i) = d[i].norm();
        ((s(i) * axis[i]).dot(e) > 0.0 ? sum_pos : sum_neg) += dist(i);
      }
      if (sum_pos == 0.0 || sum_neg == 0.0) {
        throw std::invalid_argument(
            "grasp_force_three: collinear contacts with a focus on their line need contacts "
            "pushing both ways along it (eq. 4.24)");
      }
      for (int i = 0; i < 3; ++i) {
        const bool pos = (s(i) * axis[i]).dot(e) > 0.0;
        g.magnitudes(i) = 0.5 * magnitude * dist(i) / (pos ? sum_pos : sum_neg);
        g.forces.row(i) = g.magnitudes(i) * s(i) * axis[i].transpose();
      }
      finish(g, points, normals);
      return g;
    }
  }
  plane_normal.normalize();
  if (std::abs((focus - c).dot(plane_normal)) > tol) {
    throw std::invalid_argument("grasp_force_three: the focus is " +
                                std::to_string((focus - c).dot(plane_normal)) +
                                " m off the grasp plane of the three contacts");
  }
  // The grasp frame (sec. 4.4): x, y in the grasp plane.
  const Eigen::Vector3d ex = (x[0] - c).norm() > tol ? Eigen::Vector3d((x[0] - c).normalized())
                                                     : Eigen::Vector3d((x[1] - c).normalized());
  const Eigen::Vector3d ey = plane_normal.cross(ex);
  Eigen::Matrix3d M;
  Eigen::Vector3d s;
  std::vector<Eigen::Vector3d> axis(3);
  for (int i = 0; i < 3; ++i) {
    axis[i] = d[i].normalized();  // eq. 4.17
    s(i) = into_object(axis[i], nrm[i]);
    M(0, i) = s(i) * axis[i].dot(ex);  // eq. 4.19-4.22
    M(1, i) = s(i) * axis[i].dot(ey);
    M(2, i) = 1.0;                     // eq. 4.18
  }
  if (std::abs(M.determinant()) <= 1e-12) {
    throw std::invalid_argument(
        "grasp_force_three: eq. 4.23 is singular for this focus (e.g. it lies on the line "
        "through two contacts whose pressing axes then point the same way)");
  }
  const Eigen::Vector3d m = M.fullPivLu().solve(Eigen::Vector3d(0, 0, magnitude));  // eq. 4.23
  for (int i = 0; i < 3; ++i) g.forces.row(i) = m(i) * s(i) * axis[i].transpose();
  g.magnitudes = m;
  finish(g, points, normals);
  return g;
}

int internal_force_dimension(int num_contacts, int freedoms) {
  if (num_contacts < 1) {
    throw std::invalid_argument("internal_force_dimension: " + std::to_string(num_contacts) +
                                " contacts (need at least 1)");
  }
  if (freedoms < 0 || freedoms > 6) {
    throw std::invalid_argument("internal_force_dimension: U = " + std::to_string(freedoms) +
                                " is not in 0..6");
  }
  return 3 * (num_contacts - 2) + freedoms;  // eq. 4.27
}

int internal_force_dimension(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points) {
  check_finite(points, "a contact point", "internal_force_dimension");
  const auto n = points.rows();
  Eigen::MatrixXd G(6, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) = skew(points.row(i).transpose());
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(G);
  qr.setThreshold(1e-10);
  return internal_force_dimension(static_cast<int>(n), 6 - static_cast<int>(qr.rank()));
}

}  // namespace dexhand::slip
