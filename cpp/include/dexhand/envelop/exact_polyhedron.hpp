#pragma once
/// \file
/// Exact vertex enumeration and linear programming over polyhedra given by doubles,
/// with cddlib's GMP rational arithmetic (Debian libcdd-dev). Every double is converted
/// to a rational exactly (mpq_set_d), so the answers (empty or not, the vertices and
/// extreme rays, the LP status and the sign of its optimum) are exact for the numbers
/// given, and repeatable. Used by seed 001 (the vertices and extreme rays of the contact
/// force set, eq. 7-9, which the paper finds by breadth-first search) and seed 002
/// (Condition 3's linear programs, eq. 19).
///
/// Polyhedron convention: P = {x in R^n : A_eq x = b_eq, A_in x <= b_in}.

#include <Eigen/Core>

namespace dexhand {

/// The V-representation of a polyhedron: P = conv(vertices) + cone(rays).
/// A line of the polyhedron (lineality) is returned as two opposite rays.
struct PolyhedronGenerators {
  Eigen::MatrixXd vertices;  ///< n x (number of vertices); no columns if P is empty
  Eigen::MatrixXd rays;      ///< n x (number of extreme rays)
  bool empty() const { return vertices.cols() == 0; }
  bool bounded() const { return rays.cols() == 0; }
};

/// \brief Vertices and extreme rays of {x : A_eq x = b_eq, A_in x <= b_in}, exactly
/// (cddlib, double description method in GMP rationals; the doubles returned are the
/// exact rationals rounded once).
/// \param[in] A_eq k x n (k may be 0), \param[in] b_eq dim k
/// \param[in] A_in l x n (l may be 0), \param[in] b_in dim l; k + l >= 1, n >= 1
/// \throws std::invalid_argument on mismatched sizes, no constraint at all or a
///         non-finite entry; std::runtime_error if cddlib reports an error.
PolyhedronGenerators polyhedron_generators(const Eigen::MatrixXd& A_eq,
                                           const Eigen::VectorXd& b_eq,
                                           const Eigen::MatrixXd& A_in,
                                           const Eigen::VectorXd& b_in);

/// Outcome of an exact linear program.
enum class LpStatus { kOptimal, kInfeasible, kUnbounded };
const char* to_string(LpStatus s);

struct LinearProgramResult {
  LpStatus status = LpStatus::kInfeasible;
  double value = 0.0;     ///< optimum (rounded from the exact rational); 0 unless optimal
  int value_sign = 0;     ///< exact sign of the optimum (-1, 0, +1); 0 unless optimal
  Eigen::VectorXd x;      ///< an optimal vertex (rounded); empty unless optimal
};

/// \brief maximize c^T x subject to A_eq x = b_eq, A_in x <= b_in, exactly (cddlib's
/// GMP rational dual simplex: no iteration limit, no tolerance; "infeasible" and
/// "unbounded" are proofs, not a solver giving up).
/// \throws std::invalid_argument on mismatched sizes or non-finite entries;
///         std::runtime_error if cddlib reports an error.
LinearProgramResult exact_lp_maximize(const Eigen::VectorXd& c, const Eigen::MatrixXd& A_eq,
                                      const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                                      const Eigen::VectorXd& b_in);

}  // namespace dexhand
