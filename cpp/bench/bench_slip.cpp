// The controlled-slip analysis (seed 000 ch. 2-6): what an offline map costs. The cone
// enumeration (cddlib, GMP rationals) dominates; the map caches one per distinct state.
//   build/cpp/bench/bench_slip --benchmark_repetitions=5
#include <cmath>

#include <benchmark/benchmark.h>

#include "dexhand/slip/constraint_state.hpp"
#include "dexhand/slip/grasp_force.hpp"
#include "dexhand/slip/grasp_prediction.hpp"

namespace dexhand::slip {
namespace {

const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Z = Eigen::Vector3d::UnitZ();

void BM_ConeEnumerationThreeContacts(benchmark::State& st) {
  const std::vector<SpatialTransform> f = {contact_frame(-0.03 * X, -X), contact_frame(0.03 * X, X),
                                           contact_frame(0.02 * Z, Z)};
  const TwistCone cone = permissible_twists(
      f, {ContactType::kSoftFinger, ContactType::kPointWithFriction, ContactType::kPointWithoutFriction});
  for (auto _ : st) benchmark::DoNotOptimize(cone.generators());
}
BENCHMARK(BM_ConeEnumerationThreeContacts);

void BM_ExactMembership(benchmark::State& st) {
  const TwistCone cone = permissible_twists(contact_frame(0.03 * X, X), ContactType::kSoftFinger);
  const Twist t = make_twist(Eigen::Vector3d(-0.1, 0, 0), Eigen::Vector3d(0.2, 0.3, 0));
  for (auto _ : st) benchmark::DoNotOptimize(cone.contains(t));
}
BENCHMARK(BM_ExactMembership);

// The sec. 7.2 block (tests/cpp/slip/test_constraint_state.cpp) on a 61 x 81 grid.
void BM_BlockConstraintStateMap(benchmark::State& st) {
  FingertipStiffness k1, k2;
  k1 << 1000, 1000, 2000, 0, 0, 0.05;
  k2 << 1000, 1000, 3000, 0, 0, 0.05;
  SlipGrasp g;
  g.contacts = {make_slip_contact(-0.03 * X, -X, k1, 0.5), make_slip_contact(0.03 * X, X, k2, 0.5)};
  g.planar = true;
  Eigen::Matrix<double, 2, 3> p, n;
  p << -0.03, 0, 0, 0.03, 0, 0;
  n << -1, 0, 0, 1, 0, 0;
  const auto unit = grasp_force_two(p, n, 1.0).contact_wrenches;
  std::vector<double> mags;
  for (int i = 0; i <= 80; ++i) mags.push_back(0.1 * i);
  std::vector<Wrench> we;
  for (int j = 0; j <= 60; ++j) {
    const double th = -1.5707963 + 3.1415926 * j / 60;
    we.push_back(make_wrench(1.962 * Eigen::Vector3d(std::sin(th), -std::cos(th), 0), Eigen::Vector3d::Zero()));
  }
  for (auto _ : st) benchmark::DoNotOptimize(constraint_state_map(g, unit, mags, we));
  st.counters["cells"] = static_cast<double>(mags.size() * we.size());
}
BENCHMARK(BM_BlockConstraintStateMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dexhand::slip

// The daemon's analysis thread (issue 16): predict_constraint_state on three tips holding a
// block (thumb on the -y face, index and middle on +y, 2 N each side), with the contact
// frames axis-aligned (arg 0) and the same grasp turned by 0.3 rad about (1, 2, 3) (arg 1:
// frames as a measured grasp has them, whose rows cddlib's rationals carry in full).
static void BM_PredictConstraintState(benchmark::State& state) {
  using namespace dexhand;
  slip::GraspSnapshot s;
  s.num_contacts = 3;
  s.finger = {0, 1, 2, 0};
  const Eigen::Matrix3d R = state.range(0) == 0
      ? Eigen::Matrix3d::Identity()
      : Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d com(0.05, 0.05, 0.085);
  const Eigen::Vector3d p[3] = {{0.05, 0.03, 0.09}, {0.035, 0.07, 0.09}, {0.065, 0.07, 0.09}};
  const Eigen::Vector3d n[3] = {Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  for (int i = 0; i < 3; ++i) {
    s.point[static_cast<std::size_t>(i)] = com + R * (p[i] - com);
    s.inward_normal[static_cast<std::size_t>(i)] = R * n[i];
  }
  s.normal_force = {4.0, 2.0, 2.0, 0.0};
  s.com = com;
  s.mass = 0.1404;
  s.gravity = R * Eigen::Vector3d(0.0, 0.0, -9.81);
  const slip::PredictionSettings settings;
  int code = 0;
  for (auto _ : state) {
    const slip::GraspPrediction r = slip::predict_constraint_state(s, settings);
    code = r.code;
    benchmark::DoNotOptimize(code);
  }
  state.counters["code"] = code;
}
BENCHMARK(BM_PredictConstraintState)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
