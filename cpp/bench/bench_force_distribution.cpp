// Force distribution per control tick: 4 hard-finger contacts on a 3 cm sphere, 8-sided
// inscribed pyramids, warm-started, with the grasp changing slightly every call as in a
// moving grasp: the contacts roll over the sphere on smooth paths (up to ~0.5 rad/s,
// i.e. ~15 mm/s or ~15 um per tick), and the object wrench is the weight (0.1 kg) plus
// disturbances of 0.2-0.3 N and 2-4 mN m varying at 3-10 rad/s. Reports p50 / p99 per call as a
// fraction of the 1 ms tick, mean ADMM iterations, how often the previous active set was
// reused, and solution quality (balance residual |G f + w|_inf, min exact-cone margin).
//
// p50/p99 are wall-clock per call (steady_clock around solve()); cpu_p50/cpu_p99 are
// the thread's CPU time, which a loaded shared machine does not inflate. The solver's
// time limit is wall-clock, so preemption on a loaded machine shows up as
// fail_time_limit (in the real loop, under SCHED_FIFO, it would not).
//
// Run: build/cpp/bench/bench_force_distribution --benchmark_repetitions=3
//      (set DEXHAND_BENCH_TICKS to change the number of ticks per run; default 20000)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/grasp.hpp"

namespace {

using namespace dexhand;

constexpr double kPi = 3.14159265358979323846;

// This thread's CPU time (us): unlike the wall clock it does not count the time the
// scheduler gives to other processes on a shared machine.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

// The machine's own stalls, charged to this thread: spin for cpu_seconds reading the
// thread CPU clock; consecutive reads are ~0.1 us of code apart, so a larger gap is time
// the thread was charged without running its code (interrupts, the hypervisor, the
// kernel's work on its behalf). No solver can keep a limit tighter than this: a stall
// inside a unit of work that has started is past its control. Returns the max gap and
// the count of gaps over `over_us` (us).
std::pair<double, long> cpu_clock_stalls(double cpu_seconds, double over_us) {
  double prev = thread_cpu_us();
  const double end = prev + 1e6 * cpu_seconds;
  double worst = 0.0;
  long over = 0;
  while (prev < end) {
    const double now = thread_cpu_us();
    worst = std::max(worst, now - prev);
    if (now - prev > over_us) ++over;
    prev = now;
  }
  return {worst, over};
}

Contact on_sphere(double az, double el, double r, double mu) {
  const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el));
  return Contact(p, -p, ContactModel::kHardFinger, mu);
}

struct Path {
  double az, el;
};

// squeeze = 1: desired internal force 1 N along each normal; squeeze = 0: lambda_d = 0,
// the gentlest grip, whose optimum sits on cone faces and f_min (more active rows).
// Variant 0: the default settings (active-set reuse + polishing).
// Variant 1: no active-set reuse (OSQP's ADMM runs every call, then polishing).
// Variant 2: plain OSQP to eps_abs = eps_rel = 1e-5, no polishing (the reduced
//            formulation alone, for comparison with the naive design's 1e-5 figures).
void BM_DistributeForces(benchmark::State& state) {
  const int variant = static_cast<int>(state.range(0));
  const bool squeeze = state.range(1) != 0;  // 1 N desired squeeze, or the gentlest grip
  const char* env = std::getenv("DEXHAND_BENCH_TICKS");
  const int ticks = env ? std::max(100, std::atoi(env)) : 20000;
  const double r = 0.03, mu = 0.6;
  const Path base[4] = {{0.1, 0.5}, {2.0, -0.2}, {3.1, -0.3}, {4.3, -0.1}};
  std::vector<Contact> cs;
  for (const Path& p : base) cs.push_back(on_sphere(p.az, p.el, r, mu));
  Grasp grasp(cs);
  ForceDistributionSettings s;
  if (variant >= 1) s.reuse_active_set = false;
  if (variant == 2) {
    s.polish_interval = 0;
    s.eps_abs = s.eps_rel = 1e-5;
    s.max_iter = 4000;
  }
  ForceDistribution fd(grasp, s);
  Eigen::VectorXd desired = Eigen::VectorXd::Zero(grasp.num_forces());
  for (int i = 0; i < 4; ++i) desired[3 * i] = squeeze ? 1.0 : 0.0;  // N, per finger

  std::vector<double> us, cpu_us;
  us.reserve(static_cast<size_t>(ticks));
  cpu_us.reserve(static_cast<size_t>(ticks));
  double worst_residual = 0.0, worst_margin = 1e300;
  long iters = 0, reused = 0, feasible = 0, polished = 0;
  std::map<std::string, long> failures;
  int max_iters = 0;
  for (auto _ : state) {
    us.clear();
    cpu_us.clear();
    for (int t = 0; t < ticks; ++t) {
      const double time = 1e-3 * t;
      for (int i = 0; i < 4; ++i) {
        // Rolling contacts: ~0.1 mm/tick drift around the base point.
        const double az = base[i].az + 0.15 * std::sin(3.5 * time + i);
        const double el = base[i].el + 0.10 * std::sin(2.5 * time + 2 * i);
        const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), r * std::sin(el));
        grasp.update_contact(i, p, -p);
      }
      Wrench w;
      w << 0.3 * std::sin(6.5 * time), 0.2 * std::cos(4.5 * time), -0.981 + 0.2 * std::sin(10.5 * time),
          0.004 * std::sin(5.5 * time), 0.003 * std::cos(3.0 * time), 0.002 * std::sin(8.5 * time);
      const double c0 = thread_cpu_us();
      const auto t0 = std::chrono::steady_clock::now();
      const ForceDistributionResult& res = fd.solve(grasp, w, 0.2, 20.0, desired);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_us.push_back(thread_cpu_us() - c0);
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      benchmark::DoNotOptimize(res.forces.data());
      iters += res.iterations;
      max_iters = std::max(max_iters, res.iterations);
      if (!res.feasible) ++failures[std::string("fail_") + to_string(res.status)];
      if (res.feasible) {
        ++feasible;
        worst_residual = std::max(worst_residual, res.balance_residual);
        worst_margin = std::min(worst_margin, res.margin);
        if (res.polished) ++polished;
        if (res.polished && res.iterations == 0) ++reused;
      }
    }
  }
  std::sort(us.begin(), us.end());
  std::sort(cpu_us.begin(), cpu_us.end());
  const auto pct = [&](double q) { return us[static_cast<size_t>(q * static_cast<double>(us.size() - 1))]; };
  const auto cpct = [&](double q) {
    return cpu_us[static_cast<size_t>(q * static_cast<double>(cpu_us.size() - 1))];
  };
  state.counters["cpu_p50_us"] = cpct(0.50);
  state.counters["cpu_p99_us"] = cpct(0.99);
  const double calls = static_cast<double>(ticks) * static_cast<double>(state.iterations());
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.back();
  state.counters["p50_tick"] = pct(0.50) / 1000.0;
  state.counters["p99_tick"] = pct(0.99) / 1000.0;
  state.counters["iter_mean"] = static_cast<double>(iters) / calls;
  state.counters["iter_max"] = max_iters;
  state.counters["feasible"] = static_cast<double>(feasible) / calls;
  state.counters["polished"] = static_cast<double>(polished) / calls;
  state.counters["reused_set"] = static_cast<double>(reused) / calls;
  state.counters["max_balance_res"] = worst_residual;
  state.counters["min_cone_margin_N"] = worst_margin;
  for (const auto& f : failures) state.counters[f.first] = static_cast<double>(f.second);
  state.SetItemsProcessed(static_cast<int64_t>(calls));
}
// Args: {variant, squeeze}.
BENCHMARK(BM_DistributeForces)
    ->ArgsProduct({{0, 1, 2}, {1, 0}})
    ->ArgNames({"variant", "squeeze"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// The time bound (issue 11): 10^5 solves with the loop's settings (time_limit_us = 500,
// polishing on) over 500 random grasps (2-5 contacts on a 3 cm sphere, hard, soft with
// and without torsion, frictionless; normals tilted up to ~17 deg), each with its own
// workspace made once, called in turn with a random wrench (weight-like 0.1-10 N,
// moments to 30 mN m) and f_min in 0.1-3 N, so that both feasible and infeasible calls
// occur. Reports p50 / p99 / p99.9 / max of the whole call, wall and thread CPU, the
// counts over the limit, and the statuses. DEXHAND_BENCH_SOLVES changes the count.
// What bounds the max here is the machine, not the solver: on this shared VM a thread
// is charged CPU time it did not run (probe_stall_max_us: up to ~0.5 ms in 1 s of
// spinning; calls of 15 ms CPU were seen at load 8 on 2 cores), and a stall inside a
// unit of work (a 3 us polish measured at 108 us, CPU = wall) is past any check. With
// DEXHAND_BENCH_PASSES=2 the sequence runs twice: cpu_over_limit_both_passes counts
// the calls over the limit in both (the solver's own overshoot), cpu_max_of_min_2_passes_us
// is the max over calls of the lesser CPU time of the two.
void BM_RandomSolvesAgainstTheLimit(benchmark::State& state) {
  const char* env = std::getenv("DEXHAND_BENCH_SOLVES");
  const long solves = env ? std::max(1000L, std::atol(env)) : 100000L;
  const char* penv = std::getenv("DEXHAND_BENCH_PASSES");
  const int passes = penv && std::atoi(penv) >= 2 ? 2 : 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto u = [&](double a, double b) { return a + (b - a) * uni(rng); };
  struct Case {
    std::unique_ptr<Grasp> grasp;
    std::unique_ptr<ForceDistribution> fd;
  };
  std::vector<Case> cases;
  ForceDistributionSettings s;  // the loop's defaults: 500 us, polishing, fixed rho
  const auto make_cases = [&]() {
    rng.seed(11);
    uni.reset();
    cases.clear();
    while (cases.size() < 500) {
      const int n = 2 + static_cast<int>(cases.size() % 4);
      std::vector<Contact> cs;
      for (int i = 0; i < n; ++i) {
        const double az = u(0.0, 2 * kPi), el = u(-1.2, 1.2);
        const Eigen::Vector3d p(0.03 * std::cos(el) * std::cos(az), 0.03 * std::cos(el) * std::sin(az), 0.03 * std::sin(el));
        const Eigen::Vector3d nrm = -p.normalized() + 0.3 * Eigen::Vector3d(u(-1, 1), u(-1, 1), u(-1, 1));
        const double pick = uni(rng);
        const ContactModel m = pick < 0.4 ? ContactModel::kHardFinger
                               : pick < 0.9 ? ContactModel::kSoftFinger : ContactModel::kFrictionless;
        const double mt = m == ContactModel::kSoftFinger && uni(rng) < 0.7 ? u(0.001, 0.01) : 0.0;
        cs.emplace_back(p, nrm, m, u(0.2, 1.0), mt);
      }
      Case c;
      c.grasp = std::make_unique<Grasp>(cs);
      try {
        c.fd = std::make_unique<ForceDistribution>(*c.grasp, s);
      } catch (const std::exception&) {
        continue;
      }
      cases.push_back(std::move(c));
    }
  };
  std::vector<double> us, cpu, cpu_again;
  us.reserve(static_cast<size_t>(solves));
  cpu.reserve(static_cast<size_t>(solves));
  std::map<std::string, long> status;
  double worst_cpu = 0.0;
  long worst_k = -1;
  int worst_iters = 0, worst_polish = 0, worst_status = -1, worst_k_vars = -1;
  // The machine's stalls in the same run (1 s of spinning).
  const auto stalls = cpu_clock_stalls(1.0, 20.0);
  // One pass of the sequence; the first pass keeps the statistics.
  const auto run_pass = [&](std::vector<double>* wall_out, std::vector<double>& cpu_out, bool first) {
    make_cases();
    cpu_out.clear();
    if (wall_out) wall_out->clear();
    for (long k = 0; k < solves; ++k) {
      Case& c = cases[static_cast<size_t>(k % static_cast<long>(cases.size()))];
      const double mass = u(0.01, 1.0);
      Wrench w;
      w << u(-1, 1), u(-1, 1), -9.81 * mass + u(-1, 1), u(-0.03, 0.03), u(-0.03, 0.03), u(-0.03, 0.03);
      const double f_min = u(0.1, 3.0);
      const double c0 = thread_cpu_us();
      const auto t0 = std::chrono::steady_clock::now();
      const ForceDistributionResult& res = c.fd->solve(*c.grasp, w, f_min, 50.0);
      const auto t1 = std::chrono::steady_clock::now();
      cpu_out.push_back(thread_cpu_us() - c0);
      if (wall_out) wall_out->push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (!first) continue;
      ++status[to_string(res.status)];
      if (cpu_out.back() > worst_cpu) {
        worst_cpu = cpu_out.back();
        worst_k = k;
        worst_iters = res.iterations;
        worst_polish = res.polish_solves;
        worst_status = static_cast<int>(res.status);
        worst_k_vars = c.fd->num_variables();
      }
    }
  };
  for (auto _ : state) {
    run_pass(&us, cpu, true);
    if (passes == 2) {
      // The same sequence again from fresh workspaces: a call over the limit by its own
      // work is over in both passes; one hit by a stall of the machine, in one only
      // (the two passes can differ slightly: the time limit stops some calls early).
      run_pass(nullptr, cpu_again, false);
      double max_of_min = 0.0;
      long both = 0;
      for (long k = 0; k < solves; ++k) {
        const double m2 = std::min(cpu[static_cast<size_t>(k)], cpu_again[static_cast<size_t>(k)]);
        max_of_min = std::max(max_of_min, m2);
        if (m2 > s.time_limit_us) ++both;
      }
      state.counters["cpu_max_of_min_2_passes_us"] = max_of_min;
      state.counters["cpu_over_limit_both_passes"] = static_cast<double>(both);
    }
  }
  std::sort(us.begin(), us.end());
  std::sort(cpu.begin(), cpu.end());
  const auto q = [](const std::vector<double>& v, double p) { return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))]; };
  const double limit = s.time_limit_us;
  state.counters["limit_us"] = limit;
  state.counters["p50_us"] = q(us, 0.5);
  state.counters["p99_us"] = q(us, 0.99);
  state.counters["p999_us"] = q(us, 0.999);
  state.counters["max_us"] = us.back();
  state.counters["cpu_p50_us"] = q(cpu, 0.5);
  state.counters["cpu_p99_us"] = q(cpu, 0.99);
  state.counters["cpu_p999_us"] = q(cpu, 0.999);
  state.counters["cpu_max_us"] = cpu.back();
  state.counters["over_limit"] = static_cast<double>(us.end() - std::upper_bound(us.begin(), us.end(), limit));
  state.counters["cpu_over_limit"] = static_cast<double>(cpu.end() - std::upper_bound(cpu.begin(), cpu.end(), limit));
  for (const auto& f : status) state.counters[std::string("n_") + f.first] = static_cast<double>(f.second);
  state.counters["probe_stall_max_us"] = stalls.first;      // max CPU-clock gap in 1 s of spinning
  state.counters["probe_stalls_over_20us"] = static_cast<double>(stalls.second);  // per CPU second
  state.counters["worst_call"] = static_cast<double>(worst_k);
  state.counters["worst_iters"] = worst_iters;
  state.counters["worst_polish"] = worst_polish;
  state.counters["worst_status"] = worst_status;  // ForceStatus as an integer
  state.counters["worst_num_variables"] = worst_k_vars;
  state.SetItemsProcessed(solves * static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_RandomSolvesAgainstTheLimit)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
