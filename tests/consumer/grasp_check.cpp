// A program built against the installed dexhand package (tests/consumer/CMakeLists.txt).
// It loads the bundled hand from the installed data, builds grasp maps and checks them
// against closed forms, decides force closure exactly for two grasps whose answer is
// known, and distributes contact forces with OSQP: each check exercises one of the
// package's dependencies (urdfdom + KDL, cddlib/GMP, OSQP) through the installed files.
//
// Usage: grasp_check EXPECTED_DATA_DIR
//   exit 0: all checks passed; 1: a check failed; 2: usage; 3: the bundled model files
//   were not found (the message from dexhand::bundled_data_dir() is printed).
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dexhand/grasp/contact.hpp"
#include "dexhand/grasp/force_closure.hpp"
#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/grasp.hpp"
#include "dexhand/model/data_dir.hpp"
#include "dexhand/model/hand_data.hpp"
#include "dexhand/model/hand_model.hpp"

namespace {

int failures = 0;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// Columns of G for hard-finger contact (point p, frame R = [n t o]) on an object with
// origin c: [R; (p - c) x R] (seed 003 eq. 1; Prattichizzo and Trinkle 2016, eq. 28.4),
// written out here without the library.
Eigen::MatrixXd closed_form_grasp_matrix(const dexhand::Grasp& g) {
  Eigen::MatrixXd G(6, 3 * g.num_contacts());
  for (int i = 0; i < g.num_contacts(); ++i) {
    const auto& c = g.contact(i);
    const Eigen::Vector3d r = c.point() - g.object_origin();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d f = c.frame().col(k);
      G.block<3, 1>(0, 3 * i + k) = f;
      G.block<3, 1>(3, 3 * i + k) = r.cross(f);
    }
  }
  return G;
}

// Hard-finger contacts (mu 0.5) on a sphere of radius 0.03 m at the origin, at the given
// azimuths on its equator, normals pointing inward.
dexhand::Grasp equator_grasp(const std::vector<double>& azimuth_deg) {
  std::vector<dexhand::Contact> contacts;
  for (double a : azimuth_deg) {
    const double t = a * M_PI / 180.0;
    const Eigen::Vector3d p(0.03 * std::cos(t), 0.03 * std::sin(t), 0.0);
    contacts.emplace_back(p, -p.normalized(), dexhand::ContactModel::kHardFinger, 0.5);
  }
  return dexhand::Grasp(contacts);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: grasp_check EXPECTED_DATA_DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  std::string dir;
  try {
    dir = dexhand::bundled_data_dir();
  } catch (const std::exception& e) {
    std::printf("data dir: %s\n", e.what());
    return 3;
  }
  check(fs::equivalent(dir, argv[1]), "bundled data found at the installed " + std::string(argv[1]) +
                                          " (got " + dir + ")");

  // The hand from the installed URDF (urdfdom -> KDL) and its tendon routing.
  const dexhand::HandModel model = dexhand::HandModel::from_urdf(dexhand::HandModel::default_urdf_path());
  check(fs::equivalent(fs::path(model.urdf_path()).parent_path(), dir), "URDF read from " + model.urdf_path());
  check(model.num_joints() == 16 && model.num_tendons() == 32 && model.num_fingers() == 4,
        "16 joints, 32 tendons, 4 fingers");
  // urdf/README.md, "Signs": a flexor has +r at every joint it crosses, an extensor -r;
  // so R at a tendon's own joint is positive for a flexor and negative for an extensor.
  bool routing_ok = true;
  for (int t = 0; t < model.num_tendons(); ++t) {
    const auto& td = model.tendons()[static_cast<size_t>(t)];
    const double r = model.tendon_matrix()(td.joint, t);
    routing_ok = routing_ok && (td.flexor ? r > 0.0 : r < 0.0);
  }
  check(routing_ok, "each tendon pulls its own joint in its own direction (sign of R)");

  // Fingertips at the middle of the joint ranges (KDL forward kinematics).
  dexhand::HandData data(model);
  const dexhand::JointVector q = 0.5 * (model.lower_limits() + model.upper_limits());
  dexhand::forward_kinematics(model, data, q);
  std::vector<dexhand::Contact> contacts;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int f = 0; f < 4; ++f) centroid += data.tip_pose[static_cast<size_t>(f)].topRightCorner<3, 1>() / 4.0;
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d p = data.tip_pose[static_cast<size_t>(f)].topRightCorner<3, 1>();
    contacts.emplace_back(p, (centroid - p).normalized(), dexhand::ContactModel::kHardFinger, 0.5);
  }
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topRightCorner<3, 1>() = centroid;
  const dexhand::Grasp tips(contacts, pose);
  const Eigen::MatrixXd G = tips.grasp_matrix();
  const double err = (G - closed_form_grasp_matrix(tips)).cwiseAbs().maxCoeff();
  check(G.rows() == 6 && G.cols() == 12 && err < 1e-15,
        "fingertip grasp matrix G (6 x 12) equals [R; r x R], max |diff| " + num(err));

  // Exact force closure (cddlib over GMP rationals): three hard fingers at 120 degrees on
  // a sphere's equator with mu 0.5 are force closure, two antipodal ones are not (they
  // cannot resist a moment about the line through them; Murray, Li and Sastry 1994, 5.3).
  const dexhand::ForceClosureResult three = dexhand::force_closure(equator_grasp({0.0, 120.0, 240.0}));
  check(three.decided && three.force_closure && three.margin > 0.0, "three fingers at 120 deg: force closure");
  const dexhand::ForceClosureResult two = dexhand::force_closure(equator_grasp({0.0, 180.0}));
  check(two.decided && !two.force_closure, "two antipodal hard fingers: not force closure");

  // Force distribution (OSQP): hold 0.2 kg against gravity with the three fingers.
  const dexhand::Grasp g3 = equator_grasp({0.0, 120.0, 240.0});
  dexhand::ForceDistributionSettings settings;
  settings.time_limit_us = 0.0;  // bounded by iterations only: the same answer on any machine
  dexhand::ForceDistribution dist(g3, settings);
  dexhand::Wrench w_ext = dexhand::Wrench::Zero();
  w_ext(2) = -0.2 * 9.81;
  const dexhand::ForceDistributionResult& res = dist.solve(g3, w_ext, 0.5, 20.0);
  check(res.feasible, std::string("distribution: ") + dexhand::to_string(res.status));
  if (res.feasible) {
    const double balance = (g3.grasp_matrix() * res.forces + w_ext).cwiseAbs().maxCoeff();
    bool in_cones = true;
    for (int i = 0; i < 3; ++i) {
      const double fn = res.forces(3 * i), ft = std::hypot(res.forces(3 * i + 1), res.forces(3 * i + 2));
      in_cones = in_cones && fn >= 0.5 - 1e-6 && fn <= 20.0 + 1e-6 && ft <= 0.5 * fn + 1e-6;
    }
    check(balance < 1e-6, "G lambda + w_ext = 0, residual " + num(balance));
    check(in_cones, "forces inside the friction cones and the normal-force bounds");
  }
  std::printf("%s\n", failures == 0 ? "all checks passed" : "checks FAILED");
  return failures == 0 ? 0 : 1;
}
