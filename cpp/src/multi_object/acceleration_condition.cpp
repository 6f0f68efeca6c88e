#include "dexhand/multi_object/acceleration_condition.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "dexhand/envelop/exact_polyhedron.hpp"
#include "dexhand/grasp/contact.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand {
namespace {

// Edges of one contact's cone, in the contact's rows ([f_x, f_y] or [f; n_n]).
Eigen::MatrixXd cone_edges(GraspSpace space, const Eigen::Vector3d& normal, double mu,
                           double mu_torsion, int sides) {
  if (space == GraspSpace::kPlanar) {
    const Eigen::Vector2d n = normal.head<2>().normalized();
    const Eigen::Vector2d t(-n.y(), n.x());
    const double phi = std::atan(mu);
    Eigen::MatrixXd E(2, 2);
    E.col(0) = std::cos(phi) * n + std::sin(phi) * t;
    E.col(1) = std::cos(phi) * n - std::sin(phi) * t;
    return E;
  }
  if (mu_torsion == 0.0) {
    // Seed 002 eq. 16 puts the moment about the normal in the cone without saying how it
    // is bounded; |n_n| <= mu_torsion f_n at mu_torsion = 0 is n_n = 0: the L edges of the
    // force pyramid with a zero spin row (a smaller cone: Condition 3 stays sufficient).
    const Contact h(Eigen::Vector3d::Zero(), normal, ContactModel::kHardFinger, mu);
    const Eigen::MatrixXd G = pyramid_generators(h, sides, PyramidKind::kInscribed);  // 3 x L
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(4, G.cols());
    E.topRows(3) = h.frame() * G;
    return E;
  }
  const Contact c(Eigen::Vector3d::Zero(), normal, ContactModel::kSoftFinger, mu, mu_torsion);
  const Eigen::MatrixXd G = pyramid_generators(c, sides, PyramidKind::kInscribed);  // 4 x 2L
  Eigen::MatrixXd E(4, G.cols());
  E.topRows(3) = c.frame() * G.topRows(3);
  E.row(3) = G.row(3);
  return E;
}

}  // namespace

Eigen::MatrixXd contact_cone_edges(const MultiObjectGrasp& g, int sides) {
  if (g.space() == GraspSpace::kSpatial && sides < 3) {
    throw std::invalid_argument("contact_cone_edges: need sides >= 3");
  }
  std::vector<Eigen::MatrixXd> blocks;
  for (const auto& c : g.finger_contacts()) {
    blocks.push_back(cone_edges(g.space(), c.normal, c.mu, c.mu_torsion, sides));
  }
  for (const auto& c : g.object_contacts()) {
    blocks.push_back(cone_edges(g.space(), c.normal, c.mu, c.mu_torsion, sides));
  }
  long rows = 0, cols = 0;
  for (const auto& b : blocks) {
    rows += b.rows();
    cols += b.cols();
  }
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(rows, cols);
  long r = 0, k = 0;
  for (const auto& b : blocks) {
    V.block(r, k, b.rows(), b.cols()) = b;
    r += b.rows();
    k += b.cols();
  }
  return V;
}

Condition3Result condition_3(const MultiObjectGrasp& g, int sides, double tol) {
  Condition3Result out;
  const int IM = motion_dimension(g, tol);
  out.pair_margin = Eigen::VectorXd::Constant(IM, std::numeric_limits<double>::quiet_NaN());
  if (!condition_2(g, tol)) {
    out.reason = "Condition 2 fails: A V_1 cannot be invertible, eq. 19 is not formulated";
    return out;
  }
  const Eigen::MatrixXd V = contact_cone_edges(g, sides);
  const Eigen::MatrixXd A = dependency_matrix(g);
  const long K = V.cols();
  const long cr = A.rows();
  // V_1: greedy choice of object-object edges (then finger edges) raising rank(A V_1).
  const Eigen::MatrixXd AV = A * V;
  long first_object_col = 0;
  for (const auto& c : g.finger_contacts()) {
    first_object_col += cone_edges(g.space(), c.normal, c.mu, c.mu_torsion, sides).cols();
  }
  std::vector<long> order;
  for (long k = first_object_col; k < K; ++k) order.push_back(k);
  for (long k = 0; k < first_object_col; ++k) order.push_back(k);
  Eigen::MatrixXd chosen(cr, 0);
  for (long k : order) {
    if (static_cast<long>(out.v1_columns.size()) == cr) break;
    Eigen::MatrixXd trial(cr, chosen.cols() + 1);
    trial << chosen, AV.col(k);
    if (numerical_rank(trial, tol) == trial.cols()) {
      chosen = trial;
      out.v1_columns.push_back(static_cast<int>(k));
    }
  }
  if (static_cast<long>(out.v1_columns.size()) < cr) {
    out.reason = "no invertible A V_1 among the cone edges";
    return out;
  }
  out.evaluated = true;
  std::vector<bool> is_v1(static_cast<size_t>(K), false);
  for (int k : out.v1_columns) is_v1[static_cast<size_t>(k)] = true;
  const Eigen::MatrixXd DBtV = g.D_B().transpose() * V;  // dm x K
  const Eigen::MatrixXd MB = g.mass_matrix() * object_motion_basis(g, tol);  // dm x I_M
  const long dm = DBtV.rows();
  const long n1 = cr, n2 = K - cr;
  // Variables x = [lambda(+) (K), lambda(-) (K), s].
  const long nx = 2 * K + 1;
  out.direction_feasible.assign(static_cast<size_t>(IM), false);
  bool any_pair = false;
  bool all_feasible = true;
  for (int k = 0; k < IM; ++k) {
    Eigen::MatrixXd Aeq = Eigen::MatrixXd::Zero(2 * dm, nx);
    Eigen::VectorXd beq(2 * dm);
    Aeq.block(0, 0, dm, K) = DBtV;
    Aeq.block(dm, K, dm, K) = DBtV;
    beq << MB.col(k), -MB.col(k);
    // lambda_2 >= 0 (both), s - lambda_1(+) - lambda_1(-) <= 0, s <= 1.
    Eigen::MatrixXd Ain = Eigen::MatrixXd::Zero(2 * n2 + n1 + 1, nx);
    Eigen::VectorXd bin = Eigen::VectorXd::Zero(2 * n2 + n1 + 1);
    long row = 0, row1 = 2 * n2;
    for (long j = 0; j < K; ++j) {
      if (is_v1[static_cast<size_t>(j)]) {
        Ain(row1, j) = -1.0;
        Ain(row1, K + j) = -1.0;
        Ain(row1, 2 * K) = 1.0;
        ++row1;
      } else {
        Ain(row++, j) = -1.0;
        Ain(row++, K + j) = -1.0;
      }
    }
    Ain(2 * n2 + n1, 2 * K) = 1.0;
    bin(2 * n2 + n1) = 1.0;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(nx);
    c(2 * K) = 1.0;
    const LinearProgramResult lp = exact_lp_maximize(c, Aeq, beq, Ain, bin);
    if (lp.status == LpStatus::kOptimal) {
      out.direction_feasible[static_cast<size_t>(k)] = true;
      out.pair_margin(k) = lp.value;
      any_pair = any_pair || lp.value_sign > 0;
    } else if (lp.status == LpStatus::kUnbounded) {
      throw std::logic_error("condition_3: the pair LP is unbounded despite s <= 1");
    } else {
      all_feasible = false;
    }
  }
  if (!all_feasible) {
    out.reason = "no contact force in the cones generates some acceleration +-e_k";
  } else if (!any_pair) {
    out.reason = "no k with lambda_1(+k) + lambda_1(-k) > 0";
  }
  out.holds = all_feasible && any_pair;
  return out;
}

}  // namespace dexhand
