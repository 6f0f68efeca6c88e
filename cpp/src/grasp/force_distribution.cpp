#include "dexhand/grasp/force_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <osqp.h>

namespace dexhand {

static_assert(std::is_same<c_int, long long>::value, "OSQP built with DLONG: c_int is long long");
static_assert(std::is_same<c_float, double>::value, "OSQP built with double precision");

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
constexpr double kPolishTolerance = 1e-9;
// A unit of work (ADMM chunk, polish) is started only if twice the longest one so far
// still fits in the time limit: units vary (a polish of a degenerate vertex costs more).
constexpr double kUnitGuard = 2.0;
// Soft rows: the slack's quadratic weight (N^2 per unit^2 of D), beside its linear cost.
// It keeps P positive definite (the exact polish factorises it); the linear cost makes the
// penalty exact.
constexpr double kSoftQuadratic = 1.0;
// The failed-polish memory of a call: slots (a power of two) and entries (at most half the
// slots, so a probe always ends at a free slot). Past kMemoEntries failed sets a call stops
// remembering (and solves revisits again).
constexpr int kMemoSlots = 512;
constexpr int kMemoEntries = 256;

OSQPWorkspace* ws(void* p) { return static_cast<OSQPWorkspace*>(p); }

double clamp_inf(double v) {
  if (v >= OSQP_INFTY) return OSQP_INFTY;
  if (v <= -OSQP_INFTY) return -OSQP_INFTY;
  return v;
}

}  // namespace

const char* to_string(ForceStatus s) {
  switch (s) {
    case ForceStatus::kSolved: return "solved";
    case ForceStatus::kInfeasible: return "infeasible";
    case ForceStatus::kMaxIterations: return "max_iterations";
    case ForceStatus::kTimeLimit: return "time_limit";
    case ForceStatus::kInaccurate: return "inaccurate";
    case ForceStatus::kCheckFailed: return "check_failed";
    case ForceStatus::kUnbalanceable: return "unbalanceable";
    case ForceStatus::kRankChanged: return "rank_changed";
    case ForceStatus::kBadInput: return "bad_input";
    case ForceStatus::kSolverError: return "solver_error";
  }
  return "?";
}

ForceDistribution::ForceDistribution(const Grasp& grasp, ForceDistributionSettings settings)
    : settings_(std::move(settings)) {
  const ForceDistributionSettings& s = settings_;
  auto bad = [](const std::string& what) { throw std::invalid_argument("ForceDistribution: " + what); };
  if (s.cone_sides < 3) bad("cone_sides must be >= 3, got " + std::to_string(s.cone_sides));
  if (!(s.cone_margin >= 0.0) || !std::isfinite(s.cone_margin)) bad("cone_margin must be finite and >= 0");
  if (!(s.eps_abs >= 0.0) || !(s.eps_rel >= 0.0)) bad("eps_abs and eps_rel must be >= 0");
  if (!(s.rho > 0.0) || !(s.sigma > 0.0)) bad("rho and sigma must be > 0");
  if (!(s.alpha > 0.0 && s.alpha < 2.0)) bad("alpha must be in (0, 2)");
  if (s.max_iter < 1) bad("max_iter must be >= 1");
  if (s.check_termination < 1) bad("check_termination must be >= 1");
  if (!(s.time_limit_us >= 0.0)) bad("time_limit_us must be >= 0");
  if (s.adaptive_rho_interval < 0) bad("adaptive_rho_interval must be >= 0");
  if (s.adaptive_rho_interval > 0 && s.polish_interval > 0 && s.polish_interval % s.adaptive_rho_interval != 0) {
    bad("adaptive_rho_interval (" + std::to_string(s.adaptive_rho_interval) + ") must divide polish_interval (" +
        std::to_string(s.polish_interval) + ")");
  }
  if (s.max_polish_solves < 0) bad("max_polish_solves must be >= 0");
  if (!(s.check_tolerance >= 0.0) || !(s.balance_tolerance >= 0.0)) bad("tolerances must be >= 0");
  if (s.num_linear_rows < 0) bad("num_linear_rows must be >= 0, got " + std::to_string(s.num_linear_rows));
  if (!(s.soft_row_cost > 0.0) || !std::isfinite(s.soft_row_cost)) bad("soft_row_cost must be finite and > 0");

  nc_ = grasp.num_contacts();
  m_ = grasp.num_forces();
  cone_mu_.assign(static_cast<size_t>(grasp.num_contacts()), kNaN);  // NaN: never filled
  cone_mu_t_.assign(static_cast<size_t>(grasp.num_contacts()), kNaN);
  for (int i = 0; i < nc_; ++i) {
    models_.push_back(grasp.contact(i).model());
    offset_.push_back(grasp.offset(i));
    pyr_rows_.push_back(num_pyramid_rows(grasp.contact(i).model(), s.cone_sides));
    row_offset_.push_back(rows_);
    rows_ += pyr_rows_.back() + 1;  // pyramid faces (+ torsion) and the normal-force row
  }
  erow_ = rows_;
  ne_ = s.num_linear_rows;
  ns_ = s.soft_linear_rows && ne_ > 0 ? 1 : 0;
  rows_ += ns_ ? 2 * ne_ + 1 : ne_;
  if (ns_) srow_ = erow_ + 2 * ne_;
  D_.setZero(ne_, m_);
  dlo_ = Eigen::VectorXd::Constant(ne_, -std::numeric_limits<double>::infinity());
  dhi_ = Eigen::VectorXd::Constant(ne_, std::numeric_limits<double>::infinity());
  dnorm_.setOnes(ne_);
  Wdiag_ = Eigen::VectorXd::Ones(m_);
  if (!s.weights.empty()) {
    if (static_cast<int>(s.weights.size()) != m_) {
      bad("weights has " + std::to_string(s.weights.size()) + " entries for " + std::to_string(m_) + " forces");
    }
    for (int j = 0; j < m_; ++j) {
      const double w = s.weights[static_cast<size_t>(j)];
      if (!(w > 0.0) || !std::isfinite(w)) bad("weights must be finite and > 0");
      Wdiag_[j] = w;
      if (w != 1.0) uniform_weights_ = false;
    }
  }

  for (int k = 0; k < s.cone_sides; ++k) {
    const double th = 2.0 * kPi * (static_cast<double>(k) + 0.5) / static_cast<double>(s.cone_sides);
    cos_.push_back(std::cos(th));
    sin_.push_back(std::sin(th));
  }
  // Internal units: a soft finger's m_n is carried as m_n / mu_torsion (N), so that its
  // torsion limit |m_n| <= mu_torsion f_n is as well conditioned as the friction cone.
  sigma_.setOnes(m_);
  for (int i = 0; i < nc_; ++i) {
    const Contact& c = grasp.contact(i);
    if (c.model() == ContactModel::kSoftFinger && c.mu_torsion() > 0.0) sigma_[grasp.offset(i) + 3] = c.mu_torsion();
  }
  lam_out_.setZero(m_);
  Gt_.setZero(m_, 6);
  qr_ = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(m_, 6);
  qr_.setThreshold(s.rank_tolerance);
  lam_p_.setZero(m_);
  lam_.setZero(m_);
  lam_last_.setZero(m_);
  lam_d_.setZero(m_);
  tmp_m_.setZero(m_);
  C_.setZero(rows_, m_);
  l_.setZero(rows_);
  u_.setZero(rows_);
  y_last_.setZero(rows_);
  result_.forces = Eigen::VectorXd::Constant(m_, kNaN);

  // Structural rank and null-space dimension from the set-up grasp.
  Gt_ = grasp.grasp_matrix().transpose();
  Gt_.array().colwise() *= sigma_.array();
  qr_.compute(Gt_);
  r_ = static_cast<int>(qr_.rank());
  k_ = m_ - r_;
  Q_.setZero(m_, m_);
  ws_.setZero(m_);
  nv_ = k_ + ns_;
  A_.setZero(rows_, nv_);
  WN_.setZero(m_, k_);
  P_.setZero(nv_, nv_);
  Pvals_.setZero(nv_ * (nv_ + 1) / 2);
  q_.setZero(nv_);
  z0_.setZero(nv_);
  // Factorise once (identity) rather than move-assign a sized but never-computed LLT:
  // that copies an uninitialised ComputationInfo (UBSan, issue 12 item 9).
  llt_.compute(Eigen::MatrixXd::Identity(nv_, nv_));
  PiA_.setZero(nv_, rows_);
  pia_ok_.assign(static_cast<size_t>(rows_), 0);
  S_.setZero(rows_, rows_);
  rhs_.setZero(rows_);
  ys_.setZero(rows_);
  ldl_tmp_.setZero(rows_);
  ldl_perm_.assign(static_cast<size_t>(rows_), 0);
  zp_.setZero(nv_);
  Piq_.setZero(nv_);
  Az_.setZero(rows_);
  y_full_.setZero(rows_);
  act_idx_.assign(static_cast<size_t>(rows_), 0);
  prev_idx_.assign(static_cast<size_t>(rows_), 0);
  act_sign_.assign(static_cast<size_t>(rows_), 0);
  prev_sign_.assign(static_cast<size_t>(rows_), 0);
  memo_key_.assign(kMemoSlots, 0);
  memo_call_.assign(kMemoSlots, 0);
  memo_entry_.assign(kMemoSlots, 0);
  memo_set_.assign(static_cast<size_t>(kMemoEntries) * static_cast<size_t>(rows_), 0);
  memo_n_.assign(kMemoEntries, 0);
  memo_worst_dual_.assign(kMemoEntries, -1);
  memo_worst_primal_.assign(kMemoEntries, -1);
  memo_worst_sign_.assign(kMemoEntries, 0);
  if (k_ == 0) return;  // lambda is unique: no QP, only the checks

  // Fill the set-up values (a zero wrench) so that OSQP's data are consistent.
  decompose(grasp, Wrench::Zero());
  fill_cone_rows(grasp);
  const auto N = Q_.rightCols(k_);
  A_.leftCols(k_) = C_ * N;
  fill_soft_column();
  P_.topLeftCorner(k_, k_) = N.transpose() * Wdiag_.asDiagonal() * N;
  if (ns_) P_(k_, k_) = kSoftQuadratic;
  for (int i = 0; i < rows_; ++i) {
    l_[i] = -OSQP_INFTY;
    u_[i] = OSQP_INFTY;
  }

  // Dense patterns: P upper triangle (column-major), A full (column-major).
  Pp_.push_back(0);
  for (int c = 0; c < nv_; ++c) {
    for (int r = 0; r <= c; ++r) {
      Pi_.push_back(r);
      Px0_.push_back(P_(r, c));
    }
    Pp_.push_back(static_cast<long long>(Pi_.size()));
  }
  Ap_.push_back(0);
  for (int c = 0; c < nv_; ++c) {
    for (int r = 0; r < rows_; ++r) {
      Ai_.push_back(r);
      Ax0_.push_back(A_(r, c));
    }
    Ap_.push_back(static_cast<long long>(Ai_.size()));
  }
  csc Pm{}, Am{};
  Pm.m = Pm.n = nv_;
  Pm.nzmax = static_cast<c_int>(Px0_.size());
  Pm.nz = -1;
  Pm.x = Px0_.data();
  Pm.i = Pi_.data();
  Pm.p = Pp_.data();
  Am.m = rows_;
  Am.n = nv_;
  Am.nzmax = static_cast<c_int>(Ax0_.size());
  Am.nz = -1;
  Am.x = Ax0_.data();
  Am.i = Ai_.data();
  Am.p = Ap_.data();
  OSQPData data{};
  data.n = nv_;
  data.m = rows_;
  data.P = &Pm;
  data.A = &Am;
  data.q = q_.data();
  data.l = l_.data();
  data.u = u_.data();
  OSQPSettings os{};
  osqp_set_default_settings(&os);
  os.rho = s.rho;
  os.sigma = s.sigma;
  os.alpha = s.alpha;
  os.scaling = 0;
  // Repeatable: rho is fixed, or adapted on an iteration count. (With
  // adaptive_rho_interval = 0 OSQP would pick the update from measured time.)
  os.adaptive_rho = s.adaptive_rho_interval > 0 ? 1 : 0;
  os.adaptive_rho_interval = s.adaptive_rho_interval;
  os.max_iter = s.max_iter;
  os.eps_abs = s.eps_abs;
  os.eps_rel = s.eps_rel;
  os.eps_prim_inf = 1e-6;
  os.eps_dual_inf = 1e-6;
  os.check_termination = s.check_termination;
  os.warm_start = 1;
  os.polish = 0;  // polishing allocates
  os.verbose = 0;
  os.time_limit = 0.0;  // set before each chunk to what is left of time_limit_us
  OSQPWorkspace* work = nullptr;
  const c_int err = osqp_setup(&work, &data, &os);
  work_ = work;
  if (err != 0 || work == nullptr) {
    if (work) osqp_cleanup(work);
    work_ = nullptr;
    throw std::runtime_error("ForceDistribution: osqp_setup failed with error " + std::to_string(err));
  }
}

ForceDistribution::~ForceDistribution() {
  if (work_) osqp_cleanup(ws(work_));
}

bool ForceDistribution::compatible(const Grasp& grasp) const noexcept {
  if (grasp.num_contacts() != nc_ || grasp.num_forces() != m_) return false;
  for (int i = 0; i < nc_; ++i) {
    if (grasp.contact(i).model() != models_[static_cast<size_t>(i)]) return false;
  }
  return true;
}

void ForceDistribution::fill_cone_rows(const Grasp& grasp) noexcept {
  // C: per contact, its unit-norm pyramid rows (A_i lambda_i <= 0, friction_cone.hpp)
  // then e_n (the normal-force row). Only the mu's enter: a contact whose mu and
  // mu_torsion are those of the last fill keeps its rows.
  const int L = settings_.cone_sides;
  const double Ld = static_cast<double>(L);
  for (int i = 0; i < nc_; ++i) {
    const Contact& c = grasp.contact(i);
    const size_t ui = static_cast<size_t>(i);
    if (c.mu() == cone_mu_[ui] && c.mu_torsion() == cone_mu_t_[ui]) continue;
    cone_mu_[ui] = c.mu();
    cone_mu_t_[ui] = c.mu_torsion();
    const int ro = row_offset_[static_cast<size_t>(i)];
    const int o = offset_[static_cast<size_t>(i)];
    if (c.model() != ContactModel::kFrictionless) {
      const double slope = settings_.kind == PyramidKind::kInscribed ? c.mu() * std::cos(kPi / Ld) : c.mu();
      const double inv = 1.0 / std::sqrt(1.0 + slope * slope);
      for (int k = 0; k < L; ++k) {
        C_(ro + k, o) = -slope * inv;
        C_(ro + k, o + 1) = cos_[static_cast<size_t>(k)] * inv;
        C_(ro + k, o + 2) = sin_[static_cast<size_t>(k)] * inv;
      }
      if (c.model() == ContactModel::kSoftFinger) {
        // |sigma m~_n| <= mu_t f_n on the scaled component (unit-norm rows).
        const double mt = c.mu_torsion();
        const double sg = sigma_[o + 3];
        const double it = 1.0 / std::sqrt(sg * sg + mt * mt);
        C_(ro + L, o) = -mt * it;
        C_(ro + L, o + 3) = sg * it;
        C_(ro + L + 1, o) = -mt * it;
        C_(ro + L + 1, o + 3) = -sg * it;
      }
    }
    C_(ro + pyr_rows_[static_cast<size_t>(i)], o) = 1.0;
  }
  // The linear rows in internal units (D diag(sigma)), scaled to unit norm like the cones.
  for (int e = 0; e < ne_; ++e) {
    auto row = C_.row(erow_ + e);
    row = D_.row(e).cwiseProduct(sigma_.transpose());
    const double n = row.norm();
    dnorm_[e] = n > 0.0 ? n : 1.0;
    row /= dnorm_[e];
    if (ns_) C_.row(erow_ + ne_ + e) = row;  // the lower side of a soft row: the same row
  }
}

void ForceDistribution::fill_soft_column() noexcept {
  // Column k_ of A (the slack s): -s on the upper side, +s on the lower side (rows scaled
  // by 1/dnorm like D), and s >= 0.
  if (!ns_) return;
  for (int e = 0; e < ne_; ++e) {
    A_(erow_ + e, k_) = -1.0 / dnorm_[e];
    A_(erow_ + ne_ + e, k_) = 1.0 / dnorm_[e];
  }
  // s >= 0 as soft_row_cost s >= 0: its multiplier is then of order one (soft_row_cost less
  // what the rows take of it, over soft_row_cost), like the other rows', which ADMM with
  // one rho needs to converge.
  A_(srow_, k_) = settings_.soft_row_cost;
}

bool ForceDistribution::set_linear_rows(const Eigen::Ref<const Eigen::MatrixXd>& D,
                                        const Eigen::Ref<const Eigen::VectorXd>& lo,
                                        const Eigen::Ref<const Eigen::VectorXd>& hi) noexcept {
  if (D.rows() != ne_ || D.cols() != m_ || lo.size() != ne_ || hi.size() != ne_ || !D.allFinite()) return false;
  for (int e = 0; e < ne_; ++e) {
    if (std::isnan(lo[e]) || std::isnan(hi[e]) || lo[e] > hi[e]) return false;
  }
  D_ = D;
  dlo_ = lo;
  dhi_ = hi;
  return true;
}

double ForceDistribution::linear_row_slack(const Eigen::VectorXd& lam, double tol, bool& ok,
                                           double& violation) const noexcept {
  // In D's units; a row is violated when it leaves its bounds by more than tol per unit
  // norm (the same slack as the cones: the rows are unit-norm in the QP).
  double slack = std::numeric_limits<double>::infinity();
  violation = 0.0;
  for (int e = 0; e < ne_; ++e) {
    const double v = D_.row(e).dot(lam);
    const double se = std::min(dhi_[e] - v, v - dlo_[e]);
    slack = std::min(slack, se);
    if (-se > tol * dnorm_[e]) {
      violation = std::max(violation, -se);
      if (!ns_) ok = false;
    }
  }
  return slack;
}

bool ForceDistribution::decompose(const Grasp& grasp, const Wrench& w) noexcept {
  // Seed 003 eq. 4 with a column-pivoted QR: G^T Pi = Q R, so G = Pi R^T Q^T.
  // lambda_p = Q_1 y with R_11^T y = -(Pi^T w)_1 solves the r independent rows of
  // G lambda = -w; N(G) = Q_2 (orthonormal).
  Gt_.noalias() = grasp.grasp_matrix().transpose();
  Gt_.array().colwise() *= sigma_.array();  // G diag(sigma): scaled components
  qr_.compute(Gt_);
  if (static_cast<int>(qr_.rank()) != r_) return false;
  qr_.householderQ().evalTo(Q_, ws_);
  const auto& perm = qr_.colsPermutation().indices();
  for (int j = 0; j < 6; ++j) pw_[j] = w[perm[j]];
  y_.setZero();
  y_.head(r_) = -pw_.head(r_);
  qr_.matrixQR().topLeftCorner(r_, r_).triangularView<Eigen::Upper>().transpose().solveInPlace(y_.head(r_));
  lam_p_.noalias() = Q_.leftCols(r_).lazyProduct(y_.head(r_));
  return true;
}

const ForceDistributionResult& ForceDistribution::solve(const Grasp& grasp, const Wrench& w,
                                                        double f_min, double f_max) noexcept {
  return solve(grasp, w, f_min, f_max, Eigen::VectorXd());
}

void ForceDistribution::finish(ForceStatus status, std::chrono::steady_clock::time_point t0) noexcept {
  result_.status = status;
  result_.feasible = status == ForceStatus::kSolved;
  const bool iterate_kept = status == ForceStatus::kMaxIterations || status == ForceStatus::kTimeLimit;
  if (!result_.feasible) last_failed_ = true;
  if (!result_.feasible && !iterate_kept) {
    result_.forces.setConstant(kNaN);
    result_.margin = kNaN;
    result_.row_slack = kNaN;
    result_.row_violation = kNaN;
    last_failed_ = true;
  }
  result_.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

const ForceDistributionResult& ForceDistribution::solve(
    const Grasp& grasp, const Wrench& w, double f_min, double f_max,
    const Eigen::Ref<const Eigen::VectorXd>& desired) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  t0_ = t0;
  max_unit_us_ = 0.0;
  // The longest polish of earlier calls, forgotten slowly (e-fold in 1000 calls) and
  // capped so that one preempted polish cannot switch polishing off.
  polish_cost_us_ = std::min(0.999 * polish_cost_us_, 0.25 * settings_.time_limit_us);
  out_of_time_ = false;
  // A new call: the failed-polish memory of the last one is void (its slots are of another call).
  if (++call_id_ == 0) {
    std::fill(memo_call_.begin(), memo_call_.end(), 0u);
    call_id_ = 1;
  }
  memo_entries_ = 0;
  result_.polish_solves = 0;
  result_.polish_replays = 0;
  result_.osqp_status = 0;
  result_.iterations = 0;
  result_.polished = false;
  result_.active_constraints = 0;
  result_.balance_residual = kNaN;
  if (!compatible(grasp) || !w.allFinite() || !std::isfinite(f_min) || f_min < 0.0 ||
      std::isnan(f_max) || f_max < f_min || (desired.size() != 0 && desired.size() != m_) ||
      !desired.allFinite() || !grasp.grasp_matrix().allFinite()) {
    finish(ForceStatus::kBadInput, t0);
    return result_;
  }
  if (desired.size() == 0) {
    lam_d_.setZero();
  } else {
    lam_d_ = desired.cwiseQuotient(sigma_);
  }
  if (!decompose(grasp, w)) {
    finish(ForceStatus::kRankChanged, t0);
    return result_;
  }
  const Eigen::MatrixXd& G = grasp.grasp_matrix();
  const double wscale = 1.0 + w.cwiseAbs().maxCoeff();
  // Balance of the particular solution: nonzero only if w has a part outside range(G).
  Eigen::Matrix<double, 6, 1> res6;
  tmp_m_ = sigma_.cwiseProduct(lam_p_);
  res6.noalias() = G.lazyProduct(tmp_m_);
  res6 += w;
  if (res6.cwiseAbs().maxCoeff() > settings_.balance_tolerance * wscale) {
    result_.balance_residual = res6.cwiseAbs().maxCoeff();
    finish(ForceStatus::kUnbalanceable, t0);
    return result_;
  }
  fill_cone_rows(grasp);

  double s_val = 0.0;  // the slack of the soft rows at the answer
  if (k_ == 0) {
    lam_ = lam_p_;
  } else {
    const auto N = Q_.rightCols(k_);
    // A = C N, block by block (C is block-diagonal).
    for (int i = 0; i < nc_; ++i) {
      const int ro = row_offset_[static_cast<size_t>(i)];
      const int o = offset_[static_cast<size_t>(i)];
      const int nr = pyr_rows_[static_cast<size_t>(i)] + 1;
      const int sz = num_components(models_[static_cast<size_t>(i)]);
      A_.block(ro, 0, nr, k_).noalias() = C_.block(ro, o, nr, sz).lazyProduct(N.middleRows(o, sz));
    }
    if (ne_ > 0) A_.block(erow_, 0, ne_, k_).noalias() = C_.middleRows(erow_, ne_).lazyProduct(N);
    if (ns_) {
      A_.block(erow_ + ne_, 0, ne_, k_) = A_.block(erow_, 0, ne_, k_);
      fill_soft_column();
    }
    // Bounds: C (lambda_p + N z) <= -margin on the faces, f_min <= f_n <= f_max.
    for (int i = 0; i < nc_; ++i) {
      const int ro = row_offset_[static_cast<size_t>(i)];
      const int o = offset_[static_cast<size_t>(i)];
      const int np = pyr_rows_[static_cast<size_t>(i)];
      const int sz = num_components(models_[static_cast<size_t>(i)]);
      for (int k = 0; k < np; ++k) {
        const double cp = C_.row(ro + k).segment(o, sz).dot(lam_p_.segment(o, sz));
        l_[ro + k] = -OSQP_INFTY;
        // A row without f_n is a zero-width bound (mu = 0 or mu_torsion = 0): no force is a
        // margin inside it, so the margin applies to the rows with width only (issue 11).
        u_[ro + k] = -cp - (C_(ro + k, o) != 0.0 ? settings_.cone_margin : 0.0);
      }
      l_[ro + np] = f_min - lam_p_[o];
      u_[ro + np] = clamp_inf(f_max - lam_p_[o]);
    }
    for (int e = 0; e < ne_; ++e) {
      const double cp = C_.row(erow_ + e).dot(lam_p_);
      if (ns_) {
        // Soft: D lambda - s <= hi and D lambda + s >= lo, each one-sided.
        l_[erow_ + e] = -OSQP_INFTY;
        u_[erow_ + e] = clamp_inf(dhi_[e] / dnorm_[e] - cp);
        l_[erow_ + ne_ + e] = clamp_inf(dlo_[e] / dnorm_[e] - cp);
        u_[erow_ + ne_ + e] = OSQP_INFTY;
      } else {
        l_[erow_ + e] = clamp_inf(dlo_[e] / dnorm_[e] - cp);
        u_[erow_ + e] = clamp_inf(dhi_[e] / dnorm_[e] - cp);
      }
    }
    if (ns_) {
      l_[srow_] = 0.0;
      u_[srow_] = OSQP_INFTY;
    }
    // Cost: 1/2 z^T (N^T W N) z - (N^T W lambda_d)^T z (+ soft_row_cost s + 1/2 s^2).
    tmp_m_ = Wdiag_.cwiseProduct(lam_d_);
    q_.head(k_).noalias() = -(N.transpose().lazyProduct(tmp_m_));
    if (ns_) q_[k_] = settings_.soft_row_cost;
    if (!uniform_weights_) {
      WN_.noalias() = Wdiag_.asDiagonal() * N;
      P_.topLeftCorner(k_, k_).noalias() = N.transpose().lazyProduct(WN_);
    }
    llt_.compute(P_);
    Piq_ = q_;
    llt_.solveInPlace(Piq_);
    std::fill(pia_ok_.begin(), pia_ok_.end(), 0);  // A and P are this call's
    // Warm start point: the last good forces in the new null space.
    if (has_last_) {
      tmp_m_ = lam_last_ - lam_p_;
      z0_.head(k_).noalias() = N.transpose().lazyProduct(tmp_m_);
      if (ns_) z0_[k_] = s_last_;
    } else {
      z0_.setZero();
    }

    bool done = false;
    if (settings_.reuse_active_set && has_last_ && !last_failed_) {
      n_act_ = n_prev_;
      for (int a = 0; a < n_act_; ++a) {
        act_idx_[static_cast<size_t>(a)] = prev_idx_[static_cast<size_t>(a)];
        act_sign_[static_cast<size_t>(a)] = prev_sign_[static_cast<size_t>(a)];
      }
      done = polish_with_steps();
    }
    c_int st = OSQP_SOLVED;
    bool ran = false;  // OSQP ran at least one chunk in this call
    if (!done) {
      // The update is a unit of its own: osqp_update_A re-factorises the KKT matrix
      // (median 5.6 us, max 30 us in the random bench), so it is guarded and counted like a chunk.
      if (settings_.time_limit_us > 0.0 && !out_of_time_ &&
          settings_.time_limit_us - std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() <=
              kUnitGuard * max_unit_us_) {
        out_of_time_ = true;
      }
      if (!out_of_time_) {
        const auto tu = std::chrono::steady_clock::now();
        push_to_osqp();
        account_unit(tu);
        if (osqp_error_) {
          finish(ForceStatus::kSolverError, t0);
          return result_;
        }
      }
      const int budget = settings_.max_iter;
      const int chunk = settings_.polish_interval > 0 ? settings_.polish_interval : budget;
      int iters = 0;
      double eps_scale = 1.0;
      while (true) {
        if (settings_.time_limit_us > 0.0) {
          // Start a chunk only if the longest unit so far still fits; OSQP's own limit is
          // what is left (it checks after every iteration).
          const double left = settings_.time_limit_us -
                              std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
          if (out_of_time_ || left <= kUnitGuard * max_unit_us_) {
            st = OSQP_TIME_LIMIT_REACHED;
            out_of_time_ = true;
            break;
          }
          osqp_update_time_limit(ws(work_), left * 1e-6);
        }
        const auto tc = std::chrono::steady_clock::now();
        osqp_update_max_iter(ws(work_), std::min(chunk, budget - iters));
        osqp_solve(ws(work_));
        account_unit(tc);
        ran = true;
        iters += static_cast<int>(ws(work_)->info->iter);
        st = ws(work_)->info->status_val;
        const bool unfinished = st == OSQP_MAX_ITER_REACHED || st == OSQP_SOLVED_INACCURATE ||
                                st == OSQP_PRIMAL_INFEASIBLE_INACCURATE || st == OSQP_TIME_LIMIT_REACHED;
        if (settings_.polish_interval > 0 && (st == OSQP_SOLVED || unfinished) &&
            select_active_from_osqp() && polish_with_steps()) {
          done = true;
          break;
        }
        if (st == OSQP_TIME_LIMIT_REACHED) break;
        if (st == OSQP_SOLVED && iters < budget && eps_scale > 1e-6 && !iterate_passes(grasp, w, f_min, f_max)) {
          // Converged to eps, but the forces fail the exact check (large forces: eps_rel
          // of 500 N exceeds check_tolerance). Tighten and go on from this iterate.
          eps_scale *= 1e-2;
          osqp_update_eps_abs(ws(work_), settings_.eps_abs * eps_scale);
          osqp_update_eps_rel(ws(work_), settings_.eps_rel * eps_scale);
          continue;
        }
        if (!unfinished || iters >= budget) break;
      }
      if (eps_scale != 1.0) {
        osqp_update_eps_abs(ws(work_), settings_.eps_abs);
        osqp_update_eps_rel(ws(work_), settings_.eps_rel);
      }
      result_.iterations = iters;
      if (!done && out_of_time_ && st != OSQP_SOLVED && st != OSQP_PRIMAL_INFEASIBLE) st = OSQP_TIME_LIMIT_REACHED;
      if (!done && !ran) st = OSQP_TIME_LIMIT_REACHED;
    }
    result_.osqp_status = static_cast<int>(st);
    if (done) {
      lam_ = lam_p_;
      lam_.noalias() += N.lazyProduct(zp_.head(k_));
      if (ns_) s_val = zp_[k_];
      result_.polished = true;
      result_.active_constraints = n_act_;
    } else {
      ForceStatus status = ForceStatus::kSolved;
      switch (st) {
        case OSQP_SOLVED: break;
        case OSQP_PRIMAL_INFEASIBLE: status = ForceStatus::kInfeasible; break;
        case OSQP_MAX_ITER_REACHED: status = ForceStatus::kMaxIterations; break;
        case OSQP_TIME_LIMIT_REACHED: status = ForceStatus::kTimeLimit; break;
        case OSQP_SOLVED_INACCURATE:
        case OSQP_PRIMAL_INFEASIBLE_INACCURATE: status = ForceStatus::kInaccurate; break;
        default: status = ForceStatus::kSolverError; break;
      }
      if (status == ForceStatus::kMaxIterations || status == ForceStatus::kTimeLimit) {
        // Not converged: the last iterate balances the wrench by construction; return it
        // with its margin (possibly < 0) so the caller sees how far it got.
        lam_ = lam_p_;
        if (ran) lam_.noalias() += N.lazyProduct(Eigen::Map<const Eigen::VectorXd>(ws(work_)->solution->x, k_));
        else lam_.noalias() += N.lazyProduct(z0_.head(k_));
        report_iterate(grasp, w);
        finish(status, t0);
        return result_;
      }
      if (status != ForceStatus::kSolved) {
        finish(status, t0);
        return result_;
      }
      lam_ = lam_p_;
      lam_.noalias() += N.lazyProduct(Eigen::Map<const Eigen::VectorXd>(ws(work_)->solution->x, k_));
      if (ns_) s_val = ws(work_)->solution->x[k_];
      y_full_ = Eigen::Map<const Eigen::VectorXd>(ws(work_)->solution->y, rows_);
      n_act_ = 0;  // nothing verified to reuse
    }
  }

  // Back to physical units, then the exact check: balance, bounds, exact cones.
  lam_out_ = sigma_.cwiseProduct(lam_);
  res6.noalias() = G.lazyProduct(lam_out_);
  res6 += w;
  result_.balance_residual = res6.cwiseAbs().maxCoeff();
  // Slack relative to the largest force (at least 1 N): rounding in N(G) grows with it.
  const double tol = settings_.check_tolerance * std::max(1.0, lam_out_.cwiseAbs().maxCoeff());
  bool ok = result_.balance_residual <= settings_.balance_tolerance * wscale;
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nc_; ++i) {
    const Contact& c = grasp.contact(i);
    const auto li = lam_out_.segment(offset_[static_cast<size_t>(i)], c.size());
    margin = std::min(margin, cone_margin(c, li));
    if (zero_width_deviation(c, li) > tol || li[0] < f_min - tol || li[0] > f_max + tol) ok = false;
  }
  if (margin < -tol || !lam_out_.allFinite()) ok = false;
  result_.row_slack = linear_row_slack(lam_out_, tol, ok, result_.row_violation);
  if (!ok) {
    // Without internal forces (k = 0) the balancing forces are unique: if they leave a
    // cone or a bound, no forces can do better, and that is infeasibility, not a check
    // that failed.
    const bool balanced = result_.balance_residual <= settings_.balance_tolerance * wscale && lam_out_.allFinite();
    finish(k_ == 0 && balanced ? ForceStatus::kInfeasible : ForceStatus::kCheckFailed, t0);
    return result_;
  }
  result_.forces = lam_out_;
  result_.margin = margin;
  lam_last_ = lam_;
  s_last_ = std::max(0.0, s_val);
  has_last_ = true;
  last_failed_ = false;
  if (k_ > 0) {
    y_last_ = y_full_;
    n_prev_ = n_act_;
    for (int a = 0; a < n_act_; ++a) {
      prev_idx_[static_cast<size_t>(a)] = act_idx_[static_cast<size_t>(a)];
      prev_sign_[static_cast<size_t>(a)] = act_sign_[static_cast<size_t>(a)];
    }
  }
  finish(ForceStatus::kSolved, t0);
  return result_;
}

void ForceDistribution::push_to_osqp() noexcept {
  c_int err = 0;
  if (uniform_weights_) {
    err = osqp_update_A(ws(work_), A_.data(), OSQP_NULL, static_cast<c_int>(A_.size()));
  } else {
    int idx = 0;
    for (int c = 0; c < nv_; ++c)
      for (int r = 0; r <= c; ++r) Pvals_[idx++] = P_(r, c);
    err = osqp_update_P_A(ws(work_), Pvals_.data(), OSQP_NULL, static_cast<c_int>(Pvals_.size()),
                          A_.data(), OSQP_NULL, static_cast<c_int>(A_.size()));
  }
  err |= osqp_update_lin_cost(ws(work_), q_.data());
  err |= osqp_update_bounds(ws(work_), l_.data(), u_.data());
  // Warm start: x from the last good forces (z0_), y from their duals (rows are the
  // same physical cone faces whatever the null-space basis).
  err |= osqp_warm_start_x(ws(work_), z0_.data());
  err |= osqp_warm_start_y(ws(work_), y_last_.data());
  osqp_error_ = err != 0;
}

bool ForceDistribution::select_active_from_osqp() noexcept {
  // OSQP's polishing rule: lower-active if z - l < -y, upper-active if u - z < y.
  const c_float* z = ws(work_)->z;
  const c_float* y = ws(work_)->y;
  n_act_ = 0;
  for (int i = 0; i < rows_; ++i) {
    signed char sgn = 0;
    if (u_[i] - z[i] < y[i]) {
      sgn = 1;
    } else if (z[i] - l_[i] < -y[i]) {
      sgn = -1;
    }
    if (sgn == 0) continue;
    act_idx_[static_cast<size_t>(n_act_)] = i;
    act_sign_[static_cast<size_t>(n_act_)] = sgn;
    ++n_act_;
  }
  // A degenerate vertex (e.g. a force on a pyramid edge: two faces) can have more
  // active rows than variables; keep the k with the largest multipliers, a basis of
  // the vertex by Caratheodory when OSQP's y is near optimal. The rows left out are
  // still checked for feasibility by polish().
  if (n_act_ > nv_) {
    for (int a = 0; a < nv_; ++a) {
      int best = a;
      for (int b = a + 1; b < n_act_; ++b) {
        if (std::abs(y[act_idx_[static_cast<size_t>(b)]]) > std::abs(y[act_idx_[static_cast<size_t>(best)]])) best = b;
      }
      std::swap(act_idx_[static_cast<size_t>(a)], act_idx_[static_cast<size_t>(best)]);
      std::swap(act_sign_[static_cast<size_t>(a)], act_sign_[static_cast<size_t>(best)]);
    }
    n_act_ = nv_;
  }
  return true;
}

bool ForceDistribution::polish() noexcept {
  // Equality-constrained QP on the active rows S (targets b = u or l):
  //   P z + q + A_S^T y = 0,  A_S z = b  ->  (A_S P^-1 A_S^T) y = -A_S P^-1 q - b,
  //   z = -P^-1 (q + A_S^T y).
  // The Schur complement is factorised on its n x n corner by a diagonally pivoted LDL^T
  // (factor_schur), the arithmetic of Eigen's LDLT with zero pivots read as a
  // pseudo-inverse: at a degenerate vertex (more active rows than variables) S is
  // singular, and its zero pivots give zero multipliers.
  worst_dual_ = worst_primal_ = -1;
  if (!polish_budget_left()) return false;
  ++result_.polish_solves;
  // FNV-1a of the ordered set: the verdict and the worst rows depend on the order too (the
  // LDL^T's pivots, the first of equal violations).
  std::uint64_t key = 1469598103934665603ull ^ static_cast<std::uint64_t>(n_act_);
  for (int a = 0; a < n_act_; ++a) {
    const std::uint64_t code = static_cast<std::uint64_t>(act_idx_[static_cast<size_t>(a)]) * 2u +
                               (act_sign_[static_cast<size_t>(a)] > 0 ? 1u : 0u);
    key = (key ^ code) * 1099511628211ull;
  }
  int slot = -1;
  if (settings_.remember_failed_polishes && polish_memo_find(key, slot)) {
    ++result_.polish_replays;
    const int e = memo_entry_[static_cast<size_t>(slot)];
    worst_dual_ = memo_worst_dual_[static_cast<size_t>(e)];
    worst_primal_ = memo_worst_primal_[static_cast<size_t>(e)];
    worst_primal_sign_ = memo_worst_sign_[static_cast<size_t>(e)];
    return false;
  }
  const auto tp = std::chrono::steady_clock::now();
  const bool ok = polish_once();
  account_unit(tp);
  polish_cost_us_ = std::max(polish_cost_us_,
                             std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - tp).count());
  if (!ok && settings_.remember_failed_polishes) polish_memo_insert(key, slot);
  return ok;
}

bool ForceDistribution::polish_memo_find(std::uint64_t key, int& slot) const noexcept {
  constexpr int kMask = kMemoSlots - 1;
  int s = static_cast<int>(key & static_cast<std::uint64_t>(kMask));
  for (int probe = 0; probe < kMemoSlots; ++probe, s = (s + 1) & kMask) {
    const size_t us = static_cast<size_t>(s);
    if (memo_call_[us] != call_id_) {  // free in this call: the set is not remembered
      slot = memo_entries_ < kMemoEntries ? s : -1;
      return false;
    }
    if (memo_key_[us] != key) continue;
    const int e = memo_entry_[us];
    if (memo_n_[static_cast<size_t>(e)] != n_act_) continue;
    const int* set = memo_set_.data() + static_cast<size_t>(e) * static_cast<size_t>(rows_);
    bool same = true;
    for (int a = 0; a < n_act_ && same; ++a) {
      same = set[a] == act_idx_[static_cast<size_t>(a)] * 2 + (act_sign_[static_cast<size_t>(a)] > 0 ? 1 : 0);
    }
    if (same) {
      slot = s;
      return true;
    }
  }
  slot = -1;
  return false;
}

void ForceDistribution::polish_memo_insert(std::uint64_t key, int slot) noexcept {
  if (slot < 0 || memo_entries_ >= kMemoEntries) return;
  const int e = memo_entries_++;
  const size_t us = static_cast<size_t>(slot), ue = static_cast<size_t>(e);
  memo_key_[us] = key;
  memo_call_[us] = call_id_;
  memo_entry_[us] = e;
  memo_n_[ue] = n_act_;
  int* set = memo_set_.data() + ue * static_cast<size_t>(rows_);
  for (int a = 0; a < n_act_; ++a) {
    set[a] = act_idx_[static_cast<size_t>(a)] * 2 + (act_sign_[static_cast<size_t>(a)] > 0 ? 1 : 0);
  }
  memo_worst_dual_[ue] = worst_dual_;
  memo_worst_primal_[ue] = worst_primal_;
  memo_worst_sign_[ue] = worst_primal_sign_;
}

bool ForceDistribution::factor_schur(int n) noexcept {
  // In place on the lower triangle of S_'s n x n corner: Pi S Pi^T = L D L^T, L unit lower
  // (below the diagonal), D on the diagonal, Pi the transpositions ldl_perm_ (the largest
  // remaining diagonal first, the first of equals). Eigen's ldlt_inplace<Lower>::unblocked,
  // step for step; false where it reports NumericalIssue (a zero pivot whose column is not
  // zero, or a nonzero pivot after a zero one).
  Eigen::MatrixXd& S = S_;
  bool found_zero = false, ok = true;
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(S(k, k));
    for (int j = k + 1; j < n; ++j) {
      if (std::abs(S(j, j)) > best) {
        best = std::abs(S(j, j));
        p = j;
      }
    }
    ldl_perm_[static_cast<size_t>(k)] = p;
    if (p != k) {
      for (int j = 0; j < k; ++j) std::swap(S(k, j), S(p, j));
      for (int i = p + 1; i < n; ++i) std::swap(S(i, k), S(i, p));
      std::swap(S(k, k), S(p, p));
      for (int i = k + 1; i < p; ++i) std::swap(S(i, k), S(p, i));
    }
    if (k > 0) {
      for (int j = 0; j < k; ++j) ldl_tmp_[j] = S(j, j) * S(k, j);
      double d = 0.0;
      for (int j = 0; j < k; ++j) d += S(k, j) * ldl_tmp_[j];
      S(k, k) -= d;
      for (int i = k + 1; i < n; ++i) {
        double v = 0.0;
        for (int j = 0; j < k; ++j) v += S(i, j) * ldl_tmp_[j];
        S(i, k) -= v;
      }
    }
    const double akk = S(k, k);
    const bool valid = std::abs(akk) > 0.0;
    if (valid) {
      for (int i = k + 1; i < n; ++i) S(i, k) /= akk;
    } else {
      for (int i = k + 1; i < n; ++i) ok = ok && S(i, k) == 0.0;
    }
    if (found_zero && valid) ok = false;
    else if (!valid) found_zero = true;
  }
  return ok;
}

void ForceDistribution::solve_schur(int n) noexcept {
  // ys = S^+ rhs from factor_schur's factors (Eigen's LDLT::solve: a pivot within
  // DBL_MIN of zero gives a zero component).
  Eigen::MatrixXd& S = S_;
  for (int k = 0; k < n; ++k) ys_[k] = rhs_[k];
  for (int k = 0; k < n; ++k) std::swap(ys_[k], ys_[ldl_perm_[static_cast<size_t>(k)]]);
  for (int i = 1; i < n; ++i) {
    double v = 0.0;
    for (int j = 0; j < i; ++j) v += S(i, j) * ys_[j];
    ys_[i] -= v;
  }
  for (int i = 0; i < n; ++i) {
    if (std::abs(S(i, i)) > std::numeric_limits<double>::min()) ys_[i] /= S(i, i);
    else ys_[i] = 0.0;
  }
  for (int i = n - 2; i >= 0; --i) {
    double v = 0.0;
    for (int j = i + 1; j < n; ++j) v += S(j, i) * ys_[j];
    ys_[i] -= v;
  }
  for (int k = n - 1; k >= 0; --k) std::swap(ys_[k], ys_[ldl_perm_[static_cast<size_t>(k)]]);
}

bool ForceDistribution::polish_once() noexcept {
  const int n = n_act_;
  for (int a = 0; a < n; ++a) {
    const int i = act_idx_[static_cast<size_t>(a)];
    if (pia_ok_[static_cast<size_t>(i)]) continue;
    auto col = PiA_.col(i);
    col = A_.row(i).transpose();
    llt_.solveInPlace(col);
    pia_ok_[static_cast<size_t>(i)] = 1;
  }
  for (int a = 0; a < n; ++a) {
    const int i = act_idx_[static_cast<size_t>(a)];
    for (int b = 0; b <= a; ++b) S_(a, b) = A_.row(i).dot(PiA_.col(act_idx_[static_cast<size_t>(b)]));
    const double target = act_sign_[static_cast<size_t>(a)] > 0 ? u_[i] : l_[i];
    rhs_[a] = -A_.row(i).dot(Piq_) - target;
  }
  if (!factor_schur(n)) return false;
  solve_schur(n);
  const auto ys = ys_.head(n);
  if (!ys.allFinite()) return false;
  zp_ = -Piq_;
  for (int a = 0; a < n; ++a) zp_.noalias() -= ys[a] * PiA_.col(act_idx_[static_cast<size_t>(a)]);
  // KKT check of the whole QP: multiplier signs, then primal feasibility of every row.
  // The worst violation of each kind is kept for the active-set steps.
  const double ymax = n > 0 ? ys.cwiseAbs().maxCoeff() : 0.0;
  const double dtol = kPolishTolerance * (1.0 + ymax);
  worst_dual_ = -1;
  double worst = 0.0;
  for (int a = 0; a < n; ++a) {
    const int i = act_idx_[static_cast<size_t>(a)];
    if (l_[i] == u_[i]) continue;  // equality row: any sign
    const double v = act_sign_[static_cast<size_t>(a)] > 0 ? -ys[a] : ys[a];
    if (v > dtol && v > worst) {
      worst = v;
      worst_dual_ = a;
    }
  }
  Az_.noalias() = A_.lazyProduct(zp_);
  worst_primal_ = -1;
  worst = 0.0;
  for (int i = 0; i < rows_; ++i) {
    const double vu = Az_[i] - u_[i] - kPolishTolerance * (1.0 + std::abs(u_[i]));
    const double vl = l_[i] - Az_[i] - kPolishTolerance * (1.0 + std::abs(l_[i]));
    if (vu > worst) {
      worst = vu;
      worst_primal_ = i;
      worst_primal_sign_ = 1;
    }
    if (vl > worst) {
      worst = vl;
      worst_primal_ = i;
      worst_primal_sign_ = -1;
    }
  }
  if (worst_dual_ >= 0 || worst_primal_ >= 0) return false;
  // Complementarity: the active rows hold with equality (the Schur solve was accurate).
  for (int a = 0; a < n; ++a) {
    const int i = act_idx_[static_cast<size_t>(a)];
    const double target = act_sign_[static_cast<size_t>(a)] > 0 ? u_[i] : l_[i];
    if (std::abs(Az_[i] - target) > kPolishTolerance * (1.0 + std::abs(target))) return false;
  }
  y_full_.setZero();
  for (int a = 0; a < n; ++a) y_full_[act_idx_[static_cast<size_t>(a)]] = ys[a];
  return true;
}

bool ForceDistribution::polish_degenerate() noexcept {
  // A degenerate vertex: more active rows than variables, so the multipliers are not
  // unique and the least-norm ones can have a wrong sign although valid ones exist
  // (Caratheodory: some k-row basis of the vertex has them). Try each set with one row
  // left out; polish() checks every row, the left-out one included.
  const int n = n_act_;
  for (int skip = n - 1; skip >= 0; --skip) {
    if (!polish_budget_left()) break;
    const int idx = act_idx_[static_cast<size_t>(skip)];
    const signed char sgn = act_sign_[static_cast<size_t>(skip)];
    for (int a = skip; a + 1 < n; ++a) {
      act_idx_[static_cast<size_t>(a)] = act_idx_[static_cast<size_t>(a + 1)];
      act_sign_[static_cast<size_t>(a)] = act_sign_[static_cast<size_t>(a + 1)];
    }
    n_act_ = n - 1;
    if (polish() || (n_act_ > nv_ && polish_degenerate())) return true;
    // Restore the row at its place.
    for (int a = n - 1; a > skip; --a) {
      act_idx_[static_cast<size_t>(a)] = act_idx_[static_cast<size_t>(a - 1)];
      act_sign_[static_cast<size_t>(a)] = act_sign_[static_cast<size_t>(a - 1)];
    }
    act_idx_[static_cast<size_t>(skip)] = idx;
    act_sign_[static_cast<size_t>(skip)] = sgn;
    n_act_ = n;
  }
  polish();  // leave worst_dual_ / worst_primal_ of the full set for the caller's step
  return false;
}

bool ForceDistribution::polish_with_steps() noexcept {
  // Start from the current guess of the active set; while the KKT check fails, drop the
  // row whose multiplier has the worst wrong sign, or else add the most violated row
  // (a primal-dual active-set step), at most max_active_set_steps times. Every accepted
  // answer passed the full KKT check, so the steps can only make polishing succeed more
  // often, never accept a wrong point.
  for (int step = 0;; ++step) {
    if (polish()) return true;
    if (n_act_ > nv_ && n_act_ <= nv_ + 2 && polish_degenerate()) return true;
    if (step >= settings_.max_active_set_steps) return false;
    if (worst_dual_ >= 0) {
      for (int a = worst_dual_; a + 1 < n_act_; ++a) {
        act_idx_[static_cast<size_t>(a)] = act_idx_[static_cast<size_t>(a + 1)];
        act_sign_[static_cast<size_t>(a)] = act_sign_[static_cast<size_t>(a + 1)];
      }
      --n_act_;
    } else if (worst_primal_ >= 0 && n_act_ < rows_) {
      act_idx_[static_cast<size_t>(n_act_)] = worst_primal_;
      act_sign_[static_cast<size_t>(n_act_)] = worst_primal_sign_;
      ++n_act_;
    } else {
      return false;
    }
  }
}

void ForceDistribution::report_iterate(const Grasp& grasp, const Wrench& w) noexcept {
  lam_out_ = sigma_.cwiseProduct(lam_);
  Eigen::Matrix<double, 6, 1> res6;
  res6.noalias() = grasp.grasp_matrix().lazyProduct(lam_out_);
  res6 += w;
  result_.balance_residual = res6.cwiseAbs().maxCoeff();
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nc_; ++i) {
    const Contact& c = grasp.contact(i);
    margin = std::min(margin, cone_margin(c, lam_out_.segment(offset_[static_cast<size_t>(i)], c.size())));
  }
  result_.forces = lam_out_;
  result_.margin = margin;
  bool ok = true;
  result_.row_slack = linear_row_slack(lam_out_, 0.0, ok, result_.row_violation);
}

bool ForceDistribution::iterate_passes(const Grasp& grasp, const Wrench& w, double f_min, double f_max) noexcept {
  // The exact check of solve() on OSQP's current solution (balance holds by construction).
  (void)w;
  const auto N = Q_.rightCols(k_);
  tmp_m_ = lam_p_;
  tmp_m_.noalias() += N.lazyProduct(Eigen::Map<const Eigen::VectorXd>(ws(work_)->solution->x, k_));
  tmp_m_.array() *= sigma_.array();
  const double tol = settings_.check_tolerance * std::max(1.0, tmp_m_.cwiseAbs().maxCoeff());
  for (int i = 0; i < nc_; ++i) {
    const Contact& c = grasp.contact(i);
    const auto li = tmp_m_.segment(offset_[static_cast<size_t>(i)], c.size());
    if (!in_friction_cone(c, li, tol) || li[0] < f_min - tol || li[0] > f_max + tol) return false;
  }
  bool ok = tmp_m_.allFinite();
  double violation = 0.0;
  linear_row_slack(tmp_m_, tol, ok, violation);
  return ok;
}

void ForceDistribution::account_unit(std::chrono::steady_clock::time_point start) noexcept {
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  max_unit_us_ = std::max(max_unit_us_, us);
}

bool ForceDistribution::polish_budget_left() noexcept {
  if (result_.polish_solves >= settings_.max_polish_solves) return false;
  if (settings_.time_limit_us > 0.0) {
    if (out_of_time_) return false;
    const double used = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0_).count();
    if (used + kUnitGuard * std::max(max_unit_us_, polish_cost_us_) >= settings_.time_limit_us) {
      out_of_time_ = true;
      return false;
    }
  }
  return true;
}

void ForceDistribution::reset_warm_start() noexcept {
  has_last_ = false;
  s_last_ = 0.0;
  last_failed_ = true;
  y_last_.setZero();
}

}  // namespace dexhand
