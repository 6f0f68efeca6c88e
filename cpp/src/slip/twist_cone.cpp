#include "dexhand/slip/twist_cone.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#define GMPRATIONAL
#include <gmp.h>
extern "C" {
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>
}

#include "../internal/cddlib_session.hpp"

namespace dexhand::slip {
namespace {

constexpr double kRowQuantum = 0x1p-40;

// Scale by a power of two (exact) so the largest |entry| is in [0.5, 1), then round.
Wrench round_row(const Wrench& w) {
  const double big = w.cwiseAbs().maxCoeff();
  if (big == 0.0) return w;
  int e = 0;
  std::frexp(big, &e);
  Wrench out;
  for (int j = 0; j < 6; ++j) {
    out(j) = std::round(std::ldexp(w(j), -e) / kRowQuantum) * kRowQuantum;
  }
  return out;
}

// RAII for one mpq_t.
struct Rational {
  mpq_t q;
  Rational() { mpq_init(q); }
  ~Rational() { mpq_clear(q); }
  Rational(const Rational&) = delete;
  Rational& operator=(const Rational&) = delete;
};

int exact_dot_sign(const Wrench& row, const Twist& t) {
  Rational sum, a, b, p;
  for (int j = 0; j < 6; ++j) {
    mpq_set_d(a.q, row(j));
    mpq_set_d(b.q, t(j));
    mpq_mul(p.q, a.q, b.q);
    mpq_add(sum.q, sum.q, p.q);
  }
  return mpq_sgn(sum.q);
}

Twist to_unit_twist(mytype* row) {
  // row[0] is the homogenising column; row[1..6] the twist.
  Twist t;
  for (int j = 0; j < 6; ++j) t(j) = mpq_get_d(row[j + 1]);
  const double n = t.norm();
  return n > 0.0 ? Twist(t / n) : t;
}

}  // namespace

TwistCone::TwistCone() : rows_(0, 6) {}

TwistCone::TwistCone(const ConeRows& rows) : rows_(0, 6) {
  std::vector<Wrench> kept;
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    const Wrench w = rows.row(i).transpose();
    if (!w.allFinite()) {
      throw std::invalid_argument("TwistCone: row " + std::to_string(i) + " is not finite");
    }
    const Wrench r = round_row(w);
    if (!r.isZero(0.0)) kept.push_back(r);
  }
  rows_.resize(static_cast<Eigen::Index>(kept.size()), 6);
  for (size_t i = 0; i < kept.size(); ++i) {
    rows_.row(static_cast<Eigen::Index>(i)) = kept[i].transpose();
  }
}

int TwistCone::row_sign(int i, const Twist& t) const {
  if (i < 0 || i >= num_rows()) {
    throw std::out_of_range("TwistCone::row_sign: row " + std::to_string(i) + " of " +
                            std::to_string(num_rows()));
  }
  return exact_dot_sign(rows_.row(i).transpose(), t);
}

bool TwistCone::contains(const Twist& t) const {
  if (!t.allFinite()) throw std::invalid_argument("TwistCone::contains: twist is not finite");
  for (int i = 0; i < num_rows(); ++i) {
    if (exact_dot_sign(rows_.row(i).transpose(), t) < 0) return false;
  }
  return true;
}

ConeGenerators TwistCone::generators() const { return enumerate(nullptr); }

ConeGenerators TwistCone::generators(const Wrench& probe) const {
  if (!probe.allFinite()) throw std::invalid_argument("TwistCone::generators: probe is not finite");
  return enumerate(&probe);
}

ConeGenerators TwistCone::enumerate(const Wrench* probe) const {
  const auto cdd = internal::cddlib_session();
  ConeGenerators out;
  const long m = num_rows();
  // cddlib wants at least one row; the whole space is 0 >= 0.
  dd_MatrixPtr M = dd_CreateMatrix(m > 0 ? m : 1, 7);
  M->representation = dd_Inequality;
  M->numbtype = dd_Rational;
  for (long i = 0; i < m; ++i) {
    dd_set_d(M->matrix[i][0], 0.0);
    for (int j = 0; j < 6; ++j) dd_set_d(M->matrix[i][j + 1], rows_(i, j));
  }
  if (m == 0) {
    for (int j = 0; j < 7; ++j) dd_set_d(M->matrix[0][j], 0.0);
  }
  dd_ErrorType err = dd_NoError;
  dd_PolyhedraPtr P = dd_DDMatrix2Poly(M, &err);
  if (err != dd_NoError || P == nullptr) {
    dd_FreeMatrix(M);
    if (P) dd_FreePolyhedra(P);
    throw std::runtime_error("TwistCone::generators: cddlib error " + std::to_string(err));
  }
  dd_MatrixPtr G = dd_CopyGenerators(P);
  for (long i = 0; i < G->rowsize; ++i) {
    if (mpq_sgn(G->matrix[i][0]) != 0) continue;  // the vertex at the origin
    const Twist t = to_unit_twist(G->matrix[i]);
    if (t.isZero(0.0)) continue;
    const bool lin = set_member(i + 1, G->linset) != 0;
    (lin ? out.lineality : out.rays).push_back(t);
    if (probe) {
      Rational sum, a, p;
      for (int j = 0; j < 6; ++j) {
        mpq_set_d(a.q, (*probe)(j));
        mpq_mul(p.q, a.q, G->matrix[i][j + 1]);
        mpq_add(sum.q, sum.q, p.q);
      }
      (lin ? out.lineality_probe_sign : out.ray_probe_sign).push_back(mpq_sgn(sum.q));
    }
  }
  dd_FreeMatrix(G);
  dd_FreePolyhedra(P);
  dd_FreeMatrix(M);
  // Dimension of the linear hull of all generators.
  Eigen::Matrix<double, 6, Eigen::Dynamic> span(6, out.lineality.size() + out.rays.size());
  Eigen::Index c = 0;
  for (const auto& t : out.lineality) span.col(c++) = t;
  for (const auto& t : out.rays) span.col(c++) = t;
  out.dimension = c == 0 ? 0 : static_cast<int>(Eigen::FullPivLU<Eigen::MatrixXd>(span).rank());
  return out;
}

TwistCone TwistCone::intersect(const TwistCone& other) const {
  ConeRows r(rows_.rows() + other.rows_.rows(), 6);
  r << rows_, other.rows_;
  return TwistCone(r);
}

TwistCone planar_motion_cone() {
  ConeRows r = ConeRows::Zero(6, 6);
  r(0, 2) = 1.0, r(1, 2) = -1.0;
  r(2, 3) = 1.0, r(3, 3) = -1.0;
  r(4, 4) = 1.0, r(5, 4) = -1.0;
  return TwistCone(r);
}

}  // namespace dexhand::slip
