#pragma once
/// \file
/// MarginLp: the largest uniform margin t of a set of two-sided linear rows, an LP solved
/// by a dense primal simplex with Bland's rule, allocation-free after construction. The
/// force distribution's verdict (ForceVerdict, force_distribution.hpp) is read from its
/// answer when OSQP does not converge: whether the rows can be met is a fact about the
/// data, decided by a finite pivot sequence, not by how far ADMM got in max_iter.
///
///     maximise t   over (x, t), x dim n
///     s.t.   a_i x + t <= u_i    (rows with u_i < 1e29)
///           -a_i x + t <= -l_i   (rows with l_i > -1e29)
///           |x_j - c_j| <= box   (so that a vertex exists and the LP is bounded)
///            t <= t_cap
///
/// The start is the vertex x = c - box (the lower box sides) with t the least slack.
/// Bland's rule (the smallest index leaves and enters) ends in finitely many pivots in
/// exact arithmetic; each pivot re-solves the basis from scratch (LU, partial pivoting)
/// so rounding does not build up. A run that hits max_pivots or a singular basis says so
/// (kPivotLimit / kSingular) and is never read as an answer.
///
/// At the optimum, multipliers mu >= 0 of the basic sides give c = e_t = sum mu_c M_c:
/// sum over the rows' sides mu = 1 - mu_cap, and y_i = mu(upper_i) - mu(lower_i) is a
/// Farkas vector of the rows when t* < 0 (A^T y = -(box sides' part), y.b = t* - ...),
/// see multipliers(). The caller checks any certificate itself.

#include <vector>

#include <Eigen/Core>

namespace dexhand {

class MarginLp {
 public:
  enum class Outcome { kOptimal, kPivotLimit, kSingular };

  /// Sized for \p rows rows on \p n variables (allocates).
  MarginLp(int rows, int n);

  /// \brief Solve with the rows l <= A x <= u (A: rows x n, only its first n columns are
  /// read), box centre \p centre (dim n) and half-width \p box (> 0), cap \p t_cap.
  /// @note Real-time safe: no allocation, no locks, no I/O; at most max_pivots pivots,
  /// each O(n^3 + rows n).
  Outcome solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& l,
                const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& centre,
                double box, double t_cap, int max_pivots) noexcept;

  double t() const { return t_; }                  ///< the optimal margin t*
  const Eigen::VectorXd& x() const { return x_; }  ///< the optimal x (dim n)
  /// Per row, y_i = mu(upper side) - mu(lower side) at the optimum (dim rows).
  const Eigen::VectorXd& multipliers() const { return y_; }
  double box_multipliers() const { return box_mu_; }  ///< sum of the box sides' mu
  int pivots() const { return pivots_; }

 private:
  double row_dot(int c, const Eigen::Ref<const Eigen::MatrixXd>& A, const double* v) const noexcept;
  double rhs(int c, const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u,
             const Eigen::Ref<const Eigen::VectorXd>& centre) const noexcept;
  bool exists(int c, const Eigen::Ref<const Eigen::VectorXd>& l, const Eigen::Ref<const Eigen::VectorXd>& u) const noexcept;
  static bool factor(Eigen::MatrixXd& M, std::vector<int>& perm, int n) noexcept;
  static void lu_solve(const Eigen::MatrixXd& M, const std::vector<int>& perm, int n, double* b) noexcept;

  int rows_ = 0, n_ = 0, n1_ = 0, ncon_ = 0;
  double box_ = 0.0, t_cap_ = 0.0;
  Eigen::MatrixXd B_, Bt_;         // n1 x n1: the basic sides' rows, and its transpose (LU in place)
  std::vector<int> perm_, permt_;  // LU row pivots of B_, Bt_
  std::vector<int> basis_;         // n1 basic side indices
  std::vector<char> in_basis_;     // ncon
  Eigen::VectorXd xt_, mu_, d_, rhs_b_, y_, x_;
  double t_ = 0.0, box_mu_ = 0.0;
  int pivots_ = 0;
};

}  // namespace dexhand
