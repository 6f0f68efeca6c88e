#include "dexhand/multi_object/multi_object_grasp.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "dexhand/spatial/spatial_transform.hpp"

namespace dexhand {
namespace {

void check_vec(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) throw std::invalid_argument("MultiObjectGrasp: " + what + " is not finite");
}

void check_normal(const Eigen::Vector3d& n, GraspSpace space, const std::string& what) {
  check_vec(n, what);
  const double len = space == GraspSpace::kPlanar ? n.head<2>().norm() : n.norm();
  if (len < 1e-9) {
    throw std::invalid_argument("MultiObjectGrasp: " + what + " is zero" +
                                (space == GraspSpace::kPlanar ? " in the plane" : ""));
  }
}

void check_mu(double mu, double mu_t, const std::string& what) {
  if (!(mu > 0.0) || !std::isfinite(mu)) {
    throw std::invalid_argument("MultiObjectGrasp: " + what + " friction mu must be > 0");
  }
  if (!(mu_t >= 0.0) || !std::isfinite(mu_t)) {
    throw std::invalid_argument("MultiObjectGrasp: " + what + " mu_torsion must be >= 0");
  }
}

}  // namespace

MultiObjectGrasp::MultiObjectGrasp(GraspSpace space, std::vector<GraspObject> objects,
                                   std::vector<FingerObjectContact> finger_contacts,
                                   std::vector<ObjectObjectContact> object_contacts)
    : space_(space),
      objects_(std::move(objects)),
      finger_contacts_(std::move(finger_contacts)),
      object_contacts_(std::move(object_contacts)) {
  const int m = num_objects();
  if (m == 0) throw std::invalid_argument("MultiObjectGrasp: no object");
  if (finger_contacts_.empty() && object_contacts_.empty()) {
    throw std::invalid_argument("MultiObjectGrasp: no contact (empty contact sets)");
  }
  for (int i = 0; i < m; ++i) {
    const GraspObject& o = objects_[static_cast<size_t>(i)];
    const std::string w = "object " + std::to_string(i);
    check_vec(o.center, w + " centre");
    if (!(o.mass > 0.0) || !std::isfinite(o.mass)) {
      throw std::invalid_argument("MultiObjectGrasp: " + w + " mass must be > 0");
    }
    if (!o.inertia.allFinite() || !o.inertia.isApprox(o.inertia.transpose(), 1e-12) ||
        o.inertia.llt().info() != Eigen::Success) {
      throw std::invalid_argument("MultiObjectGrasp: " + w +
                                  " inertia is not symmetric positive definite");
    }
  }
  for (size_t j = 0; j < finger_contacts_.size(); ++j) {
    const FingerObjectContact& c = finger_contacts_[j];
    const std::string w = "finger contact " + std::to_string(j);
    if (c.object < 0 || c.object >= m) {
      throw std::invalid_argument("MultiObjectGrasp: " + w + " touches object " +
                                  std::to_string(c.object) + ", not in [0, " +
                                  std::to_string(m) + ")");
    }
    check_vec(c.point, w + " point");
    check_normal(c.normal, space, w + " normal");
    check_mu(c.mu, c.mu_torsion, w);
  }
  for (size_t t = 0; t < object_contacts_.size(); ++t) {
    const ObjectObjectContact& c = object_contacts_[t];
    const std::string w = "object contact " + std::to_string(t);
    if (c.object_i < 0 || c.object_l >= m || c.object_i >= c.object_l) {
      throw std::invalid_argument("MultiObjectGrasp: " + w + " between objects " +
                                  std::to_string(c.object_i) + " and " +
                                  std::to_string(c.object_l) +
                                  ": need 0 <= object_i < object_l < " + std::to_string(m));
    }
    check_vec(c.point, w + " point");
    check_normal(c.normal, space, w + " normal");
    check_mu(c.mu, c.mu_torsion, w);
  }
}

Eigen::MatrixXd MultiObjectGrasp::contact_rows(int object, const Eigen::Vector3d& point,
                                               const Eigen::Vector3d& n) const {
  const Eigen::Vector3d r = point - objects_[static_cast<size_t>(object)].center;
  if (space_ == GraspSpace::kPlanar) {
    Eigen::MatrixXd D(2, 3);
    D << 1, 0, -r.y(), 0, 1, r.x();  // v + w x r in the plane
    return D;
  }
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(4, 6);  // seed 002 eq. 1: [I, -(r x); 0, n^T]
  D.block<3, 3>(0, 0).setIdentity();
  D.block<3, 3>(0, 3) = -skew(r);
  D.block<1, 3>(3, 3) = n.normalized().transpose();
  return D;
}

Eigen::MatrixXd MultiObjectGrasp::D_L() const {
  const int c = rows_per_contact(), n = num_fingers(), r = num_object_contacts();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(c * (n + r), c * n);
  D.topRows(c * n).setIdentity();
  return D;
}

Eigen::MatrixXd MultiObjectGrasp::D_LB() const {
  const int c = rows_per_contact(), d = coordinates_per_object();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(c * num_fingers(), d * num_objects());
  for (int j = 0; j < num_fingers(); ++j) {
    const FingerObjectContact& k = finger_contacts_[static_cast<size_t>(j)];
    D.block(c * j, d * k.object, c, d) = contact_rows(k.object, k.point, k.normal);
  }
  return D;
}

Eigen::MatrixXd MultiObjectGrasp::D_O() const {
  const int c = rows_per_contact(), d = coordinates_per_object();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(c * num_object_contacts(), d * num_objects());
  for (int t = 0; t < num_object_contacts(); ++t) {
    const ObjectObjectContact& k = object_contacts_[static_cast<size_t>(t)];
    D.block(c * t, d * k.object_i, c, d) = contact_rows(k.object_i, k.point, k.normal);
    D.block(c * t, d * k.object_l, c, d) = -contact_rows(k.object_l, k.point, k.normal);
  }
  return D;
}

Eigen::MatrixXd MultiObjectGrasp::D_B() const {
  Eigen::MatrixXd D(rows_per_contact() * (num_fingers() + num_object_contacts()),
                    coordinates_per_object() * num_objects());
  D << D_LB(), D_O();
  return D;
}

Eigen::MatrixXd MultiObjectGrasp::mass_matrix() const {
  const int d = coordinates_per_object();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(d * num_objects(), d * num_objects());
  for (int i = 0; i < num_objects(); ++i) {
    const GraspObject& o = objects_[static_cast<size_t>(i)];
    if (space_ == GraspSpace::kPlanar) {
      M(d * i, d * i) = M(d * i + 1, d * i + 1) = o.mass;
      M(d * i + 2, d * i + 2) = o.inertia(2, 2);
    } else {
      M.block<3, 3>(d * i, d * i) = o.mass * Eigen::Matrix3d::Identity();
      M.block<3, 3>(d * i + 3, d * i + 3) = o.inertia;
    }
  }
  return M;
}

}  // namespace dexhand
