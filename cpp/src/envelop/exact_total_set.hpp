#pragma once
// Private to envelop/: the T-total force/moment generators per finger in exact
// rationals, and exact ranges of a linear functional over their Minkowski sum, so that
// Theorem 1 (eq. 14-18) and Theorem 2 are decided exactly.
#include <vector>

#include <Eigen/Core>

#include "cdd_exact.hpp"
#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/grasp/friction_cone.hpp"

namespace dexhand::internal {

struct ExactFingerSet {
  Eigen::MatrixXd span;                   // V_i
  Eigen::MatrixXd wrench_map;             // [G_F; G_M]_i V_i (6 x Lm), rounded once
  std::vector<RationalVector> lambda_vertices, lambda_rays;
  std::vector<RationalVector> vertices, rays;  // 6-dim exact wrenches [G_F; G_M] V y
};

ExactFingerSet exact_finger_set(const FingerContacts& finger, const Eigen::VectorXd& tau,
                                const Eigen::Vector3d& center, int sides, PyramidKind kind,
                                const char* what);

std::vector<ExactFingerSet> exact_total_sets(const std::vector<FingerContacts>& fingers,
                                             const std::vector<Eigen::VectorXd>& taus,
                                             const Eigen::Vector3d& center, int sides,
                                             PyramidKind kind, const char* what);

// Range of a^T w over the Minkowski sum of the fingers' sets (all non-empty).
struct ExactRange {
  mpq_class min, max;              // over the vertex sums
  bool unbounded_below = false;    // a ray with a^T r < 0
  bool unbounded_above = false;    // a ray with a^T r > 0
  std::vector<size_t> argmin;      // per finger, the vertex attaining the min
  std::vector<long> ray_below;     // per finger, a ray index with a^T r < 0, or -1
};
ExactRange exact_range(const std::vector<ExactFingerSet>& sets, const Eigen::VectorXd& a);

}  // namespace dexhand::internal
