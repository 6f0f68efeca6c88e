#include "dexhand/grasp/ferrari_canny.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "dexhand/grasp/force_closure.hpp"
#include "dexhand/grasp/grasp_properties.hpp"

namespace dexhand {

namespace {

void check_sides(int sides) {
  if (sides < 3) {
    throw std::invalid_argument("cone_sides must be >= 3, got " + std::to_string(sides));
  }
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

double torque_length(const Grasp& grasp, const FerrariCannyOptions& options) {
  if (options.torque_length > 0.0) return options.torque_length;
  double rho = 0.0;
  for (const Contact& c : grasp.contacts()) rho = std::max(rho, (c.point() - grasp.object_origin()).norm());
  return rho > 0.0 ? rho : 1.0;
}

Eigen::MatrixXd primitive_wrenches(const Grasp& grasp, const FerrariCannyOptions& options) {
  check_sides(options.cone_sides);
  const double rho = torque_length(grasp, options);
  int K = 0;
  for (const Contact& c : grasp.contacts()) K += num_pyramid_generators(c.model(), options.cone_sides);
  Eigen::MatrixXd W(6, K);
  const Eigen::MatrixXd& G = grasp.grasp_matrix();
  int k = 0;
  for (int i = 0; i < grasp.num_contacts(); ++i) {
    const Contact& c = grasp.contact(i);
    const Eigen::MatrixXd V = pyramid_generators(c, options.cone_sides, options.kind);
    W.middleCols(k, V.cols()) = G.middleCols(grasp.offset(i), c.size()) * V;
    k += static_cast<int>(V.cols());
  }
  W.bottomRows<3>() /= rho;
  return W;
}

namespace {

// qhull's epsilon for full-dimensional W; false if qhull failed with these options.
bool qhull_epsilon(const Eigen::MatrixXd& W, const char* options, double& eps) {
  std::vector<coordT> points(static_cast<size_t>(W.size()));
  for (Eigen::Index j = 0; j < W.cols(); ++j)
    for (int d = 0; d < 6; ++d) points[static_cast<size_t>(6 * j + d)] = W(d, j);
  std::unique_ptr<FILE, FileCloser> devnull(std::fopen("/dev/null", "w"));
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull.get());
  std::string cmd = std::string("qhull ") + options;
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(W.cols()), points.data(), False, cmd.data(),
                                    nullptr, devnull.get());
  eps = std::numeric_limits<double>::infinity();
  if (exitcode == 0) {
    facetT* facet;
    FORALLfacets {
      // Hyperplane normal . x + offset = 0 with outward unit normal: the origin is
      // inside iff every offset < 0, at distance -offset from the facet.
      eps = std::min(eps, -facet->offset);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return exitcode == 0;
}

}  // namespace

double wrench_hull_epsilon(const Eigen::MatrixXd& W) {
  if (W.rows() != 6 || W.cols() < 7) return 0.0;
  // Flatness is affine: the hull has an interior iff the differences W_j - W_0 span R^6
  // (the linear rank of W can be 6 while every W_j lies on one hyperplane n . f = 1).
  const Eigen::MatrixXd D = W.rightCols(W.cols() - 1).colwise() - W.col(0);
  if (rank(D) < 6) return 0.0;
  double eps = 0.0;
  if (!qhull_epsilon(W, "Qt", eps) && !qhull_epsilon(W, "QJ", eps)) {
    throw std::runtime_error("wrench_hull_epsilon: qhull failed on a full-dimensional set of " +
                             std::to_string(W.cols()) + " wrenches");
  }
  return eps > 0.0 ? eps : 0.0;
}

double ferrari_canny(const Grasp& grasp, const FerrariCannyOptions& options) {
  check_sides(options.cone_sides);
  const ForceClosureResult fc = force_closure(grasp);
  if (!fc.force_closure) return 0.0;
  // The requested pyramids first; if their hull misses the origin (the grasp is closure
  // only with finer ones), the sides that certified closure, then twice those.
  FerrariCannyOptions o = options;
  double eps = 0.0;
  try {
    eps = wrench_hull_epsilon(primitive_wrenches(grasp, o));
    for (int L : {fc.cone_sides, 2 * fc.cone_sides}) {
      if (eps > 0.0 || L <= o.cone_sides || L > 64) continue;
      o.cone_sides = L;
      eps = wrench_hull_epsilon(primitive_wrenches(grasp, o));
    }
  } catch (const std::runtime_error&) {
    eps = 0.0;  // qhull could not resolve a margin at rounding level
  }
  return eps;
}

}  // namespace dexhand
