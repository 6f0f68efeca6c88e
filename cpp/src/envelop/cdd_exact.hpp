#pragma once
// Private to envelop/ and multi_object/: the exact (GMP rational) form of
// polyhedron_generators(), so that decisions on the vertices (seed 001 eq. 14-15) are
// made on the exact rationals, not on their rounded doubles.
#include <vector>

#include <Eigen/Core>
#include <gmpxx.h>

namespace dexhand::internal {

using RationalVector = std::vector<mpq_class>;

struct ExactGenerators {
  std::vector<RationalVector> vertices;
  std::vector<RationalVector> rays;
};

/// As polyhedron_generators(), with the generators as exact rationals.
ExactGenerators exact_generators(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq,
                                 const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in);

/// Exact rational of a double (every finite double is a dyadic rational).
inline mpq_class to_rational(double v) { return mpq_class(v); }

/// Exact product M y (M converted entry by entry).
RationalVector exact_product(const Eigen::MatrixXd& M, const RationalVector& y);

/// Exact a^T y.
mpq_class exact_dot(const Eigen::VectorXd& a, const RationalVector& y);

Eigen::VectorXd to_double(const RationalVector& y);

}  // namespace dexhand::internal
