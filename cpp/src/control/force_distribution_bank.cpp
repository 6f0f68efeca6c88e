#include "dexhand/control/force_distribution_bank.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dexhand {

namespace {

int popcount(unsigned m) {
  int n = 0;
  for (; m; m &= m - 1) ++n;
  return n;
}

// Contacts in general position around the origin, normals inward: G has the rank the
// subset has in use (5 for two contacts, 6 for more).
std::vector<Contact> placeholder_contacts(int n, double mu) {
  std::vector<Contact> c;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    const Eigen::Vector3d p(0.03 * std::cos(a), 0.03 * std::sin(a), 0.005 * i);
    c.emplace_back(p, -p, ContactModel::kHardFinger, mu);
  }
  return c;
}

}  // namespace

// The contact of three (index into finger) whose normal opposes both others' within
// 8 deg and whose point is closer than \p thickness to theirs along its normal; -1 if none.
int opposed_contact(const std::array<int, kNumFingers>& finger,
                    const std::array<FingertipContact, kNumFingers>& contact, double thickness) noexcept {
  if (!(thickness > 0.0)) return -1;
  constexpr double kAntiparallel = -0.99;  // cos 172 deg
  for (int i = 0; i < 3; ++i) {
    const FingertipContact& c = contact[finger[i]];
    bool opposed = true;
    for (int k = 1; k < 3 && opposed; ++k) {
      const FingertipContact& o = contact[finger[(i + k) % 3]];
      opposed = c.normal.dot(o.normal) < kAntiparallel &&
                std::abs(c.normal.dot(o.point - c.point)) < thickness;
    }
    if (opposed) return i;
  }
  return -1;
}

void soft_row_solver_settings(ForceDistributionSettings& s) noexcept {
  // The exact penalty's slack has a multiplier of order soft_row_cost: with a fixed rho
  // ADMM approaches it slowly, and the least-exceedance optimum is often degenerate (the
  // tendons that tie at the largest exceedance). Measured on the random four-finger test of
  // test_force_distribution.cpp (60 calls, every one moving): with the loop's defaults 7
  // not verified in 400 iterations; rho adapted every 5 iterations, 20 active-set steps and
  // 2000 polish solves, none (95 ADMM iterations in all).
  s.adaptive_rho_interval = 5;
  s.max_active_set_steps = 20;
  s.max_polish_solves = 2000;
}

struct ForceDistributionBank::Workspace {
  int n = 0;
  std::array<int, kNumFingers> finger{};
  Grasp grasp;
  std::unique_ptr<ForceDistribution> qp;
  Eigen::VectorXd desired;  // lambda_d: [grip, 0, 0] per contact
  Eigen::MatrixXd D;        // finger rows on lambda (contact-frame components)
  Eigen::VectorXd lo, hi, free_lo, free_hi;

  Workspace(unsigned m, const ForceDistributionBankSettings& cfg)
      : grasp(placeholder_contacts(popcount(m), cfg.mu)) {
    for (int f = 0; f < kNumFingers; ++f) {
      if (m & (1u << f)) finger[n++] = f;
    }
    ForceDistributionSettings s;
    s.cone_sides = cfg.cone_sides;
    s.time_limit_us = cfg.time_limit_us;
    const int e = cfg.finger_rows ? kJointsPerFinger * n : 0;
    s.num_linear_rows = e;
    s.soft_linear_rows = cfg.soft_rows;
    s.soft_row_cost = cfg.soft_row_cost;
    if (cfg.soft_rows && e > 0) soft_row_solver_settings(s);
    qp = std::make_unique<ForceDistribution>(grasp, s);
    desired = Eigen::VectorXd::Zero(grasp.num_forces());
    D = Eigen::MatrixXd::Zero(e, grasp.num_forces());
    lo = Eigen::VectorXd::Zero(e);
    hi = Eigen::VectorXd::Zero(e);
    free_lo = Eigen::VectorXd::Constant(e, -std::numeric_limits<double>::infinity());
    free_hi = Eigen::VectorXd::Constant(e, std::numeric_limits<double>::infinity());
  }
};

ForceDistributionBank::ForceDistributionBank(const ForceDistributionBankSettings& settings)
    : settings_(settings) {
  sets_.resize(1u << kNumFingers);
  for (unsigned m = 1; m < (1u << kNumFingers); ++m) {
    if ((m & ~settings_.grasp_fingers) != 0 || popcount(m) < 2) continue;
    sets_[m] = std::make_unique<Workspace>(m, settings_);
  }
}

ForceDistributionBank::~ForceDistributionBank() = default;

bool ForceDistributionBank::has(unsigned mask) const noexcept {
  return mask < sets_.size() && sets_[mask] != nullptr;
}

BankSolve ForceDistributionBank::distribute(unsigned mask,
                                            const std::array<FingertipContact, kNumFingers>& contact,
                                            const Eigen::Isometry3d& object_pose, double grip,
                                            const Eigen::Matrix<double, 6, 1>& wrench,
                                            std::array<Eigen::Vector3d, kNumFingers>& force,
                                            const std::array<FingerForceRows, kNumFingers>* rows) noexcept {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  BankSolve out;
  if (!has(mask)) return out;
  Workspace& set = *sets_[mask];
  const int lone = set.n == 3 ? opposed_contact(set.finger, contact, settings_.line_contact_thickness) : -1;
  for (int i = 0; i < set.n; ++i) {
    const int f = set.finger[i];
    Eigen::Vector3d p = contact[f].point;
    if (i == lone) {
      // On the line through the other two, in the plane normal to this contact's normal.
      const Eigen::Vector3d& n = contact[f].normal;
      const Eigen::Vector3d& a = contact[set.finger[(i + 1) % 3]].point;
      Eigen::Vector3d e = contact[set.finger[(i + 2) % 3]].point - a;
      e -= n * n.dot(e);
      const double len = e.norm();
      if (len > 1e-6) {
        const Eigen::Vector3d m = n.cross(e / len);
        p -= m * m.dot(p - a);
      }
    }
    set.grasp.update_contact(i, p, contact[f].normal);
    set.desired.segment<3>(3 * i) = Eigen::Vector3d(grip, 0.0, 0.0);
  }
  set.grasp.set_object_pose(object_pose.matrix());
  Eigen::Matrix<double, 6, 1> w = wrench;
  if (set.n == 2) {
    // Two hard fingers cannot resist a moment about the line through them.
    const Eigen::Vector3d a = (contact[set.finger[1]].point - contact[set.finger[0]].point).normalized();
    w.tail<3>() -= a * a.dot(w.tail<3>());
  }
  const bool use_rows = settings_.finger_rows && rows != nullptr;
  if (use_rows) {
    // map F with F = frame lambda_i: the rows on the contact-frame components.
    constexpr int J = kJointsPerFinger;
    for (int i = 0; i < set.n; ++i) {
      const FingerForceRows& fr = (*rows)[set.finger[i]];
      set.D.block<J, 3>(J * i, set.grasp.offset(i)).noalias() = fr.map * set.grasp.contact(i).frame();
      set.lo.segment<J>(J * i) = fr.lo;
      set.hi.segment<J>(J * i) = fr.hi;
    }
    if (!set.qp->set_linear_rows(set.D, set.lo, set.hi)) {
      set.qp->set_linear_rows(set.D, set.free_lo, set.free_hi);
    }
  } else if (settings_.finger_rows) {
    set.qp->set_linear_rows(set.D, set.free_lo, set.free_hi);
  }
  // The hand must apply G lambda = w, i.e. balance the external wrench -w.
  const Eigen::Matrix<double, 6, 1> w_ext = -w;
  const ForceDistributionResult* rp =
      &set.qp->solve(set.grasp, w_ext, settings_.f_min, settings_.f_max, set.desired);
  if (use_rows && !rp->feasible && !set.qp->soft_rows()) {
    // The rows (the tendons) cannot all be met: the forces without them, saturating.
    out.rows_dropped = true;
    set.qp->set_linear_rows(set.D, set.free_lo, set.free_hi);
    rp = &set.qp->solve(set.grasp, w_ext, settings_.f_min, settings_.f_max, set.desired);
  }
  const ForceDistributionResult& r = *rp;
  if (use_rows && r.feasible) {
    // The slack against the real bounds (rows_dropped: negative where they are broken).
    double slack = std::numeric_limits<double>::infinity();
    for (int k = 0; k < set.D.rows(); ++k) {
      const double v = set.D.row(k).dot(r.forces);
      slack = std::min(slack, std::min(set.hi[k] - v, v - set.lo[k]));
    }
    out.row_slack = slack;
    out.row_violation = std::max(0.0, r.row_violation);
  }
  out.solved = true;
  out.feasible = r.feasible;
  out.osqp_status = r.osqp_status;
  out.iterations = r.iterations;
  out.solve_time_us = r.solve_time_us;
  out.margin = r.feasible ? r.margin : 0.0;
  if (r.feasible) {
    for (int i = 0; i < set.n; ++i) {
      force[set.finger[i]] = set.grasp.contact(i).frame() * r.forces.segment<3>(set.grasp.offset(i));
    }
  }
  out.call_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  return out;
}

}  // namespace dexhand
