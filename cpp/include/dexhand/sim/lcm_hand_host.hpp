#pragma once
/// \file
/// LcmHandHost: the simulated hand as a hardware stand-in on LCM udpm, with no Python per
/// tick (`dexhand sim --lcm`; python/dexhand/bus/sim_lcm.py keeps a Python host only where
/// this one cannot run). Each tick of 1/dt, paced to CLOCK_MONOTONIC with absolute
/// deadlines (clock_nanosleep), in the order of the Python host (SimLcmServer.run):
///   sense (pybullet's truth -> SimulatedHand's sensor models) -> publish HAND_STATE and
///   OBJECT_STATE (UdpmSender, one datagram each) -> read the queued HAND_COMMANDs
///   (UdpmReceiver, bounded per tick; the latest wins) -> command watchdog -> actuate the
///   plant -> step pybullet -> every drain_every ticks forget the recorded rows (unless
///   streaming) -> sleep to the next deadline.
/// A stall of more than 50 ms is not caught up: its ticks are counted as overruns and the
/// deadlines restart from now (the Python host's rule).
///
/// Until the first HAND_COMMAND the object is pinned where it was (put back with zero
/// velocity after every step); at the first command it is released and the actuators jump
/// to that command (SimulatedHand::preload), as Simulation.release_object(preload=True).
///
/// The placer (python/dexhand/sim/placer.py; the grasp from an open hand): a pybullet
/// constraint made from Python that holds the object until the grasp is made. It is removed
/// before the physics of the first tick that applies a HAND_COMMAND whose mode is HOLD,
/// MANIPULATE or HYBRID (placer_releases: the daemon's CLOSE -> HOLD), as the Python host
/// does; counters().placer_released_tick says when. The command's mode is recorded each
/// tick (the recording's ``mode``; -1 on fall-back ticks and before the first command).
///
/// Command watchdog: when no HAND_COMMAND was read for command_timeout_s after the first
/// one, the plant gets the fall-back tensions until commands come again (counted once per
/// fall-back), as a hardware driver would (command_timeout_s says why 0.25 s).
///
/// Noise: the sensor models' standard normal draws come from a std::mt19937_64 seeded
/// with `seed`, refilled noise_block ticks at a time (not numpy's streams: a wall-clock run
/// is not repeatable anyway).
///
/// Real-time levers (each optional, from rt/realtime_host.hpp): SCHED_FIFO (and a 1 us timer
/// slack) for the calling thread, mlockall, a CPU pin. acquire_realtime() asks for them on
/// the thread that then calls run() and says what it could not get; release_realtime() (or
/// the destructor) undoes them.

#include <atomic>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/control/hand_io.hpp"
#include "dexhand/rt/latency_histogram.hpp"
#include "dexhand/sim/pybullet_physics.hpp"
#include "dexhand/sim/simulated_hand.hpp"
#include "dexhand/sim/wrench_profile.hpp"

namespace dexhand {
class UdpmReceiver;
class UdpmSender;
class MessageEncoder;
}  // namespace dexhand

namespace dexhand::sim {

struct LcmHandHostOptions {
  std::string group = "239.255.76.67";  ///< the udpm URL's multicast group
  int port = 7667;                      ///< and port (ttl 0 always: UdpmSender)
  double dt = 1e-3;                     ///< s, the tick period
  int substeps = 1;                     ///< physics steps per tick
  bool contacts = true;                 ///< read the hand-object contacts each tick
  /// s without HAND_COMMAND before the fall-back (> 0). 0.25: above the daemon's watchdog
  /// timeout + ride-through (20 + 150 ms), which holds the last command through a late
  /// state, and above this VM's process stalls (up to ~190 ms, issue 12's soak; with 0.1 s
  /// each dropped the grip to 2 N); a dead daemon still gets the hand to the fall-back in
  /// a quarter of a second.
  double command_timeout_s = 0.25;
  TendonVector fallback_tension = TendonVector::Constant(2.0);  ///< N, within the tendon limits
  bool pin_object = true;               ///< pinned until the first command (needs an object)
  int placer_constraint = -1;           ///< pybullet constraint id of the placer (-1: none)
  std::int64_t utime0 = 0;              ///< us, the messages' utime at tick 0 (wall clock)
  std::uint64_t seed = 0;               ///< of the sensor noise
  int noise_block = 16;                 ///< ticks of noise drawn at a time (>= 1)
  int drain_every = 100;                ///< ticks between drops of the recorded rows (>= 1)
  int max_datagrams_per_tick = 128;     ///< read at most this many datagrams a tick (>= 1)
  std::vector<WrenchProfile> disturbances;  ///< on the object, summed each tick
  Eigen::Matrix3d wrist_rotation = Eigen::Matrix3d::Identity();  ///< palm -> world
  int realtime_priority = 0;            ///< SCHED_FIFO priority of run()'s thread (0: none)
  bool lock_memory = false;             ///< mlockall while run() runs
  int cpu = -2;                         ///< pin run()'s thread: >= 0 that CPU, -1 the first allowed, -2 none
  bool handle_signals = true;           ///< SIGINT / SIGTERM stop run() (handlers restored after)
};

/// What run() did, readable from any thread while it runs.
struct LcmHandHostCounters {
  std::atomic<std::int64_t> tick{0};           ///< the plant's tick number
  std::atomic<std::int64_t> sent{0};           ///< HAND_STATE (+ OBJECT_STATE) published
  std::atomic<std::int64_t> send_errors{0};    ///< datagrams the kernel did not take
  std::atomic<std::int64_t> received{0};       ///< HAND_COMMANDs applied
  std::atomic<std::int64_t> malformed{0};      ///< HAND_COMMANDs refused (decode)
  std::atomic<std::int64_t> overruns{0};       ///< ticks skipped after stalls over 50 ms
  std::atomic<std::int64_t> late_ticks{0};     ///< ticks that woke more than one period late
  std::atomic<std::int64_t> fallbacks{0};      ///< command-watchdog fall-backs
  std::atomic<bool> in_fallback{false};
  std::atomic<std::int64_t> clamped{0};        ///< bad tension entries the plant clamped
  std::atomic<std::int64_t> bookkeeping_max_ns{0};  ///< longest drop of the recorded rows
  std::atomic<std::int64_t> placer_released_tick{-1};  ///< the tick the placer let go (-1: not yet)
};

/// The command modes at which the placer lets go: the grasp is made (HOLD) or used
/// (MANIPULATE, HYBRID); not IDLE, CLOSE or SAFE.
bool placer_releases(Mode mode) noexcept;

class LcmHandHost {
 public:
  /// \p physics (with its bodies set) and \p plant must outlive the host. Opens the
  /// sockets (UdpmReceiver subscribed to HAND_COMMAND, UdpmSender).
  /// \throws std::invalid_argument on bad options (naming the field), std::runtime_error if
  /// a socket cannot be set up.
  LcmHandHost(const PybulletPhysics& physics, SimulatedHand& plant, const LcmHandHostOptions& options);
  ~LcmHandHost();
  LcmHandHost(const LcmHandHost&) = delete;
  LcmHandHost& operator=(const LcmHandHost&) = delete;

  /// Serve ticks from \p tick (advanced) until \p end_tick (< 0: no end), stop() or (with
  /// handle_signals) SIGINT / SIGTERM. \return the ticks run.
  /// \throws std::runtime_error when pybullet's client is gone (the tick is then unfinished).
  std::int64_t run(std::int64_t& tick, std::int64_t end_tick);
  /// Ask run() to return after its current tick (any thread, or a signal handler).
  void stop() { stop_.store(true); }
  bool stop_requested() const { return stop_.load(); }
  /// A signal ended the last run() (its number; 0: none).
  int stopped_by_signal() const { return stopped_by_signal_; }

  const LcmHandHostCounters& counters() const { return counters_; }
  /// The receiver's refusals by reason (hostile datagrams), and its totals.
  std::int64_t datagrams() const;
  std::int64_t datagrams_refused() const;
  /// Datagrams read on channels nobody here subscribed to (with own_filtered(), only other
  /// peers' messages: the daemon's status and stats, a logger's ...).
  std::int64_t datagrams_unsubscribed() const;
  /// The kernel drops our own HAND_STATE / OBJECT_STATE before they are read (multicast
  /// loop; UdpmReceiver::ignore_source_port); false if it refused the filter.
  bool own_filtered() const { return own_filtered_; }
  /// Ask for the options' real-time levers for the calling thread (the one that calls
  /// run()). \return what could not be had, and why ("" if all); again: the same answer.
  const std::string& acquire_realtime();
  void release_realtime();
  /// What acquire_realtime() did not get ("" if all), RealtimeMissing bits.
  const std::string& realtime_missing_text() const { return realtime_missing_text_; }
  std::int32_t realtime_missing() const { return realtime_missing_; }
  /// Wake-up lateness and each tick's work, us (read after run()).
  const LatencyHistogram& wakeup_latency() const { return wakeup_; }
  const LatencyHistogram& tick_compute() const { return compute_; }

 private:
  void on_command(const void* data, std::size_t size);
  void refill_noise();
  void tick_once(std::int64_t tick);
  void publish(double t);

  const PybulletPhysics& physics_;
  SimulatedHand& plant_;
  LcmHandHostOptions options_;
  std::unique_ptr<UdpmReceiver> receiver_;
  std::unique_ptr<UdpmSender> sender_;
  std::unique_ptr<MessageEncoder> encoder_;
  std::vector<ContactPoint> contacts_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::MatrixXd noise_joint_, noise_tension_, noise_mocap_;

  TendonVector command_ = TendonVector::Zero();
  Mode command_mode_ = Mode::kIdle;
  bool have_command_ = false;
  int placer_ = -1;
  std::int64_t last_command_ns_ = 0;
  bool pinned_ = false;
  bool own_filtered_ = false;
  Eigen::Vector3d pin_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d pin_orientation_ = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);

  struct Levers;
  std::unique_ptr<Levers> levers_;
  std::atomic<bool> stop_{false};
  int stopped_by_signal_ = 0;
  LcmHandHostCounters counters_;
  std::string realtime_missing_text_;
  std::int32_t realtime_missing_ = 0;
  LatencyHistogram wakeup_, compute_;
};

}  // namespace dexhand::sim
