#pragma once
/// \file
/// The constraint state of a grasp as a function of the grasp force and the external
/// wrench (seed 000 ch. 5-6 put together, as ch. 7 does): contact wrenches from the
/// fingertip stiffness (eq. 5.9), contact types from them (eq. 6.2, 6.17), the state
/// [c1..cm] (eq. 2.47), and the motion that state leaves under the external wrench
/// (eq. 3.2, with the finite-motion check of eq. 2.43 for a unique twist). Also the
/// constraint state map over a grid, and the inverse question: the grasp force
/// magnitudes at which the grasp is in a desired state.

#include <vector>

#include <Eigen/Core>

#include "dexhand/slip/contact_stiffness.hpp"
#include "dexhand/slip/finite_motion.hpp"
#include "dexhand/slip/permissible_twists.hpp"
#include "dexhand/slip/preferred_twists.hpp"

namespace dexhand::slip {

/// One fingertip contact of a SlipGrasp.
struct SlipContact {
  SpatialTransform frame;             ///< contact frame in the reference frame (z outward normal)
  FingertipStiffness stiffness = FingertipStiffness::Zero();  ///< eq. 5.1 (N/m, N m/rad)
  double mu = 1.0;                    ///< Coulomb coefficient (eq. 6.2)
  double twisting_coefficient = 0.0;  ///< beta of eq. 6.17 (N^(-1/3) m); 0: no twisting limit
  LocalSurface surface;               ///< the object's surface at the contact (eq. 2.39)
};

/// A grasp for the constraint-state analysis: contacts in one reference frame (the
/// object frame, origin where the external wrench is given).
struct SlipGrasp {
  std::vector<SlipContact> contacts;
  /// Restrict motions to the reference x-y plane (v_z = w_x = w_y = 0), as in the
  /// planar examples of ch. 7.2.
  bool planar = false;
  /// The finite magnitude (m or rad per unit twist) at which a unique twist is checked
  /// against the local surfaces (eq. 2.42).
  double finite_step = 1e-3;
  /// The contact frames.
  std::vector<SpatialTransform> frames() const;
};

/// \brief A contact at \p point with outward normal \p normal (frame of contact_frame()).
SlipContact make_slip_contact(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                              const FingertipStiffness& stiffness, double mu,
                              double twisting_coefficient = 0.0,
                              const LocalSurface& surface = LocalSurface::plane());

/// \brief Seed 000 eq. 5.9 + 6.17: the contact type of each contact when the grasp force
/// gives \p grasp_wrenches (contact frames) and the object carries \p external_wrench.
ConstraintState constraint_state(const SlipGrasp& grasp, const std::vector<Wrench>& grasp_wrenches,
                                 const Wrench& external_wrench);

/// The permissible twists of \p grasp in \p state (eq. 2.48, with the planar restriction).
TwistCone grasp_permissible_twists(const SlipGrasp& grasp, const ConstraintState& state);

/// The motion in one state under one external wrench.
struct StateMotion {
  SlipOutcome outcome = SlipOutcome::kHeld;
  Twist twist = Twist::Zero();  ///< the unit twist for kUniqueTwist
  /// kUniqueTwist whose finite motion a local surface forbids (eq. 2.43): held.
  bool finite_blocked = false;
};

/// \brief Seed 000 eq. 3.2 and 2.43: the motion in \p state under \p external_wrench; a
/// unique twist is checked against every touching contact's surface at
/// grasp.finite_step (blocked: outcome kHeld, finite_blocked true).
StateMotion state_motion(const SlipGrasp& grasp, const ConstraintState& state,
                         const Wrench& external_wrench);

/// A constraint state map: rows are external wrenches, columns grasp force magnitudes.
struct ConstraintStateMap {
  std::vector<double> magnitudes;            ///< the grasp force magnitudes m_g (N)
  std::vector<Wrench> external_wrenches;     ///< the external wrenches
  /// State codes, the contact type numbers as decimal digits ([2, 3] -> 23).
  Eigen::MatrixXi codes;
  /// SlipOutcome as int, per cell.
  Eigen::MatrixXi outcomes;
  /// The states, row-major (row * cols + col).
  std::vector<ConstraintState> states;
  /// The unique twist of each kUniqueTwist cell (zero otherwise), row-major.
  std::vector<Twist> twists;
};

/// \brief The constraint state code ([2, 3] -> 23).
int constraint_state_code(const ConstraintState& state);

/// \brief The constraint state map: for each external wrench and each grasp force
/// magnitude m, the state for grasp wrenches m * \p unit_grasp_wrenches (the wrenches
/// of m_g = 1, contact frames: eq. 4.13-4.14 and 4.26 are linear in m_g) and its motion.
ConstraintStateMap constraint_state_map(const SlipGrasp& grasp,
                                        const std::vector<Wrench>& unit_grasp_wrenches,
                                        const std::vector<double>& magnitudes,
                                        const std::vector<Wrench>& external_wrenches);

/// An interval of grasp force magnitudes (N).
struct MagnitudeInterval {
  double lo = 0.0, hi = 0.0;
};

/// \brief The inverse question: the grasp force magnitudes in [\p lo, \p hi] at which the
/// grasp is in \p desired under \p external_wrench. Each contact's type changes only
/// where a polynomial in m changes sign (F = 0; |f_t|^2 = mu^2 F^2; |m_z|^3 = beta^3 F^4),
/// so the boundaries are the real roots of those polynomials (companion-matrix
/// eigenvalues, polished by Newton's method), and the state is constant between them.
/// The interval ends are those roots (their states are not asserted).
std::vector<MagnitudeInterval> grasp_force_range(const SlipGrasp& grasp,
                                                 const std::vector<Wrench>& unit_grasp_wrenches,
                                                 const Wrench& external_wrench,
                                                 const ConstraintState& desired, double lo,
                                                 double hi);

/// \brief The magnitudes in [lo, hi] where some contact's type can change (the roots of
/// grasp_force_range), sorted.
std::vector<double> grasp_force_boundaries(const SlipGrasp& grasp,
                                           const std::vector<Wrench>& unit_grasp_wrenches,
                                           const Wrench& external_wrench, double lo, double hi);

}  // namespace dexhand::slip
