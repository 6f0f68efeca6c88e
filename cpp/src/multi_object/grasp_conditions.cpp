#include "dexhand/multi_object/grasp_conditions.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace dexhand {

int numerical_rank(const Eigen::MatrixXd& M, double tol) {
  if (M.size() == 0) return 0;
  if (!M.allFinite()) throw std::invalid_argument("numerical_rank: non-finite matrix");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const Eigen::VectorXd& s = svd.singularValues();
  const double thresh = tol * std::max(1.0, s(0));
  return static_cast<int>((s.array() > thresh).count());
}

Eigen::MatrixXd kernel_basis(const Eigen::MatrixXd& M, double tol) {
  if (M.rows() == 0) return Eigen::MatrixXd::Identity(M.cols(), M.cols());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const int r = numerical_rank(M, tol);
  return svd.matrixV().rightCols(M.cols() - r);
}

int motion_dimension(const MultiObjectGrasp& g, double tol) {
  const int c = g.rows_per_contact(), d = g.coordinates_per_object();
  const int n = g.num_fingers(), m = g.num_objects();
  Eigen::MatrixXd LB(c * (n + g.num_object_contacts()), c * n + d * m);
  LB << -g.D_L(), g.D_B();
  const int first = c * n + d * m - numerical_rank(LB, tol);  // eq. 4, first row
  const int second = d * m - numerical_rank(g.D_O(), tol);    // eq. 4, second row
  if (first != second) {
    throw std::logic_error("motion_dimension: the two forms of eq. 4 disagree (" +
                           std::to_string(first) + " vs " + std::to_string(second) +
                           "): the rank tolerance sits on a singular value");
  }
  return second;
}

Eigen::MatrixXd object_motion_basis(const MultiObjectGrasp& g, double tol) {
  return kernel_basis(g.D_O(), tol);
}

Eigen::MatrixXd finger_motion_map(const MultiObjectGrasp& g, double tol) {
  return g.D_LB() * object_motion_basis(g, tol);
}

bool condition_1(const MultiObjectGrasp& g, double tol) {
  const Eigen::MatrixXd L = finger_motion_map(g, tol);
  if (L.cols() == 0) return true;  // nothing can move
  return numerical_rank(L, tol) == L.cols();
}

Eigen::MatrixXd dependency_matrix(const MultiObjectGrasp& g) {
  const Eigen::MatrixXd Minv = g.mass_matrix().inverse();
  const Eigen::MatrixXd DO = g.D_O();
  Eigen::MatrixXd A(DO.rows(), g.D_LB().rows() + DO.rows());
  A << DO * Minv * g.D_LB().transpose(), DO * Minv * DO.transpose();
  return A;
}

Eigen::VectorXd dependency_offset(const MultiObjectGrasp& g, const Eigen::VectorXd& h_B,
                                  const Eigen::VectorXd& dDO_pB) {
  const Eigen::MatrixXd DO = g.D_O();
  if (h_B.size() != DO.cols() || dDO_pB.size() != DO.rows()) {
    throw std::invalid_argument("dependency_offset: h_B needs " + std::to_string(DO.cols()) +
                                " entries and dDO_pB " + std::to_string(DO.rows()));
  }
  return DO * g.mass_matrix().inverse() * h_B - dDO_pB;
}

Eigen::VectorXd object_contact_forces(const MultiObjectGrasp& g, const Eigen::VectorXd& f_CB,
                                      const Eigen::VectorXd& b, double tol) {
  const Eigen::MatrixXd DO = g.D_O();
  const Eigen::MatrixXd DLB = g.D_LB();
  if (f_CB.size() != DLB.rows() || b.size() != DO.rows()) {
    throw std::invalid_argument("object_contact_forces: f_CB needs " +
                                std::to_string(DLB.rows()) + " entries and b " +
                                std::to_string(DO.rows()));
  }
  if (!f_CB.allFinite() || !b.allFinite()) {
    throw std::invalid_argument("object_contact_forces: non-finite input");
  }
  if (!condition_2(g, tol)) {
    throw std::domain_error("object_contact_forces: Condition 2 fails (rank D_O < " +
                            std::to_string(DO.rows()) +
                            "): the object-object contact forces are not unique");
  }
  const Eigen::MatrixXd Minv = g.mass_matrix().inverse();
  const Eigen::MatrixXd S = DO * Minv * DO.transpose();
  return S.partialPivLu().solve(-DO * Minv * DLB.transpose() * f_CB + b);
}

bool condition_2(const MultiObjectGrasp& g, double tol) {
  const Eigen::MatrixXd DO = g.D_O();
  return numerical_rank(DO, tol) == DO.rows();
}

InternalForceDimensions internal_force_dimensions(const MultiObjectGrasp& g, double tol) {
  InternalForceDimensions d;
  const Eigen::MatrixXd DB = g.D_B();
  const Eigen::MatrixXd DO = g.D_O();
  d.total = static_cast<int>(DB.rows()) - numerical_rank(DB, tol);
  d.among_objects = static_cast<int>(DO.rows()) - numerical_rank(DO, tol);
  return d;
}

}  // namespace dexhand
