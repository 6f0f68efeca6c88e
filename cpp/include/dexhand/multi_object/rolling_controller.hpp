#pragma once
/// \file
/// Seed 002 sec. 6 and 8: the object-motion controller for several objects under
/// rolling contacts, eq. 22-23 (joint torques) and eq. 24 (joint velocities), derived
/// here from first principles because the OCR text of eq. 22-23 is garbled.
///
/// With p_B = B zeta' (B = object_motion_basis(), the motions the object-object
/// contacts allow) and at rest (h = 0), the objects obey M_B B zeta'' = D_LB^T f_CB +
/// D_O^T f_CO. Since D_O B = 0, B^T removes the unknown object-object forces:
///   M_z zeta'' = L^T f_CB,   M_z = B^T M_B B,   L = D_LB B          (eq. 17, projected)
/// The fingers (joint velocities th', J_F th' = p_LF = L zeta', eq. 20; dynamics
/// M_F th'' + h_F = tau - J_F^T f_CB, eq. 21) add their reflected inertia:
///   F = M~ (zeta''_d - K_v e' - K_p e) + h~,  M~ = M_z + L^T J_F^-T M_F J_F^-1 L  (eq. 23)
///   tau = J_F^T (L^T)^+ F + J_F^T N k                                            (eq. 22)
/// with e = zeta - zeta_d, N an orthonormal basis of Ker(L^T) (the internal forces
/// among the finger contacts) and k the internal-force coordinates. Condition 1 (L of
/// full column rank) makes L^T (L^T)^+ = I, so zeta'' follows zeta''_d - K_v e' - K_p e.
/// h~ holds the velocity (centrifugal, Coriolis, d/dt J_F and d/dt B) terms, which
/// vanish at rest; the caller passes its own h~ when the grasp moves fast.
/// The constructor allocates (bases, pseudo-inverses, workspaces); torque() and
/// contact_forces() return new vectors (they allocate); torque_into() is the per-tick
/// form for a 1 kHz loop: it writes into the caller's vector and allocates nothing.
/// Velocity form (eq. 24, Hiroshima Hand experiment): th' = K J_F^+ L (zeta_d - zeta).

#include <cstdint>

#include <Eigen/Core>

#include "dexhand/multi_object/multi_object_grasp.hpp"

namespace dexhand {

class RollingController {
 public:
  /// \param[in] grasp the grasp (Condition 1 must hold)
  /// \param[in] finger_jacobian J_F (cn x s): contact-point motion per joint velocity,
  ///            rows ordered as the finger contacts of \p grasp
  /// \param[in] finger_inertia M_F (s x s), symmetric positive semidefinite
  /// \throws std::invalid_argument on sizes, non-finite entries, or Condition 1 failing
  ///         (the finger motion would not fix the objects': no controller).
  RollingController(const MultiObjectGrasp& grasp, const Eigen::MatrixXd& finger_jacobian,
                    const Eigen::MatrixXd& finger_inertia);

  int motion_dimension() const { return static_cast<int>(B_.cols()); }  ///< I_M
  int internal_dimension() const { return static_cast<int>(N_.cols()); }
  const Eigen::MatrixXd& motion_basis() const { return B_; }          ///< B (dm x I_M)
  const Eigen::MatrixXd& finger_motion_map() const { return L_; }     ///< L (cn x I_M)
  const Eigen::MatrixXd& inertia() const { return M_; }               ///< M~ (I_M x I_M)
  const Eigen::MatrixXd& internal_basis() const { return N_; }        ///< N (cn x ..)

  /// \brief Eq. 22-23: joint torques (dim s, N m).
  /// \param[in] e, e_dot  zeta - zeta_d and its rate (dim I_M)
  /// \param[in] zeta_dd_d desired zeta'' (dim I_M)
  /// \param[in] kp, kv    diagonal gains (dim I_M, 1/s^2 and 1/s)
  /// \param[in] k         internal force coordinates (dim internal_dimension(), N)
  /// \param[in] h         h~ (dim I_M); zero at rest
  /// \throws std::invalid_argument on sizes or non-finite values.
  Eigen::VectorXd torque(const Eigen::VectorXd& e, const Eigen::VectorXd& e_dot,
                         const Eigen::VectorXd& zeta_dd_d, const Eigen::VectorXd& kp,
                         const Eigen::VectorXd& kv, const Eigen::VectorXd& k,
                         const Eigen::VectorXd& h) const;

  /// \brief The finger contact forces f_CB (dim cn) that torque() asks for.
  Eigen::VectorXd contact_forces(const Eigen::VectorXd& e, const Eigen::VectorXd& e_dot,
                                 const Eigen::VectorXd& zeta_dd_d, const Eigen::VectorXd& kp,
                                 const Eigen::VectorXd& kv, const Eigen::VectorXd& k,
                                 const Eigen::VectorXd& h) const;

  /// \brief Eq. 22-23 for the control loop: the joint torques written into \p tau
  /// (dim s), with the same arguments as torque().
  /// \return false, with \p tau set to zero (no torque: the safe command), when a size
  ///         is wrong or an input is not finite; rejected_calls() counts those.
  /// @note Real-time safe: no allocation, no locks, no exceptions, no I/O (the
  ///       workspaces are sized by the constructor). Not thread-safe: one caller.
  bool torque_into(const Eigen::Ref<const Eigen::VectorXd>& e,
                   const Eigen::Ref<const Eigen::VectorXd>& e_dot,
                   const Eigen::Ref<const Eigen::VectorXd>& zeta_dd_d,
                   const Eigen::Ref<const Eigen::VectorXd>& kp,
                   const Eigen::Ref<const Eigen::VectorXd>& kv,
                   const Eigen::Ref<const Eigen::VectorXd>& k,
                   const Eigen::Ref<const Eigen::VectorXd>& h, Eigen::Ref<Eigen::VectorXd> tau);

  /// Calls of torque_into() that were rejected (bad size or non-finite input).
  std::int64_t rejected_calls() const { return rejected_calls_; }

  /// \brief Eq. 24: joint velocities th' = K J_F^+ L (zeta_d - zeta), K = diag(gain) (dim s).
  Eigen::VectorXd joint_velocity(const Eigen::VectorXd& zeta_error_d_minus_zeta,
                                 const Eigen::VectorXd& gain) const;

 private:
  Eigen::MatrixXd JF_, B_, L_, M_, N_, LtPinv_, JFpinv_;
  // torque_into()'s workspaces: eq. 23's bracket and F (dim I_M), f_CB (dim cn).
  Eigen::VectorXd a_, F_, f_;
  std::int64_t rejected_calls_ = 0;
};

}  // namespace dexhand
