#pragma once
/// \file
/// ForceDistribution: the force-distribution QP solved at every control tick (seed 003,
/// last section: "a force distribution problem must be solved at each time instant").
///
/// Problem. Given a Grasp (G, 6 x m), the external wrench w_ext on the object (palm
/// axes, about the object origin: gravity, disturbances, the computed-torque demand),
/// normal-force bounds [f_min, f_max] and a desired internal force lambda_d (dim m),
/// find contact forces lambda (dim m, contact-frame components, applied by the hand to
/// the object) with
///
///     G lambda + w_ext = 0                       (balance; sign convention of grasp.hpp)
///     lambda_i in the L-sided pyramid of contact i (inscribed by default; + torsion rows)
///     f_min <= f_n,i <= f_max
///     lo <= D lambda <= hi                       (optional linear rows, set_linear_rows)
///
/// minimising 1/2 (lambda_h - lambda_d)^T W (lambda_h - lambda_d), where lambda_h is the
/// internal (null-space) part of lambda and W = diag(weights) (default I). A soft
/// finger's moment m_n is measured there as m_n / mu_torsion (N), the normal force that
/// would carry it at the torsion limit, so that moments and forces weigh alike and the
/// QP stays well conditioned.
///
/// Formulation (why it is fast). Seed 003 eq. 4: lambda = lambda_p + N(G) z, with
/// lambda_p = -G^+ w_ext (from a column-pivoted QR of G^T, which also gives an
/// orthonormal N(G); both in the internal units above). The QP is solved for z (m - rank G variables, 6 for four hard
/// fingers): no equality rows, balance exact to rounding by construction, the cone rows
/// C N (dense, fixed pattern) and bounds shifted by lambda_p. OSQP's workspace is set up
/// once (constructor); a call updates the values of A (and P when W != I), q, l, u,
/// refactors the fixed-pattern KKT matrix, warm-starts x from the last good forces
/// projected onto the new null space (z0 = N^T (lambda_last - lambda_p), so a changing
/// basis does not matter) and y from the last good duals (rows are physical cone faces),
/// and runs a bounded number of ADMM iterations with a time limit. Scaling is off (the
/// rows are unit-norm and N is orthonormal).
///
/// Polishing (the exactness step). ADMM converges linearly, so a tight tolerance costs
/// many iterations. Instead, every polish_interval iterations the active set is read
/// off OSQP's iterate (OSQP's own polishing rule) and the equality-constrained QP on
/// it is solved exactly (k x k dense Cholesky and Schur complement, allocation-free);
/// the result is accepted only if it satisfies the KKT conditions of the whole QP
/// (primal feasibility of every row and the signs of the multipliers, to 1e-9), which
/// makes it THE optimum to rounding error, tighter than any ADMM tolerance. Before any
/// ADMM iteration the active set of the previous call is tried the same way
/// (reuse_active_set): in a slowly moving grasp it is usually still right, and the call
/// then costs one small dense solve. A guessed set that fails the check is corrected by
/// a few primal-dual active-set steps (drop the row with the worst wrong-sign multiplier,
/// else add the most violated row), each again fully KKT-checked; at a degenerate vertex
/// (more active rows than variables) the bases that leave out one or two rows are tried. If no polish verifies,
/// OSQP runs to eps_abs/eps_rel as usual. Either way the answer is then checked against
/// the EXACT cones, the bounds and the balance before it is called feasible. (So OSQP
/// does not run at all on a tick whose previous active set verifies: iterations = 0; set
/// reuse_active_set = false to run ADMM on every call.)
///
/// Soft rows (soft_linear_rows). The linear rows become lo - s <= D lambda <= hi + s with one
/// slack s >= 0 (the largest exceedance, D's units), a QP variable beside z priced at
/// soft_row_cost s + 1/2 s^2: an exact penalty, so where the rows can all be met s = 0 and
/// the answer is the hard-row optimum, and where they cannot the call is still feasible
/// and s is the least largest exceedance (row_violation); one solve either way (issue 14:
/// the tendon limits, which a computed-torque demand can put out of reach).
///
/// Rank. The workspace is sized for the rank of G of the set-up grasp (6 for three or
/// more hard fingers in general position, 5 for a two-finger pinch); a call whose G has
/// another rank returns kRankChanged, and a wrench with a component outside range(G)
/// (e.g. a torque about a pinch axis) returns kUnbalanceable.
///
/// Failure. An infeasible, non-converged, or failing-the-check solve returns
/// feasible = false and a status saying why. Infeasible without internal forces (rank G =
/// m: the balancing forces are unique) is kInfeasible when those forces leave a cone or
/// a bound. A solve that ran out of iterations or time returns its last iterate (exact
/// balance, margin possibly < 0) so that a caller sees how far it got; every other
/// failure returns NaN forces. The caller decides (the controller reads feasible only
/// and keeps its last feasible forces).
///
/// Time. With time_limit_us > 0 the whole call, polishing included, stays within it:
/// OSQP's own limit is set to what is left before each chunk, and no chunk or polish is
/// started when twice the longest unit of work so far would cross the limit (the units:
/// an ADMM chunk, a polish, the OSQP update with its KKT re-factorisation). So the call
/// ends within the limit plus what one unit's own work can exceed it by; a stall of the
/// machine inside a unit that has started (an interrupt, preemption, the hypervisor) is
/// past any check and adds to it. bench_force_distribution.cpp measures p50 / p99 /
/// p99.9 / max against the limit, and tells the two apart (DEXHAND_BENCH_PASSES=2).

#include <chrono>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "dexhand/grasp/friction_cone.hpp"
#include "dexhand/grasp/grasp.hpp"
#include "dexhand/spatial/wrench.hpp"

namespace dexhand {

/// Why a distribution succeeded or not.
enum class ForceStatus {
  kSolved,            ///< feasible: a verified (polished) or converged optimum that passed the exact checks
  kInfeasible,        ///< no forces meet cones, bounds and balance (OSQP's certificate, or the unique balancing forces violate them)
  kMaxIterations,     ///< not converged in max_iter (forces: the last iterate, see ForceDistributionResult)
  kTimeLimit,         ///< not converged within time_limit_us (forces: the last iterate)
  kInaccurate,        ///< OSQP: solved or infeasible only to the relaxed tolerance
  kCheckFailed,       ///< OSQP solved, but the forces fail the exact cone/bound/balance check
  kUnbalanceable,     ///< w_ext has a component G cannot produce (rank G < 6)
  kRankChanged,       ///< rank G differs from the rank the workspace was set up for
  kBadInput,          ///< non-finite numbers, f_min < 0, f_min > f_max, wrong sizes or models
  kSolverError,       ///< OSQP returned an error (update or solve)
};

/// "solved", "infeasible", "max_iterations", "time_limit", "inaccurate",
/// "check_failed", "unbalanceable", "rank_changed", "bad_input", "solver_error".
const char* to_string(ForceStatus s);

struct ForceDistributionSettings {
  int cone_sides = 8;                          ///< L >= 3 sides of each friction pyramid
  /// inscribed: every pyramid force is inside the exact cone. circumscribed is
  /// optimistic: forces outside the exact cone then fail the check (kCheckFailed).
  PyramidKind kind = PyramidKind::kInscribed;
  double cone_margin = 0.0;   ///< N: required distance from each pyramid face (>= 0)
  double eps_abs = 1e-6;      ///< OSQP absolute tolerance (N)
  double eps_rel = 1e-6;      ///< OSQP relative tolerance
  double rho = 2.0;           ///< ADMM step (fixed unless adaptive_rho_interval > 0)
  /// OSQP's adaptive rho, updated every n ADMM iterations (counted, never timed, so the
  /// answer is repeatable); 0 = fixed rho (the loop's default). Must divide
  /// polish_interval when both are > 0 (rho is adapted at the end of each chunk).
  int adaptive_rho_interval = 0;
  double sigma = 1e-6;        ///< ADMM regularisation
  double alpha = 1.6;         ///< ADMM relaxation
  int max_iter = 400;         ///< bound on ADMM iterations per call
  int check_termination = 5;  ///< check convergence every n iterations
  int polish_interval = 5;    ///< try an exact active-set polish every n ADMM iterations; 0 = never
  bool reuse_active_set = true;  ///< try the previous call's active set before ADMM
  int max_active_set_steps = 6;  ///< add/drop steps when a guessed active set fails the KKT check
  /// Bound on the exact active-set solves (polish attempts) per call: the polishing
  /// work is bounded by a count, whatever the clock says.
  int max_polish_solves = 400;
  /// Remember the active sets whose polish failed in a call and replay their verdict on a
  /// revisit (the steps and the degenerate-vertex search revisit sets; so do the ADMM
  /// chunks): the same answer bit for bit, fewer solves. false solves every visit (the
  /// reference of the test that checks the two agree).
  bool remember_failed_polishes = true;
  /// Wall-clock bound on the whole call (us), ADMM and polishing included; 0 = none (lock-
  /// step hosts: iterations and max_polish_solves bound the work). A unit of work (an
  /// ADMM chunk, a polish, the OSQP update) is not started if twice the longest one so
  /// far would cross it.
  double time_limit_us = 500.0;
  /// Slack allowed in the exact cone/bound check, N per N of the largest force component
  /// (at least 1 N): 1e-5 N below 1 N, 5e-3 N at 500 N.
  double check_tolerance = 1e-5;
  double balance_tolerance = 1e-6;  ///< N, N m: allowed |G lambda + w_ext|_inf (x (1 + |w|))
  double rank_tolerance = 1e-9;     ///< relative pivot threshold of the QR of G^T
  /// Number of extra linear rows lo <= D lambda <= hi on the forces (set_linear_rows), 0 =
  /// none. Their count is fixed here, so OSQP's pattern is fixed; their values change per
  /// call (e.g. the tendon limits of the fingers, which are linear in the contact forces).
  int num_linear_rows = 0;
  /// Soft linear rows: lo - s <= D lambda <= hi + s with one slack s >= 0 (D's units, the
  /// largest exceedance over the rows) priced at soft_row_cost s + 1/2 s^2 in the
  /// objective. An exact penalty: while every row can be met and soft_row_cost exceeds the
  /// sum of the rows' multipliers, s = 0 and the answer is the hard-row optimum; when they
  /// cannot all be met, s is the least largest exceedance (while soft_row_cost exceeds the
  /// objective's rate of gain in s there), and the forces the best distribution within it.
  /// One solve is always feasible where the cones and bounds are. false = hard rows.
  bool soft_linear_rows = false;
  /// N of objective per unit of row exceedance (> 0; see soft_linear_rows). Larger is
  /// exact over a wider range of multipliers but slows ADMM (measured on the random
  /// four-finger test: 1e3 leaves 27 of 60 calls unconverged in 400 iterations, 100 none
  /// with the settings of ForceDistributionBank's soft workspaces).
  double soft_row_cost = 100.0;
  /// W diagonal (dim m, > 0); empty = all ones. A soft finger's m_n enters the
  /// objective (and the particular solution) in units of force, as m_n / mu_torsion.
  std::vector<double> weights;
};

struct ForceDistributionResult {
  /// Contact forces lambda (dim m, contact-frame components [f_n, f_t, f_o (, m_n)],
  /// N and N m, applied by the hand to the object). Feasible: the verified optimum.
  /// kMaxIterations / kTimeLimit: the last ADMM iterate, which balances the wrench (to
  /// rounding, by construction) but may leave the cones by -margin: the best balance
  /// found, never to be used as a command without looking at margin. NaN otherwise.
  Eigen::VectorXd forces;
  bool feasible = false;
  ForceStatus status = ForceStatus::kBadInput;
  int osqp_status = 0;            ///< OSQP's status_val (1 solved, -3 infeasible, ...)
  /// min over contacts of the distance to the exact cone wall (N; cone_margin()) of
  /// forces; NaN when forces are NaN.
  double margin = 0.0;
  double balance_residual = 0.0;  ///< |G lambda + w_ext|_inf of the returned forces
  int iterations = 0;             ///< ADMM iterations of this call (0: the previous active set verified)
  bool polished = false;          ///< the forces are the verified exact active-set optimum
  int active_constraints = 0;     ///< rows active at the optimum (if polished)
  /// Exact active-set solves of this call (<= max_polish_solves); a set that already failed
  /// in this call is not solved again but replayed from memory, and counts as one.
  int polish_solves = 0;
  /// Of polish_solves, the failed sets replayed from memory (remember_failed_polishes).
  int polish_replays = 0;
  double solve_time_us = 0.0;     ///< wall time of the whole call (us)
  /// min over the linear rows of the distance of D lambda to its nearer bound, in D's
  /// units (e.g. N of tendon tension); +inf without rows, NaN when forces are NaN.
  double row_slack = 0.0;
  /// The largest exceedance of a linear row's bounds by the returned forces, in D's
  /// units (>= 0; 0 within check_tolerance, or without rows): with soft_linear_rows the
  /// slack the QP paid for; with hard rows 0 whenever feasible. NaN when forces are NaN.
  double row_violation = 0.0;
};

class ForceDistribution {
 public:
  /// \brief Set up for the contacts of \p grasp (their count, models and the structural
  /// rank of G): allocates every buffer and calls osqp_setup.
  /// \throws std::invalid_argument on bad settings; std::runtime_error if OSQP's setup fails.
  explicit ForceDistribution(const Grasp& grasp, ForceDistributionSettings settings = {});
  ~ForceDistribution();
  ForceDistribution(const ForceDistribution&) = delete;
  ForceDistribution& operator=(const ForceDistribution&) = delete;

  /// \brief Distribute: the forces for \p grasp (same contact models as at set-up; the
  /// points, normals and object pose may change every call) balancing \p external_wrench.
  /// \param[in] external_wrench w_ext [f; m] on the object (N, N m; palm axes, object origin)
  /// \param[in] f_min, f_max    normal-force bounds per contact (N); f_max may be +inf
  /// \param[in] desired_internal lambda_d (dim m); an empty vector means zero
  /// \return the result, kept in this object until the next call.
  /// @note Real-time safe: no allocation, no locks, no I/O, bounded time (max_iter,
  /// time_limit_us). Never throws.
  const ForceDistributionResult& solve(const Grasp& grasp, const Wrench& external_wrench,
                                       double f_min, double f_max,
                                       const Eigen::Ref<const Eigen::VectorXd>& desired_internal) noexcept;

  /// solve() with lambda_d = 0 (the gentlest grip that meets the bounds).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  const ForceDistributionResult& solve(const Grasp& grasp, const Wrench& external_wrench,
                                       double f_min, double f_max) noexcept;

  /// \brief The extra linear rows lo <= D lambda <= hi (settings().num_linear_rows of
  /// them) for this and later calls, on the physical contact-frame components lambda (dim
  /// m; a soft finger's m_n in N m). A bound may be +-inf (the row is then free).
  /// \param[in] D  num_linear_rows x m
  /// \param[in] lo, hi  dim num_linear_rows, lo <= hi
  /// \return false (nothing changed) on wrong sizes, non-finite D or lo > hi.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  bool set_linear_rows(const Eigen::Ref<const Eigen::MatrixXd>& D,
                       const Eigen::Ref<const Eigen::VectorXd>& lo,
                       const Eigen::Ref<const Eigen::VectorXd>& hi) noexcept;
  int num_linear_rows() const { return ne_; }
  /// Whether the linear rows are soft (settings().soft_linear_rows with rows).
  bool soft_rows() const { return ns_ > 0; }

  /// Forget the warm start (the next call starts from zero).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void reset_warm_start() noexcept;

  const ForceDistributionResult& result() const { return result_; }
  const ForceDistributionSettings& settings() const { return settings_; }
  int num_forces() const { return m_; }
  /// QP variables: the internal-force coordinates z (m - rank G) and, with soft rows, s.
  int num_variables() const { return nv_; }
  int num_constraints() const { return rows_; }
  /// The rank of G the workspace was set up for.
  int grasp_rank() const { return r_; }

 private:
  bool compatible(const Grasp& grasp) const noexcept;
  void fill_cone_rows(const Grasp& grasp) noexcept;
  void fill_soft_column() noexcept;
  bool decompose(const Grasp& grasp, const Wrench& w) noexcept;
  void finish(ForceStatus status, std::chrono::steady_clock::time_point t0) noexcept;
  void push_to_osqp() noexcept;
  bool select_active_from_osqp() noexcept;
  bool polish() noexcept;
  bool polish_once() noexcept;
  bool factor_schur(int n) noexcept;
  void solve_schur(int n) noexcept;
  void report_iterate(const Grasp& grasp, const Wrench& w) noexcept;
  bool iterate_passes(const Grasp& grasp, const Wrench& w, double f_min, double f_max) noexcept;
  bool polish_with_steps() noexcept;
  bool polish_degenerate() noexcept;
  bool polish_budget_left() noexcept;
  /// The failed-polish memory of this call: true with its slot if the ordered active set
  /// (act_idx_, act_sign_ of n_act_) failed before in this call, else the free slot for it
  /// (-1 if full).
  bool polish_memo_find(std::uint64_t key, int& slot) const noexcept;
  void polish_memo_insert(std::uint64_t key, int slot) noexcept;
  void account_unit(std::chrono::steady_clock::time_point start) noexcept;
  /// min slack of the linear rows at \p lam (physical); clears \p ok if one is violated.
  /// Soft rows: \p ok is not cleared (the rows may be exceeded); \p violation gets the
  /// largest exceedance beyond tol (0 within it).
  double linear_row_slack(const Eigen::VectorXd& lam, double tol, bool& ok, double& violation) const noexcept;

  ForceDistributionSettings settings_;
  std::vector<ContactModel> models_;
  std::vector<int> offset_, row_offset_, pyr_rows_;
  std::vector<double> cos_, sin_;  // face azimuths theta_k (friction_cone.hpp)
  std::vector<double> cone_mu_, cone_mu_t_;  // the mu, mu_torsion the cone rows of C_ were made for
  int nc_ = 0, m_ = 0, r_ = 0, k_ = 0, rows_ = 0;
  int ne_ = 0, erow_ = 0;  // linear rows: count and first row (after the cones)
  // Soft rows: ns_ = 1 slack (variable k_), rows erow_.. upper (D lambda - s <= hi), then
  // erow_ + ne_.. lower (D lambda + s >= lo), then srow_: s >= 0. nv_ = k_ + ns_.
  int ns_ = 0, srow_ = -1, nv_ = 0;
  double s_last_ = 0.0;
  Eigen::MatrixXd D_;       // ne x m, physical units, as given
  Eigen::VectorXd dlo_, dhi_, dnorm_;  // bounds as given; norm of each row of D diag(sigma)
  bool uniform_weights_ = true;

  // Linear algebra workspaces (sized once).
  Eigen::MatrixXd Gt_;                         // G^T, m x 6
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::MatrixXd Q_;                          // m x m; N = Q_.rightCols(k)
  Eigen::RowVectorXd ws_;                      // m, Householder workspace
  Eigen::Matrix<double, 6, 1> pw_, y_;
  // All in internal units (m_n / mu_torsion for soft fingers) except lam_out_.
  Eigen::VectorXd lam_p_, lam_, lam_last_, lam_d_, Wdiag_, tmp_m_, sigma_, lam_out_;
  Eigen::MatrixXd C_;                          // rows x m, block-diagonal cone + normal rows
  Eigen::MatrixXd A_;                          // rows x k = C N (column-major = OSQP's Ax)
  Eigen::MatrixXd WN_;                         // m x k = W N
  Eigen::MatrixXd P_;                          // k x k = N^T W N
  Eigen::VectorXd Pvals_;                      // upper triangle of P_, column-major (OSQP's Px)
  Eigen::VectorXd l_, u_, q_, z0_, y_last_;
  bool has_last_ = false, last_failed_ = false;

  // Polishing workspaces (sized once for every row, so that no size ever changes).
  Eigen::LLT<Eigen::MatrixXd> llt_;            // of P
  Eigen::MatrixXd PiA_;                        // nv x rows: P^-1 A_i^T, column i filled when row i is first used in a call
  std::vector<char> pia_ok_;                   // rows: column i of PiA_ is of this call
  Eigen::MatrixXd S_;                          // rows x rows; its n x n corner: A_S P^-1 A_S^T, then its LDL^T
  Eigen::VectorXd rhs_, ys_, ldl_tmp_, zp_, Piq_, Az_, y_full_;
  std::vector<int> ldl_perm_;                  // the LDL^T's diagonal pivots (transpositions)
  std::vector<int> act_idx_, prev_idx_;
  std::vector<signed char> act_sign_, prev_sign_;
  int n_act_ = 0, n_prev_ = 0;
  bool osqp_error_ = false;
  std::chrono::steady_clock::time_point t0_{};  // start of the current call
  double max_unit_us_ = 0.0;                     // longest unit of work (chunk, polish) so far
  double polish_cost_us_ = 0.0;                  // longest polish of earlier calls (decaying)
  bool out_of_time_ = false;
  int worst_dual_ = -1, worst_primal_ = -1;
  signed char worst_primal_sign_ = 0;
  // Failed polishes of the current call, by ordered active set. Within one call A, P, q, l
  // and u are fixed, so a set that failed fails again with the same worst rows: the
  // active-set steps and the degenerate-vertex search revisit sets (the search's last
  // polish repeats one just made; each ADMM chunk's set is often the last chunk's), and a
  // revisit replays the verdict instead of solving again (bit-identical, issue 15).
  // Open addressing on memo_key_ (a slot is of this call when memo_call_ equals call_id_);
  // entry e's set is memo_set_[e * rows_ .. + memo_n_[e]] (row * 2 + upper).
  std::vector<std::uint64_t> memo_key_;
  std::vector<std::uint32_t> memo_call_;
  std::vector<int> memo_entry_, memo_set_, memo_n_, memo_worst_dual_, memo_worst_primal_;
  std::vector<signed char> memo_worst_sign_;
  int memo_entries_ = 0;
  std::uint32_t call_id_ = 0;

  // OSQP set-up data (kept alive for the workspace's lifetime).
  std::vector<double> Px0_, Ax0_;
  std::vector<long long> Pi_, Pp_, Ai_, Ap_;
  void* work_ = nullptr;  // OSQPWorkspace* (an anonymous struct in osqp.h: not forward-declarable)

  ForceDistributionResult result_;
};

}  // namespace dexhand
