// The simulated hand's per-tick plant models (SimulatedHand: sensors, command check,
// actuators, tendon friction with its M(q) gains every 20 ticks, contact summary and the
// recording of ~1000 numbers) for one lock-step tick, without the physics engine: a hand
// whose joints move on smooth paths, 3 fingertip contacts, noisy sensors, a new command
// every tick. Reports p50 / p99 per tick (sense + actuate) as a fraction of the 1 ms tick,
// and against the same work of the numpy models it replaced (~230-620 us per tick, issue 5).
//
// Run: build/cpp/bench/bench_simulated_hand --benchmark_repetitions=3
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "dexhand/sim/simulated_hand.hpp"

namespace {

using namespace dexhand;

void BM_SimulatedHandTick(benchmark::State& state) {
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  sim::SimulatedHandOptions o;
  o.joint_bias = JointVector::Constant(0.001);
  o.tension_bias = TendonVector::Constant(0.05);
  constexpr int kTicks = 20000;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto block = [&](int cols) {
    Eigen::MatrixXd m(1000, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    return m;
  };
  sim::ContactPoint cps[3];
  for (int i = 0; i < 3; ++i) {
    cps[i].link = 4 + 5 * i;
    cps[i].position_on_b = Eigen::Vector3d(0.085, -0.02 + 0.02 * i, 0.075);
    cps[i].normal_on_b = Eigen::Vector3d::UnitX();
    cps[i].normal_force = 1.5;
    cps[i].dir1 = Eigen::Vector3d::UnitY();
    cps[i].dir2 = Eigen::Vector3d::UnitZ();
  }
  std::vector<double> us;
  us.reserve(kTicks);
  std::int64_t tick = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sim::SimulatedHand plant(hand, o);  // a fresh recording each repetition
    plant.set_contact_groups({0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3});
    plant.reserve(kTicks);
    tick = 0;
    us.clear();
    state.ResumeTiming();
    for (int k = 0; k < kTicks; ++k, ++tick) {
      if (plant.noise_ticks_left() == 0) plant.set_noise(block(16), block(32), block(6));
      const double t = 1e-3 * static_cast<double>(tick);
      JointVector q, qd;
      for (int j = 0; j < kNumJoints; ++j) {
        q[j] = 0.6 + 0.3 * std::sin(2.0 * t + j);
        qd[j] = 0.6 * std::cos(2.0 * t + j);
      }
      TendonVector T;
      for (int i = 0; i < kNumTendons; ++i) T[i] = 3.0 + std::sin(5.0 * t + i);
      const auto t0 = std::chrono::steady_clock::now();
      plant.sense(tick, t, q, qd, Eigen::Vector3d(0.085, -0.0135, 0.075), Eigen::Vector4d(0, 0, 0, 1),
                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), cps, 3);
      const JointVector& tau = plant.actuate(&T, 3, tick, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      benchmark::DoNotOptimize(tau.data());
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  std::sort(us.begin(), us.end());
  const double p50 = us[us.size() / 2], p99 = us[us.size() * 99 / 100];
  state.counters["p50_us"] = p50;
  state.counters["p99_us"] = p99;
  state.counters["p50_of_tick"] = p50 / 1000.0;
  state.counters["p99_of_tick"] = p99 / 1000.0;
  state.SetItemsProcessed(state.iterations() * kTicks);
}
BENCHMARK(BM_SimulatedHandTick)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
