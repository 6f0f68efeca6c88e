#pragma once
/// \file
/// ConstraintStateWorker: a non-real-time thread beside the 1 kHz loop that runs seed 000's
/// constraint-state analysis (slip/grasp_prediction.hpp; cddlib, allocates) on the newest
/// grasp snapshot the loop offers, at a modest rate, and hands each result to a callback.
/// The loop's side is one LatestValue write (a triple buffer of a fixed-size
/// GraspSnapshot): no allocation, no lock, no wait, whatever the worker is doing.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dexhand/rt/latest_value.hpp"
#include "dexhand/slip/grasp_prediction.hpp"

namespace dexhand {

class ConstraintStateWorker {
 public:
  /// Called in the worker thread with the snapshot analysed and its prediction (and the
  /// analysis's time, us).
  using Publish = std::function<void(const slip::GraspSnapshot&, const slip::GraspPrediction&,
                                     double analysis_us)>;

  /// \param rate_hz analyses per second at most (one per period, on the newest snapshot)
  /// \param avoid_cpu a CPU the thread must not run on (the loop's; -1: none)
  /// \throws std::invalid_argument on a rate outside (0, 1000] Hz.
  ConstraintStateWorker(const slip::PredictionSettings& settings, double rate_hz, Publish publish,
                        int avoid_cpu = -1);
  ~ConstraintStateWorker();
  ConstraintStateWorker(const ConstraintStateWorker&) = delete;
  ConstraintStateWorker& operator=(const ConstraintStateWorker&) = delete;

  /// The loop's side: offer this tick's snapshot (it replaces one not yet taken).
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void offer_from_rt(const slip::GraspSnapshot& snapshot) noexcept {
    box_.write_from_producer(snapshot);
  }

  /// Start the thread (SCHED_OTHER, off avoid_cpu when another CPU is allowed). \return a
  /// note on what it could not set ("" when all was set).
  std::string start();
  /// Stop and join (idempotent); called by the destructor.
  void stop();

  /// Analyse the newest snapshot now, in the caller's thread, if one arrived (what the
  /// thread does each period). \return whether there was one.
  bool run_once();

  // Counters (any thread).
  std::int64_t analysed() const { return analysed_.load(); }   ///< status kAnalysed
  std::int64_t failed() const { return failed_.load(); }       ///< status kFailed
  std::int64_t no_grasp() const { return no_grasp_.load(); }   ///< fewer than 2 contacts
  /// Snapshots the loop offered that a newer one replaced before the worker took them.
  std::int64_t overwritten() const { return box_.overwritten(); }
  /// Percentile \p p in [0, 1] of the analyses' times (us; 0 when none); call after stop().
  /// (Milliseconds: past LatencyHistogram's range, so kept as a list.)
  double analysis_us(double p) const;
  const slip::PredictionSettings& settings() const { return settings_; }

 private:
  void run();

  slip::PredictionSettings settings_;
  std::int64_t period_ns_;
  Publish publish_;
  int avoid_cpu_;
  LatestValue<slip::GraspSnapshot> box_;
  slip::GraspSnapshot taken_;
  std::vector<double> analysis_us_;  // the worker thread's
  std::atomic<std::int64_t> analysed_{0}, failed_{0}, no_grasp_{0};
  std::thread thread_;
  std::mutex mutex_;  // the worker's sleep and stop only; never taken by the loop
  std::condition_variable wake_;
  bool stop_ = false;
};

}  // namespace dexhand
