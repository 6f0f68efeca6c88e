#include "dexhand/multi_object/rolling_controller.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "dexhand/multi_object/grasp_conditions.hpp"

namespace dexhand {
namespace {

Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) {
  return A.completeOrthogonalDecomposition().pseudoInverse();
}

void check(const Eigen::VectorXd& v, long n, const char* what) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string("RollingController: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n));
  }
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string("RollingController: ") + what + " is not finite");
  }
}

}  // namespace

RollingController::RollingController(const MultiObjectGrasp& grasp,
                                     const Eigen::MatrixXd& finger_jacobian,
                                     const Eigen::MatrixXd& finger_inertia)
    : JF_(finger_jacobian) {
  const long cn = grasp.rows_per_contact() * grasp.num_fingers();
  if (cn == 0) throw std::invalid_argument("RollingController: the grasp has no finger contact");
  if (JF_.rows() != cn || JF_.cols() < 1) {
    throw std::invalid_argument("RollingController: J_F is " + std::to_string(JF_.rows()) +
                                " x " + std::to_string(JF_.cols()) + ", expected " +
                                std::to_string(cn) + " rows");
  }
  if (finger_inertia.rows() != JF_.cols() || finger_inertia.cols() != JF_.cols()) {
    throw std::invalid_argument("RollingController: M_F must be s x s with s = " +
                                std::to_string(JF_.cols()));
  }
  if (!JF_.allFinite() || !finger_inertia.allFinite()) {
    throw std::invalid_argument("RollingController: non-finite J_F or M_F");
  }
  if (!condition_1(grasp)) {
    throw std::invalid_argument("RollingController: Condition 1 fails (Ker L != 0): the "
                                "fingers do not determine the objects' motion");
  }
  if (numerical_rank(JF_) < cn) {
    throw std::invalid_argument("RollingController: J_F is singular (rank < " +
                                std::to_string(cn) + "): a singular finger configuration");
  }
  B_ = object_motion_basis(grasp);
  L_ = grasp.D_LB() * B_;
  JFpinv_ = pinv(JF_);
  // Eq. 23's inertia: objects along B, plus the fingers' reflected inertia.
  const Eigen::MatrixXd JL = JFpinv_ * L_;  // joint motion per zeta'
  M_ = B_.transpose() * grasp.mass_matrix() * B_ + JL.transpose() * finger_inertia * JL;
  LtPinv_ = pinv(L_.transpose());
  N_ = kernel_basis(L_.transpose());
  a_.setZero(B_.cols());
  F_.setZero(B_.cols());
  f_.setZero(cn);
}

bool RollingController::torque_into(const Eigen::Ref<const Eigen::VectorXd>& e,
                                    const Eigen::Ref<const Eigen::VectorXd>& e_dot,
                                    const Eigen::Ref<const Eigen::VectorXd>& zeta_dd_d,
                                    const Eigen::Ref<const Eigen::VectorXd>& kp,
                                    const Eigen::Ref<const Eigen::VectorXd>& kv,
                                    const Eigen::Ref<const Eigen::VectorXd>& k,
                                    const Eigen::Ref<const Eigen::VectorXd>& h,
                                    Eigen::Ref<Eigen::VectorXd> tau) {
  const long im = B_.cols();
  const bool sizes = e.size() == im && e_dot.size() == im && zeta_dd_d.size() == im &&
                     kp.size() == im && kv.size() == im && h.size() == im &&
                     k.size() == N_.cols() && tau.size() == JF_.cols();
  if (!sizes || !e.allFinite() || !e_dot.allFinite() || !zeta_dd_d.allFinite() ||
      !kp.allFinite() || !kv.allFinite() || !k.allFinite() || !h.allFinite()) {
    tau.setZero();
    ++rejected_calls_;
    return false;
  }
  a_ = zeta_dd_d - kv.cwiseProduct(e_dot) - kp.cwiseProduct(e);  // eq. 23's bracket
  F_.noalias() = M_ * a_;                                         // eq. 23
  F_ += h;
  f_.noalias() = LtPinv_ * F_;                                    // eq. 22 before J_F^T
  f_.noalias() += N_ * k;
  tau.noalias() = JF_.transpose() * f_;                           // eq. 22
  return true;
}

Eigen::VectorXd RollingController::contact_forces(const Eigen::VectorXd& e,
                                                  const Eigen::VectorXd& e_dot,
                                                  const Eigen::VectorXd& zeta_dd_d,
                                                  const Eigen::VectorXd& kp,
                                                  const Eigen::VectorXd& kv,
                                                  const Eigen::VectorXd& k,
                                                  const Eigen::VectorXd& h) const {
  const long im = B_.cols();
  check(e, im, "e");
  check(e_dot, im, "e_dot");
  check(zeta_dd_d, im, "zeta_dd_d");
  check(kp, im, "kp");
  check(kv, im, "kv");
  check(h, im, "h");
  check(k, N_.cols(), "k");
  const Eigen::VectorXd a =
      zeta_dd_d - kv.cwiseProduct(e_dot) - kp.cwiseProduct(e);     // eq. 23's bracket
  const Eigen::VectorXd F = M_ * a + h;                             // eq. 23
  return LtPinv_ * F + N_ * k;                                      // eq. 22 before J_F^T
}

Eigen::VectorXd RollingController::torque(const Eigen::VectorXd& e, const Eigen::VectorXd& e_dot,
                                          const Eigen::VectorXd& zeta_dd_d,
                                          const Eigen::VectorXd& kp, const Eigen::VectorXd& kv,
                                          const Eigen::VectorXd& k,
                                          const Eigen::VectorXd& h) const {
  return JF_.transpose() * contact_forces(e, e_dot, zeta_dd_d, kp, kv, k, h);  // eq. 22
}

Eigen::VectorXd RollingController::joint_velocity(const Eigen::VectorXd& d,
                                                  const Eigen::VectorXd& gain) const {
  check(d, B_.cols(), "zeta_d - zeta");
  check(gain, JF_.cols(), "gain");
  return gain.asDiagonal() * (JFpinv_ * (L_ * d));  // eq. 24
}

}  // namespace dexhand
