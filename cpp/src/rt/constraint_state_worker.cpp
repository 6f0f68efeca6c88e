#include "dexhand/rt/constraint_state_worker.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dexhand/rt/periodic_loop.hpp"

namespace dexhand {

ConstraintStateWorker::ConstraintStateWorker(const slip::PredictionSettings& settings,
                                             double rate_hz, Publish publish, int avoid_cpu)
    : settings_(settings), publish_(std::move(publish)), avoid_cpu_(avoid_cpu) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 1000.0)) {
    throw std::invalid_argument("constraint-state worker: rate " + std::to_string(rate_hz) +
                                " Hz outside (0, 1000]");
  }
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

ConstraintStateWorker::~ConstraintStateWorker() { stop(); }

std::string ConstraintStateWorker::start() {
  std::string note;
  thread_ = std::thread([this] { run(); });
  pthread_setname_np(thread_.native_handle(), "dexhand-cstate");  // for ps / top -H
  // Threads inherit the creator's policy and CPUs (the daemon's main thread is SCHED_FIFO
  // on the I/O CPU): the analysis takes milliseconds and must not delay the I/O threads,
  // nor ever run on the loop's CPU.
  sched_param sp{};
  sp.sched_priority = 0;
  if (const int err = pthread_setschedparam(thread_.native_handle(), SCHED_OTHER, &sp); err != 0) {
    note += std::string("not SCHED_OTHER (") + std::strerror(err) + ") ";
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (c != avoid_cpu_) CPU_SET(c, &set);
  }
  // The kernel keeps the CPUs of the process's cpuset out of this mask; it fails only if
  // none is left (the loop's CPU is the only one allowed), and the thread stays where it is.
  if (const int err = pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set); err != 0) {
    note += std::string("not moved off CPU ") + std::to_string(avoid_cpu_) + " (" +
            std::strerror(err) + ") ";
  }
  return note;
}

void ConstraintStateWorker::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool ConstraintStateWorker::run_once() {
  if (!box_.try_read_from_consumer(taken_)) return false;
  const std::int64_t start = monotonic_ns();
  const slip::GraspPrediction p = slip::predict_constraint_state(taken_, settings_);
  const double us = static_cast<double>(monotonic_ns() - start) * 1e-3;
  switch (p.status) {
    case slip::GraspPrediction::Status::kAnalysed:
      ++analysed_;
      analysis_us_.push_back(us);
      break;
    case slip::GraspPrediction::Status::kFailed: ++failed_; break;
    case slip::GraspPrediction::Status::kNoGrasp: ++no_grasp_; break;
  }
  if (publish_) publish_(taken_, p, us);
  return true;
}

double ConstraintStateWorker::analysis_us(double p) const {
  if (analysis_us_.empty()) return 0.0;
  std::vector<double> v = analysis_us_;
  const auto k = static_cast<std::size_t>(std::llround(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void ConstraintStateWorker::run() {
  // One analysis per period at most, on the newest snapshot: a slow analysis (a stall of
  // this thread) delays the next one and skips the snapshots in between (counted).
  auto next = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    next += std::chrono::nanoseconds(period_ns_);
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now;  // behind after a stall: start again from now
    if (wake_.wait_until(lock, next, [this] { return stop_; })) break;
    lock.unlock();
    run_once();
    lock.lock();
  }
}

}  // namespace dexhand
