#pragma once
/// \file
/// Seed 002 sec. 3-4: the dimension of object motion I_M (Def. 1), Condition 1 (eq. 7),
/// the dependency of the object-object contact forces A f_C = b and its unique solution
/// (eq. 10-11), Condition 2 (eq. 12), and the dimensions of internal force I_I, I_IO
/// (Def. 2).
///
/// Ranks are numerical: the number of singular values above tol * max(1, sigma_max)
/// (Eigen's JacobiSVD: deterministic, no iteration limit). The geometry of a grasp is
/// real-valued (contact points on circles), so an exact rational rank of its rounded
/// doubles would call every degenerate configuration (fig. 3(b)) full rank; the tests
/// cross-check these ranks against exact rational ranks of integer-coordinate grasps.

#include <Eigen/Core>

#include "dexhand/multi_object/multi_object_grasp.hpp"

namespace dexhand {

/// Default relative tolerance of the numerical ranks.
constexpr double kMultiObjectRankTolerance = 1e-9;

/// \brief Numerical rank (see the file comment). Empty matrices have rank 0.
int numerical_rank(const Eigen::MatrixXd& M, double tol = kMultiObjectRankTolerance);

/// \brief Orthonormal basis (cols x (cols - rank)) of Ker(M), from the SVD.
Eigen::MatrixXd kernel_basis(const Eigen::MatrixXd& M, double tol = kMultiObjectRankTolerance);

/// \brief Def. 1, eq. 4: I_M = cn + dm - rank[-D_L D_B] = dm - rank D_O.
/// Both forms are computed; \throws std::logic_error if they disagree (they cannot in
/// exact arithmetic; a disagreement means the tolerance sits on a singular value).
int motion_dimension(const MultiObjectGrasp& g, double tol = kMultiObjectRankTolerance);

/// \brief B (dm x I_M): an orthonormal basis of Ker(D_O), the object motions the
/// object-object contacts allow; zeta = B^T p_B is the paper's zeta (eq. 5) with
/// E_L = 0, E_B = B^T, and p_B = B zeta (eq. 6).
Eigen::MatrixXd object_motion_basis(const MultiObjectGrasp& g,
                                    double tol = kMultiObjectRankTolerance);

/// \brief L = D_LB B (cn x I_M): finger-contact motions p_LF = L zeta (eq. 6).
Eigen::MatrixXd finger_motion_map(const MultiObjectGrasp& g,
                                  double tol = kMultiObjectRankTolerance);

/// \brief Condition 1 (eq. 7): Ker(L) = 0, the finger motion determines the objects'.
bool condition_1(const MultiObjectGrasp& g, double tol = kMultiObjectRankTolerance);

/// \brief A = [D_O M_B^-1 D_LB^T, D_O M_B^-1 D_O^T] (cr x (cn + cr)), eq. 10.
Eigen::MatrixXd dependency_matrix(const MultiObjectGrasp& g);

/// \brief b = D_O M_B^-1 h_B - (d/dt D_O) p_B (cr), eq. 10, for given h_B (dm: the
/// centrifugal and Coriolis wrenches, with the sign of eq. 8: M p_B' + h_B = D_B^T f_C)
/// and the product (d/dt D_O) p_B (cr). At rest both are zero.
Eigen::VectorXd dependency_offset(const MultiObjectGrasp& g, const Eigen::VectorXd& h_B,
                                  const Eigen::VectorXd& dDO_pB);

/// \brief Eq. 11: the object-object contact forces f_CO (cr) for finger forces f_CB
/// (cn): (D_O M^-1 D_O^T)^-1 (-D_O M^-1 D_LB^T f_CB + b).
/// \throws std::domain_error if Condition 2 fails (D_O M^-1 D_O^T singular: f_CO is
///         not unique), std::invalid_argument on sizes.
Eigen::VectorXd object_contact_forces(const MultiObjectGrasp& g, const Eigen::VectorXd& f_CB,
                                      const Eigen::VectorXd& b,
                                      double tol = kMultiObjectRankTolerance);

/// \brief Condition 2 (eq. 12): rank D_O = cr (4r spatial, 2r planar), i.e. I_IO = 0.
/// With no object-object contact it holds trivially.
bool condition_2(const MultiObjectGrasp& g, double tol = kMultiObjectRankTolerance);

struct InternalForceDimensions {
  int total = 0;          ///< I_I = cn + cr - rank D_B (eq. 14)
  int among_objects = 0;  ///< I_IO = cr - rank D_O (eq. 15)
};

/// \brief Def. 2, eq. 14-15.
InternalForceDimensions internal_force_dimensions(const MultiObjectGrasp& g,
                                                  double tol = kMultiObjectRankTolerance);

}  // namespace dexhand
