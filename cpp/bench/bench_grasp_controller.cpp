// GraspController::step() in MANIPULATE with 4 hard-finger contacts on the 16-joint hand,
// closed around a rigid hand-object model (tests/cpp/control/rigid_grasp_plant.hpp) so the
// grasp moves a little every tick, as in use. Reports per-call p50 / p99 / max as a
// fraction of the 1 ms tick, and the p50 of each stage. The argument is
// ControllerConfig::tendon_rows (1 hard tendon rows with the second solve when infeasible,
// the default; 2 soft rows, unfinished; 0 none), so that one run gives the ratios between
// them on the same machine state.
// BM_StepAfterSleep: the same step with the default rows, back to back (wait:0), each call
// after a sleep to the next millisecond deadline (wait:1; clock_nanosleep, as the daemon's
// loop waits for its state) or after a busy wait to it (wait:2: the CPU kept). The ratio
// of wait:1 to wait:0 is what a cold working set after the wait costs, and wait:2 says
// whether it comes from giving up the CPU (issue 19: the daemon's compute p50 against
// this bench's). wait:3 sleeps to spin_us before the deadline and busy-waits the rest (the
// daemon's hybrid wait: does a short spin bring the speed back?); wait:4 sleeps, then runs
// a second controller's step on the same state, untimed (does warming the code and the
// shared model bring it back, or is it this controller's own data?).
// Run: build/cpp/bench/bench_grasp_controller
#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "control/rigid_grasp_plant.hpp"
#include "dexhand/control/grasp_controller.hpp"

namespace {

using namespace dexhand;

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
}

enum class Between { kNothing, kSleep, kSpin, kSleepThenSpin, kSleepThenShadow };

/// \param between before each step: nothing (back to back), a sleep to the next 1 ms
/// deadline, a busy wait to it (the CPU kept, no other task runs on it), or a sleep to
/// \p spin_us before it and a busy wait for the rest (the daemon's hybrid wait), or a sleep
/// and then a step of a second controller of the same config on the same state (untimed:
/// it warms the code and the shared HandModel, not this controller's own data).
void step_manipulate_4_contacts(benchmark::State& state, int tendon_rows, Between between,
                                std::int64_t spin_us = 0) {
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  JointVector q0;
  // A posture (found by a search, tools kept out of the repo) where the sphere's weight
  // can be held inside mu = 0.3 cones with 0.5 .. 4 N per contact (checked by an LP), and a
  // 4 N squeeze at every fingertip needs at most 23 N of tendon tension.
  q0 << 0.049, 0.952, 0.578, 0.866, -0.154, 0.079, 1.576, 0.549, -0.024, 0.905, 0.309, 1.277,
      -0.031, 0.447, 1.401, 1.257;
  const std::vector<int> fingers{0, 1, 2, 3};
  Eigen::Isometry3d pose0;
  const ObjectModel sphere = testing::sphere_through_fingertips(hand, q0, fingers, pose0);
  ControllerConfig cfg;
  cfg.grasp_fingers = 0xF;
  cfg.tendon_rows = tendon_rows;
  GraspController ctrl(hand, sphere, cfg);
  GraspController shadow(hand, sphere, cfg);
  testing::RigidGraspPlant plant(hand, sphere, fingers, q0, pose0);
  TendonVector tension = testing::squeeze_tensions(hand, sphere, pose0, q0, fingers, 1.5);
  ctrl.set_mode(Mode::kManipulate);
  shadow.set_mode(Mode::kManipulate);
  double t = 0.0;
  std::int64_t seq = 0;
  std::vector<double> total, stage[5];
  // A slow circle of the reference (2 mm radius, 1 Hz) so the grasp keeps changing.
  auto reference = [&](double time) {
    Eigen::Isometry3d ref = pose0;
    ref.translation() += 0.002 * Eigen::Vector3d(std::cos(2 * M_PI * time) - 1.0, std::sin(2 * M_PI * time), 0.0);
    Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero(), a = v;
    v.head<3>() = 0.002 * 2 * M_PI * Eigen::Vector3d(-std::sin(2 * M_PI * time), std::cos(2 * M_PI * time), 0.0);
    a.head<3>() = -0.002 * 4 * M_PI * M_PI * Eigen::Vector3d(std::cos(2 * M_PI * time), std::sin(2 * M_PI * time), 0.0);
    ctrl.set_object_reference(ref, v, a);
  };
  for (int k = 0; k < 100; ++k) {  // warm-up: contacts found, first solves
    const HandState s = plant.hand_state(t, seq++, tension);
    if (between == Between::kSleepThenShadow) shadow.step(s, plant.object_state(t), t);
    tension = ctrl.step(s, plant.object_state(t), t).tension;
    plant.step(hand.tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  std::int64_t faults = 0, qp_fail = 0, contacts_lost = 0;
  double max_residual_margin = 0.0;
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  for (auto _ : state) {
    if (between != Between::kNothing) {
      deadline.tv_nsec += 1'000'000;
      if (deadline.tv_nsec >= 1'000'000'000) {
        deadline.tv_nsec -= 1'000'000'000;
        ++deadline.tv_sec;
      }
      if (between == Between::kSleep || between == Between::kSleepThenShadow) {
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
        }
      } else {
        if (between == Between::kSleepThenSpin) {
          timespec early = deadline;
          early.tv_nsec -= static_cast<long>(spin_us * 1000);
          if (early.tv_nsec < 0) {
            early.tv_nsec += 1'000'000'000;
            --early.tv_sec;
          }
          while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &early, nullptr) != 0) {
          }
        }
        timespec now{};
        do {
          clock_gettime(CLOCK_MONOTONIC, &now);
        } while (now.tv_sec < deadline.tv_sec ||
                 (now.tv_sec == deadline.tv_sec && now.tv_nsec < deadline.tv_nsec));
      }
    }
    reference(t);
    const HandState s = plant.hand_state(t, seq++, tension);
    const ObjectState o = plant.object_state(t);
    if (between == Between::kSleepThenShadow) {
      const HandCommand& warm = shadow.step(s, o, t);
      benchmark::DoNotOptimize(warm.tension.data());
    }
    const auto t0 = std::chrono::steady_clock::now();
    const HandCommand& cmd = ctrl.step(s, o, t);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(cmd.tension);
    total.push_back(us);
    const ControllerStatus& st = ctrl.status();
    for (int i = 0; i < 5; ++i) stage[i].push_back(st.stage_us[i]);
    faults += st.faults != 0;
    qp_fail += !st.qp_feasible;
    contacts_lost += st.num_contacts != 4;
    max_residual_margin = std::max(max_residual_margin, st.qp_margin);
    tension = cmd.tension;
    plant.step(hand.tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  state.counters["p50_tick_frac"] = percentile(total, 0.5) / 1000.0;
  state.counters["p99_tick_frac"] = percentile(total, 0.99) / 1000.0;
  state.counters["max_tick_frac"] = percentile(total, 1.0) / 1000.0;
  const char* names[5] = {"model_contacts_estimate_p50_us", "slip_p50_us", "qp_p50_us", "law_p50_us",
                          "tendons_limits_p50_us"};
  for (int i = 0; i < 5; ++i) state.counters[names[i]] = percentile(stage[i], 0.5);
  state.counters["qp_p99_us"] = percentile(stage[2], 0.99);
  state.counters["faulted_ticks"] = static_cast<double>(faults);
  state.counters["qp_infeasible_ticks"] = static_cast<double>(qp_fail);
  state.counters["ticks_without_4_contacts"] = static_cast<double>(contacts_lost);
  state.counters["tendon_violation_ticks"] = static_cast<double>(ctrl.status().tendon_violation_ticks);
  state.counters["tendon_rows_dropped_ticks"] = static_cast<double>(ctrl.status().tendon_rows_dropped_ticks);
}
void BM_StepManipulate4Contacts(benchmark::State& state) {
  step_manipulate_4_contacts(state, static_cast<int>(state.range(0)), Between::kNothing);
}
BENCHMARK(BM_StepManipulate4Contacts)->ArgName("tendon_rows")->Arg(1)->Arg(2)->Arg(0)->Iterations(20000)->Unit(benchmark::kMicrosecond);

/// wait 0: back to back; 1: after a sleep to the next 1 ms deadline; 2: after a busy wait to
/// it; 3: a sleep to spin_us before it, then a busy wait; 4: a sleep, then a second
/// controller's step (5 s of waits each).
void BM_StepAfterSleep(benchmark::State& state) {
  step_manipulate_4_contacts(state, 1, static_cast<Between>(state.range(0)), state.range(1));
}
BENCHMARK(BM_StepAfterSleep)->ArgNames({"wait", "spin_us"})->Args({0, 0})->Args({1, 0})->Args({2, 0})
    ->Args({3, 50})->Args({3, 200})->Args({3, 500})->Args({4, 0})->Iterations(5000)->Unit(benchmark::kMicrosecond);

// Issue 17: the enveloping path, HYBRID with every finger on a joint task (seed 001's P/T
// joints) and range(0) link contacts whose forces step() estimates from the tensions
// (0: none configured; 4: two per T-finger, as the envelop task; 8: four links on two
// fingers). The difference between the arguments is the LinkContactForceEstimator's cost.
void BM_StepEnvelopJointTasks(benchmark::State& state) {
  const HandModel hand = HandModel::from_urdf(HandModel::default_urdf_path());
  JointVector q0;
  q0 << 0.049, 0.952, 0.578, 0.866, -0.154, 0.079, 1.576, 0.549, -0.024, 0.905, 0.309, 1.277,
      -0.031, 0.447, 1.401, 1.257;
  const std::vector<int> fingers{0, 1, 2, 3};
  Eigen::Isometry3d pose0;
  const ObjectModel sphere = testing::sphere_through_fingertips(hand, q0, fingers, pose0);
  ControllerConfig cfg;
  GraspController ctrl(hand, sphere, cfg);
  std::vector<LinkContactSpec> all;
  for (const char* f : {"index", "ring"}) {
    for (const char* l : {"_proximal", "_middle", "_distal", "_tip"}) {
      all.push_back({std::string(f) + l, Eigen::Vector3d(0.015, 0.0, -0.006), Eigen::Vector3d(0.0, 0.0, -1.0)});
    }
  }
  std::vector<LinkContactSpec> use;
  if (state.range(0) == 4) use = {all[1], all[2], all[5], all[6]};
  if (state.range(0) == 8) use = all;
  if (!use.empty()) ctrl.configure_link_contacts(use);
  ctrl.set_mode(Mode::kHybrid);
  for (int f = 0; f < kNumFingers; ++f) {
    JointTask task;
    task.position = q0.segment<kJointsPerFinger>(kJointsPerFinger * f);
    if (f == 1 || f == 3) {
      task.selection << 1.0, 0.0, 0.0, 0.0;
      task.torque << 0.0, 0.03, 0.02, 0.01;
    }
    ctrl.set_finger_joint_task(f, task);
  }
  testing::RigidGraspPlant plant(hand, sphere, fingers, q0, pose0);
  TendonVector tension = testing::squeeze_tensions(hand, sphere, pose0, q0, fingers, 1.5);
  double t = 0.0;
  std::int64_t seq = 0, faults = 0;
  for (int k = 0; k < 100; ++k) {
    tension = ctrl.step(plant.hand_state(t, seq++, tension), plant.object_state(t), t).tension;
    plant.step(hand.tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  std::vector<double> total, model;
  for (auto _ : state) {
    const HandState s = plant.hand_state(t, seq++, tension);
    const ObjectState o = plant.object_state(t);
    const auto t0 = std::chrono::steady_clock::now();
    const HandCommand& cmd = ctrl.step(s, o, t);
    total.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(cmd.tension);
    model.push_back(ctrl.status().stage_us[0]);
    faults += ctrl.status().faults != 0;
    tension = cmd.tension;
    plant.step(hand.tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  state.counters["p50_us"] = percentile(total, 0.5);
  state.counters["p99_us"] = percentile(total, 0.99);
  state.counters["model_contacts_estimate_p50_us"] = percentile(model, 0.5);
  state.counters["faulted_ticks"] = static_cast<double>(faults);
  state.counters["link_contacts"] = static_cast<double>(ctrl.status().num_link_contacts);
}
BENCHMARK(BM_StepEnvelopJointTasks)->ArgName("link_contacts")->Arg(0)->Arg(4)->Arg(8)->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
