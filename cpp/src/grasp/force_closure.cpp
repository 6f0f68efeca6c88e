#include "dexhand/grasp/force_closure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/SVD>

#include "dexhand/grasp/exact_lp.hpp"
#include "dexhand/grasp/friction_cone.hpp"
#include "dexhand/grasp/grasp_properties.hpp"

namespace dexhand {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFirstSides = 8;
constexpr int kLastSides = 1024;
// Widening of the circumscribed faces: covers the rounding of cos, sin and mu * (.)
// (a few 1e-16), so that the dual pyramid lies inside the round dual cone exactly.
constexpr double kOuterWidening = 1e-12;
// A margin s* (N per N of total normal force) at or below this is rounding in G, not a
// grasp: e.g. three contacts in a plane whose normals tilt out of it by 1e-4 have exact
// rational margins of ~1e-17 although the grasp cannot resist a moment about the line
// through two of them. Closure needs s* > kMarginFloor on the inscribed pyramids.
constexpr double kMarginFloor = 1e-12;

// Which components of a contact have a bound of nonzero width.
struct Widths {
  bool friction = false;  // f_t, f_o bounded by mu > 0
  bool torsion = false;   // m_n bounded by mu_torsion > 0 (soft fingers)
};

Widths widths(const Contact& c) {
  Widths w;
  if (c.model() == ContactModel::kFrictionless) return w;
  w.friction = c.mu() > 0.0;
  w.torsion = c.model() == ContactModel::kSoftFinger && c.mu_torsion() > 0.0;
  return w;
}

// The margin LP on L-sided pyramids (inscribed: the yes-LP; circumscribed: an upper
// bound of the round-cone margin): variables [lambda (m); s].
ExactLp pyramid_lp(const Grasp& g, int L, PyramidKind kind) {
  const int m = g.num_forces(), n = m + 1, nc = g.num_contacts();
  std::vector<Eigen::RowVectorXd> eq, in;
  std::vector<double> beq, bin;
  const Eigen::MatrixXd& G = g.grasp_matrix();
  for (int r = 0; r < 6; ++r) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
    row.head(m) = G.row(r);
    eq.push_back(row);
    beq.push_back(0.0);
  }
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(n);
  for (int i = 0; i < nc; ++i) sum[g.offset(i)] = 1.0;
  in.push_back(sum);
  bin.push_back(1.0);
  for (int i = 0; i < nc; ++i) {
    const Contact& c = g.contact(i);
    const int o = g.offset(i);
    const Widths w = widths(c);
    auto unit = [&](int comp) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      row[o + comp] = 1.0;
      return row;
    };
    Eigen::RowVectorXd fn = Eigen::RowVectorXd::Zero(n);  // s - f_n <= 0
    fn[o] = -1.0;
    fn[m] = 1.0;
    in.push_back(fn);
    bin.push_back(0.0);
    if (c.model() == ContactModel::kFrictionless) continue;
    if (w.friction) {
      const double slope =
          kind == PyramidKind::kInscribed ? c.mu() * std::cos(kPi / L) : c.mu() * (1.0 + kOuterWidening);
      for (int k = 0; k < L; ++k) {  // cos th f_t + sin th f_o - mu cos(pi/L) f_n + s <= 0
        const double th = 2.0 * kPi * (k + 0.5) / L;
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
        row[o] = -slope;
        row[o + 1] = std::cos(th);
        row[o + 2] = std::sin(th);
        row[m] = 1.0;
        in.push_back(row);
        bin.push_back(0.0);
      }
    } else {
      eq.push_back(unit(1));
      beq.push_back(0.0);
      eq.push_back(unit(2));
      beq.push_back(0.0);
    }
    if (c.model() == ContactModel::kSoftFinger) {
      if (w.torsion) {
        for (double sg : {1.0, -1.0}) {  // +-m_n - mu_t f_n + s <= 0
          Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
          row[o] = -c.mu_torsion();
          row[o + 3] = sg;
          row[m] = 1.0;
          in.push_back(row);
          bin.push_back(0.0);
        }
      } else {
        eq.push_back(unit(3));
        beq.push_back(0.0);
      }
    }
  }
  ExactLp lp;
  lp.c = Eigen::VectorXd::Zero(n);
  lp.c[m] = 1.0;
  lp.A_eq.resize(static_cast<Eigen::Index>(eq.size()), n);
  lp.b_eq.resize(static_cast<Eigen::Index>(eq.size()));
  for (size_t r = 0; r < eq.size(); ++r) {
    lp.A_eq.row(static_cast<Eigen::Index>(r)) = eq[r];
    lp.b_eq[static_cast<Eigen::Index>(r)] = beq[r];
  }
  lp.A_in.resize(static_cast<Eigen::Index>(in.size()), n);
  lp.b_in.resize(static_cast<Eigen::Index>(in.size()));
  for (size_t r = 0; r < in.size(); ++r) {
    lp.A_in.row(static_cast<Eigen::Index>(r)) = in[r];
    lp.b_in[static_cast<Eigen::Index>(r)] = bin[r];
  }
  return lp;
}

// The no-LP on the duals of circumscribed pyramids: variables [w (6); per contact z_i,
// y_ik (faces), y_i+- (torsion), free components of zero-width bounds].
ExactLp circumscribed_dual_lp(const Grasp& g, int L) {
  const int nc = g.num_contacts(), m = g.num_forces();
  // Column layout.
  std::vector<int> col0(static_cast<size_t>(nc));
  int n = 6;
  for (int i = 0; i < nc; ++i) {
    col0[static_cast<size_t>(i)] = n;
    const Contact& c = g.contact(i);
    const Widths w = widths(c);
    n += 1;  // z_i
    if (c.model() == ContactModel::kFrictionless) continue;
    n += w.friction ? L : 2;
    if (c.model() == ContactModel::kSoftFinger) n += w.torsion ? 2 : 1;
  }
  ExactLp lp;
  lp.c = Eigen::VectorXd::Zero(n);
  lp.A_eq = Eigen::MatrixXd::Zero(m + 1, n);
  lp.b_eq = Eigen::VectorXd::Zero(m + 1);
  const Eigen::MatrixXd& G = g.grasp_matrix();
  // G_i^T w - z_i e_n - sum_k y_ik g_ik - free = 0, one row per component.
  lp.A_eq.block(0, 0, m, 6) = G.transpose();
  std::vector<int> nonneg;
  for (int i = 0; i < nc; ++i) {
    const Contact& c = g.contact(i);
    const Widths w = widths(c);
    const int o = g.offset(i);
    int col = col0[static_cast<size_t>(i)];
    lp.A_eq(o, col) = -1.0;  // z_i e_n
    nonneg.push_back(col++);
    if (c.model() == ContactModel::kFrictionless) continue;
    if (w.friction) {
      // Face k of the circumscribed pyramid: cos th f_t + sin th f_o <= s f_n, s =
      // mu (1 + widening); its dual edge g = (s, -cos th, -sin th).
      const double s = c.mu() * (1.0 + kOuterWidening);
      for (int k = 0; k < L; ++k) {
        const double th = 2.0 * kPi * (k + 0.5) / L;
        lp.A_eq(o, col) = -s;
        lp.A_eq(o + 1, col) = std::cos(th);
        lp.A_eq(o + 2, col) = std::sin(th);
        nonneg.push_back(col++);
      }
    } else {
      lp.A_eq(o + 1, col++) = -1.0;  // free
      lp.A_eq(o + 2, col++) = -1.0;
    }
    if (c.model() == ContactModel::kSoftFinger) {
      if (w.torsion) {
        for (double sg : {1.0, -1.0}) {  // dual edge (mu_t, 0, 0, -+1) of +-m_n <= mu_t f_n
          lp.A_eq(o, col) = -c.mu_torsion();
          lp.A_eq(o + 3, col) = sg;
          nonneg.push_back(col++);
        }
      } else {
        lp.A_eq(o + 3, col++) = -1.0;  // free
      }
    }
  }
  for (int j : nonneg) lp.A_eq(m, j) = 1.0;  // sum y + sum z = 1
  lp.b_eq[m] = 1.0;
  lp.A_in = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nonneg.size()), n);
  lp.b_in = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nonneg.size()));
  for (size_t r = 0; r < nonneg.size(); ++r) lp.A_in(static_cast<Eigen::Index>(r), nonneg[r]) = -1.0;
  return lp;
}

// Exact check of a yes-certificate against the round cones.
bool strictly_inside_every_cone(const Grasp& g, const RationalVector& lam) {
  const Eigen::MatrixXd& G = g.grasp_matrix();
  for (int r = 0; r < 6; ++r) {
    mpq_class s = 0;
    for (int j = 0; j < g.num_forces(); ++j) s += mpq_class(G(r, j)) * lam[static_cast<size_t>(j)];
    if (s != 0) return false;
  }
  for (int i = 0; i < g.num_contacts(); ++i) {
    const Contact& c = g.contact(i);
    const Widths w = widths(c);
    const size_t o = static_cast<size_t>(g.offset(i));
    const mpq_class& fn = lam[o];
    if (!(fn > 0)) return false;
    if (c.model() == ContactModel::kFrictionless) continue;
    if (w.friction) {
      const mpq_class mu(c.mu());
      if (!(lam[o + 1] * lam[o + 1] + lam[o + 2] * lam[o + 2] < mu * mu * fn * fn)) return false;
    } else if (lam[o + 1] != 0 || lam[o + 2] != 0) {
      return false;
    }
    if (c.model() == ContactModel::kSoftFinger) {
      if (w.torsion) {
        if (!(abs(lam[o + 3]) < mpq_class(c.mu_torsion()) * fn)) return false;
      } else if (lam[o + 3] != 0) {
        return false;
      }
    }
  }
  return true;
}

// Exact check of a no-certificate: w != 0 and G_i^T w in K_i^* for every contact.
bool separates(const Grasp& g, const RationalVector& w) {
  bool nonzero = false;
  for (int r = 0; r < 6; ++r) nonzero = nonzero || w[static_cast<size_t>(r)] != 0;
  if (!nonzero) return false;
  const Eigen::MatrixXd& G = g.grasp_matrix();
  for (int i = 0; i < g.num_contacts(); ++i) {
    const Contact& c = g.contact(i);
    const Widths wd = widths(c);
    const int o = g.offset(i);
    RationalVector v(static_cast<size_t>(c.size()), mpq_class(0));
    for (int j = 0; j < c.size(); ++j)
      for (int r = 0; r < 6; ++r) v[static_cast<size_t>(j)] += mpq_class(G(r, o + j)) * w[static_cast<size_t>(r)];
    mpq_class rest = v[0];  // v_n minus what the torsion bound takes
    if (c.model() == ContactModel::kSoftFinger && wd.torsion) rest -= mpq_class(c.mu_torsion()) * abs(v[3]);
    if (rest < 0) return false;
    if (wd.friction) {
      const mpq_class mu(c.mu());
      if (rest * rest < mu * mu * (v[1] * v[1] + v[2] * v[2])) return false;
    }
  }
  return true;
}

// The smallest cone_margin() (which leaves zero-width bounds out) over the contacts.
double nonzero_width_margin(const Grasp& g, const Eigen::VectorXd& lam) {
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.num_contacts(); ++i) margin = std::min(margin, cone_margin(g.contact(i), lam.segment(g.offset(i), g.contact(i).size())));
  return margin;
}

Eigen::Matrix<double, 6, 1> normalised(const Eigen::Matrix<double, 6, 1>& w) {
  const double s = w.cwiseAbs().maxCoeff();
  return s > 0.0 ? Eigen::Matrix<double, 6, 1>(w / s) : w;
}

}  // namespace

ForceClosureResult force_closure(const Grasp& grasp) {
  ForceClosureResult res;
  const int nc = grasp.num_contacts();
  const Eigen::MatrixXd& G = grasp.grasp_matrix();
  // G over the components whose bounds have nonzero width.
  std::vector<int> cols;
  for (int i = 0; i < nc; ++i) {
    const Contact& c = grasp.contact(i);
    const Widths w = widths(c);
    const int o = grasp.offset(i);
    cols.push_back(o);
    if (w.friction) {
      cols.push_back(o + 1);
      cols.push_back(o + 2);
    }
    if (w.torsion) cols.push_back(o + 3);
  }
  Eigen::MatrixXd Ge(6, static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) Ge.col(static_cast<Eigen::Index>(j)) = G.col(cols[j]);
  res.rank = rank(Ge);
  if (res.rank < 6) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ge, Eigen::ComputeFullU);
    res.separating_wrench = normalised(svd.matrixU().col(5));
    return res;
  }
  for (int L = kFirstSides; L <= kLastSides; L *= 2) {
    res.cone_sides = L;
    const ExactLpSolution yes = solve_exact_lp(pyramid_lp(grasp, L, PyramidKind::kInscribed));
    ++res.lp_solves;
    if (yes.status == ExactLpStatus::kOptimal && yes.objective > mpq_class(kMarginFloor)) {
      RationalVector lam(yes.x.begin(), yes.x.end() - 1);
      if (strictly_inside_every_cone(grasp, lam)) {
        res.force_closure = true;
        res.internal_force = yes.x_rounded.head(grasp.num_forces());
        res.margin = nonzero_width_margin(grasp, res.internal_force);
        return res;
      }
    }
    const ExactLpSolution no = solve_exact_lp(circumscribed_dual_lp(grasp, L));
    ++res.lp_solves;
    if (no.status == ExactLpStatus::kOptimal) {
      RationalVector w(no.x.begin(), no.x.begin() + 6);
      if (separates(grasp, w)) {
        res.separating_wrench = normalised(no.x_rounded.head<6>());
        return res;
      }
    }
    // Neither certificate: if even the circumscribed pyramids allow no margin above the
    // floor, the round cones do not either (they lie inside): no, at rounding level.
    const ExactLpSolution out = solve_exact_lp(pyramid_lp(grasp, L, PyramidKind::kCircumscribed));
    ++res.lp_solves;
    if (out.status == ExactLpStatus::kOptimal && out.objective <= mpq_class(kMarginFloor)) {
      res.below_floor = true;
      return res;
    }
  }
  res.decided = false;
  return res;
}

bool is_force_closure(const Grasp& grasp) {
  const ForceClosureResult r = force_closure(grasp);
  if (!r.decided) {
    throw std::domain_error(
        "is_force_closure: undecided: the grasp lies within the band between the inscribed and "
        "circumscribed 1024-sided pyramids of the closure boundary (relative width 4.7e-6 of mu)");
  }
  return r.force_closure;
}

}  // namespace dexhand
