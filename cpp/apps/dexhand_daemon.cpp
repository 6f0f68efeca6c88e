// dexhand-daemon: the GraspController on a wall-clock loop over LCM (DESIGN.md).
//
// Threads:
//   loop       PeriodicLoop at the configured rate (SCHED_FIFO + mlockall when allowed,
//              pinned to its CPU): runs the watchdog and GraspController::step() for the
//              newest HAND_STATE. With direct I/O (udpm, daemon.direct_io) it reads the
//              socket itself (non-blocking recvmsg; the last stretch before the state is
//              due busy-polled, then a bounded ppoll) and sends HAND_COMMAND itself (one
//              non-blocking sendto from a buffer made once), and locks its phase to the
//              state stream (deadlines nudged so states arrive state_lead_us after its
//              wake-up). With daemon.warm_step, the spin starts with a second controller's
//              step on the last state (caches warm for the real one). No allocation, lock, exception or blocking call in a tick; the
//              only I/O is non-blocking socket reads and one send (DESIGN.md's "no I/O"
//              read as "no I/O that can wait": issue 19).
//   publisher  encodes and publishes GRASP_STATUS, SLIP_EVENT and CONTROLLER_STATS (and
//              HAND_COMMAND when the transport cannot send from the loop, memq).
//   constraint the analysis thread (daemon.constraint_state; SCHED_OTHER, off the loop's
//              CPU): seed 000's predicted constraint state of the grasp, from a fixed-size
//              snapshot the loop writes into a triple buffer at the analysis rate (no
//              allocation, lock or wait on the loop's side); it encodes the result and
//              hands the bytes to the publisher through another triple buffer.
//   main       signals, start and exit; without direct I/O the receive thread (handle
//              with a timeout) that fills the loop's lock-free boxes.
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/control/input_check.hpp"
#include "dexhand/io/daemon_config.hpp"
#include "dexhand/io/input_bridge.hpp"
#include "dexhand/io/lcm_codec.hpp"
#include "dexhand/io/message_transport.hpp"
#include "dexhand/io/udpm_receiver.hpp"
#include "dexhand/rt/latency_histogram.hpp"
#include "dexhand/rt/constraint_state_worker.hpp"
#include "dexhand/rt/periodic_loop.hpp"
#include "dexhand/rt/realtime_host.hpp"
#include "dexhand/rt/spsc_ring.hpp"
#include "dexhand/rt/wakeup_signal.hpp"
#include "dexhand/rt/watchdog.hpp"
#include "dexhand/sim/grasp_sequence.hpp"
#include "dexhand/sim/object_trajectory.hpp"

// --- Allocation guard of the loop (STYLE.md: prove the real-time path allocates nothing):
// the loop thread counts its allocations while inside a tick (a ThreadAllocationScope), and
// the exit summary reports them ("allocations in ticks: N"; the end-to-end tests expect 0).
// Other threads (LCM decoding, publishing) may allocate freely.
#include "dexhand/rt/allocation_counter.hpp"

namespace {

using namespace dexhand;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

constexpr const char* kUsage =
    "usage: dexhand-daemon --urdf FILE --config FILE [--lcm-url URL] [--rate HZ] [--duration S]\n"
    "\n"
    "The dexhand grasp controller on a wall-clock loop over LCM.\n"
    "  subscribes  HAND_STATE, OBJECT_STATE, TASK_COMMAND\n"
    "  publishes   HAND_COMMAND (every tick, state_seq echoed), GRASP_STATUS (100 Hz),\n"
    "              SLIP_EVENT (on events), CONTROLLER_STATS (10 Hz),\n"
    "              PREDICTED_CONSTRAINT_STATE (10 Hz; daemon.constraint_state)\n"
    "\n"
    "options:\n"
    "  --urdf FILE      the hand (urdf/utah_mit_hand.urdf)\n"
    "  --config FILE    daemon configuration (YAML; config/daemon.yaml has every key)\n"
    "  --lcm-url URL    override daemon.lcm_url; must carry ttl=0 (default\n"
    "                   udpm://239.255.76.67:7667?ttl=0) or be memq://\n"
    "  --rate HZ        override daemon.rate_hz (100..5000)\n"
    "  --duration S     stop after S seconds (default: until SIGINT / SIGTERM)\n"
    "  --help           this text\n"
    "\n"
    "Watchdog: no fresh HAND_STATE for daemon.watchdog.timeout (default 20 ms) while the\n"
    "daemon ran on time -> SAFE (pretension); a host stall is counted, not tripped on.\n"
    "In HOLD, MANIPULATE and HYBRID the last good command is held for a further\n"
    "daemon.watchdog.ride_through (default 150 ms) before SAFE, as a hand driver rides a\n"
    "late packet; a state within it ends the ride-through (counted), with no trip.\n"
    "When the state returns within daemon.watchdog.resume_within (200 ms) the task\n"
    "resumes, else IDLE. Order: each source's seq must grow (by at most 1000) and its\n"
    "utime not go back (nor on by over 1 s); a source silent for resume_within may restart\n"
    "with a seq from 0..1000 or a utime going on by about the silence, nothing else (a\n"
    "replayed log is refused). Before the first OBJECT_STATE, a mode that reads the object\n"
    "(CLOSE, HOLD, MANIPULATE, HYBRID) answers the hand's states with IDLE's command (the\n"
    "pretension; not a fault) for at most controller.stale_after's worth of states, then\n"
    "its input check refuses them (SAFE). TASK_COMMAND ESTOP -> SAFE until RESET. SIGINT / SIGTERM: a\n"
    "last safe command, a final CONTROLLER_STATS, exit 0. Exit 2 on a bad option or config.\n"
    "\n"
    "Predicted constraint state (daemon.constraint_state: enable, rate_hz, channel, mu,\n"
    "twisting_coefficient, stiffness, line_band_deg): a thread beside the loop (SCHED_OTHER,\n"
    "never on the loop's CPU) runs seed 000's analysis (eq. 5.9 + 6.17: contact types from\n"
    "the grasp force and the load; eq. 3.2 + 2.43: the motion left, and which twist) on the\n"
    "newest snapshot of the grasp at rate_hz: the fingers the contact tracker has in\n"
    "contact (points, normals, estimated normal forces), the object's centre of mass from\n"
    "OBJECT_STATE and its weight (the object model's mass x the controller's gravity).\n"
    "mu and the twisting coefficient are the config's (the daemon cannot measure them).\n"
    "The loop only copies the snapshot into a triple buffer. The stop summary counts the\n"
    "analyses published, failed and without a grasp.\n";

struct Options {
  std::string urdf, config, lcm_url;
  std::optional<double> rate, duration;
};

double parse_number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) {
    throw std::invalid_argument(flag + " expects a number, got '" + text + "'");
  }
  return v;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--urdf") {
      o.urdf = value();
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--lcm-url") {
      o.lcm_url = value();
    } else if (a == "--rate") {
      o.rate = parse_number(a, value());
    } else if (a == "--duration") {
      o.duration = parse_number(a, value());
      if (!(*o.duration > 0.0)) throw std::invalid_argument("--duration must be > 0 s");
    } else {
      throw std::invalid_argument("unknown option '" + a + "' (see --help)");
    }
  }
  if (o.urdf.empty()) throw std::invalid_argument("--urdf FILE is required (see --help)");
  if (o.config.empty()) throw std::invalid_argument("--config FILE is required (see --help)");
  return o;
}

// What the loop hands to the publisher besides the commands.
struct StatusSample {
  ControllerStatus status;
  Mode mode = Mode::kIdle;
  std::int64_t utime = 0;
  GraspStatusExtras extras;
};

/// MANIPULATE's trajectory from TASK_COMMAND, held by value (built in the tick: no
/// allocation; the decoder checked the parameters, so no constructor throws). It starts at
/// the first step after the task, from the pose HOLD was regulating to
/// (sim::manipulation_base, as the in-process tasks start), and is sampled on the hand
/// states' clock (their utime): a stall of the hand's host delays the reference with the
/// plant instead of running it ahead.
struct TaskTrajectory {
  TaskRequest::Trajectory kind = TaskRequest::kNoTrajectory;
  bool pending = false;  ///< set; starts at the next step
  std::optional<sim::MinJerkThereAndBack> there_and_back;
  std::optional<sim::TurnBackAndForth> turn;
  std::optional<sim::SteppedLevels> steps;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  std::int64_t start_utime = 0, start_seq = -1;

  const sim::ObjectTrajectory* get() const noexcept {
    switch (kind) {
      case TaskRequest::kThereAndBack: return &*there_and_back;
      case TaskRequest::kTurnBackAndForth: return &*turn;
      case TaskRequest::kSteps: return &*steps;
      default: return nullptr;
    }
  }
  /// \pre the decoder accepted \p t (decode_task_command's trajectory checks).
  void set(const TaskRequest& t) noexcept {
    kind = t.trajectory;
    pending = kind != TaskRequest::kNoTrajectory;
    start_seq = -1;
    switch (kind) {
      case TaskRequest::kThereAndBack:
        there_and_back.emplace(t.trajectory_vector, t.trajectory_amplitude, t.trajectory_period,
                               t.trajectory_cycles, t.trajectory_dwell);
        break;
      case TaskRequest::kTurnBackAndForth:
        turn.emplace(t.trajectory_vector, t.trajectory_amplitude, t.trajectory_point,
                     t.trajectory_period, t.trajectory_cycles);
        break;
      case TaskRequest::kSteps:
        steps.emplace(t.trajectory_vector, t.levels.data(), t.num_levels, t.trajectory_period,
                      t.trajectory_dwell);
        break;
      default: break;
    }
  }
  void clear() noexcept {
    kind = TaskRequest::kNoTrajectory;
    pending = false;
    start_seq = -1;
  }
};
struct SlipSample {
  SlipEvent event;
  std::int64_t utime = 0;
};

// SCHED_FIFO for an I/O thread (below the loop): on a loaded 2-core host a SCHED_OTHER
// receive or publish thread waits behind the other processes for milliseconds.
/// \return the RealtimeMissing bits of what it did not get.
std::int32_t realtime_io_thread(const char* name, int priority, int cpu) {
  std::int32_t missing = 0;
  if (priority > 0) {
    sched_param sp{};
    sp.sched_priority = priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (err != 0) {
      std::fprintf(stderr, "[dexhand-daemon] warning: %s thread: no SCHED_FIFO (%s), running "
                   "on with normal priority\n", name, std::strerror(err));
      missing |= kMissingIoFifo;
    }
  }
  if (cpu >= 0) {
    const std::string err = pin_this_thread(cpu);
    if (!err.empty()) {
      std::fprintf(stderr, "[dexhand-daemon] warning: %s thread: not pinned to CPU %d (%s)\n",
                   name, cpu, err.c_str());
      missing |= kMissingIoPinning;
    }
  }
  return missing;
}

// -1 is resolved once, at start (resolve_cpus), so every thread sees the same choice.
int loop_cpu_of(const DaemonSettings& d) { return d.loop_cpu == -2 ? -1 : choose_cpu(d.loop_cpu, true); }
int io_cpu_of(const DaemonSettings& d) { return d.io_cpu == -2 ? -1 : choose_cpu(d.io_cpu, false); }

/// loop_cpu -1: of the allowed CPUs, those with the fewest other processes' real-time loops
/// pinned at the loop's priority or above (another daemon's), then the one with the fewest
/// device interrupts (the last on a tie); io_cpu -1: another one. Said at start, with the
/// counts it chose by.
void resolve_cpus(DaemonSettings& d) {
  if (d.loop_cpu == -1) {
    std::ifstream f("/proc/interrupts");
    std::stringstream text;
    text << f.rdbuf();
    const std::vector<std::int64_t> irqs = device_interrupts_per_cpu(text.str());
    const std::vector<int> allowed = allowed_cpu_list();
    const std::vector<int> loops = realtime_loops_per_cpu(std::max(1, d.realtime_priority));
    const int c = quietest_cpu(irqs, allowed, loops);
    if (c >= 0) d.loop_cpu = c;
    std::string counts;
    for (const int a : allowed) {
      const auto i = static_cast<std::size_t>(a);
      counts += (counts.empty() ? "" : ", ") + std::string("CPU ") + std::to_string(a) + " " +
                std::to_string(i < irqs.size() ? irqs[i] : 0) + " interrupts, " +
                std::to_string(i < loops.size() ? loops[i] : 0) + " other real-time loops";
    }
    std::fprintf(stderr, "[dexhand-daemon] loop CPU %d: the fewest other real-time loops at FIFO %d "
                 "or above pinned there, then the fewest device interrupts (%s)\n", c,
                 std::max(1, d.realtime_priority), counts.c_str());
  }
  if (d.io_cpu == -1) {
    const int c = choose_io_cpu(d.loop_cpu == -2 ? -1 : d.loop_cpu);
    if (c >= 0) d.io_cpu = c;
  }
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t wall_utime() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

class Daemon {
 public:
  /// A tick answers at most this many states (a burst after a stall of the sender is
  /// answered up to it; the rest are skipped for the newest, and counted).
  static constexpr int kMaxStatesPerTick = 4;

  Daemon(const HandModel& hand, const DaemonConfig& config)
      : hand_(hand),
        config_(config),
        controller_(hand, config.controller),
        transport_(make_lcm_transport(
            config.daemon.lcm_url,
            LcmTransportOptions{config.daemon.receive_buffer_bytes, config.daemon.queue_capacity})),
        // restart_after = resume_within: through a gap the watchdog resumes a task from,
        // only the same stream's continuation is taken (OrderRules, io/input_bridge.hpp)
        input_(*transport_, config.daemon.inputs,
               OrderRules{static_cast<std::int64_t>(config.daemon.watchdog.resume_within * 1e9)},
               StateLimits::from(hand, config.controller)),
        watchdog_(config.daemon.watchdog),
        loop_(static_cast<std::int64_t>(std::llround(1e9 / config.daemon.rate_hz))) {
    safe_.tension = config.controller.pretension * TendonVector::Ones();
    safe_.tension = safe_.tension.cwiseMax(hand.tension_min()).cwiseMin(hand.tension_max());
    safe_.joint_torque.setZero();
    safe_.mode = Mode::kSafe;
    last_command_ = safe_;
    first_object_wait_states_ = std::max<std::int64_t>(
        1, std::llround(config.controller.stale_after * config.daemon.rate_hz));
    const auto period = static_cast<double>(loop_.period_ns());
    wait_ns_ = static_cast<std::int64_t>(config.daemon.state_wait_fraction * period);
    loop_cpu_ = loop_cpu_of(config.daemon);
    io_cpu_ = io_cpu_of(config.daemon);
    direct_ = config.daemon.direct_io && transport_->can_publish_now() &&
              transport_->receive_fd() >= 0;
    // Not our own HAND_COMMAND, GRASP_STATUS, SLIP_EVENT and CONTROLLER_STATS back over
    // the multicast loop (an hour's soak: 4.0 M of 11.2 M datagrams read were those).
    own_filter_why_not_ = transport_->ignore_own_datagrams();
    lead_ns_ = static_cast<std::int64_t>(config.daemon.state_lead_us * 1e3);
    spin_ns_ = static_cast<std::int64_t>(config.daemon.state_spin_us * 1e3);
    if (config.daemon.warm_step && direct_) shadow_ = std::make_unique<GraspController>(hand, config.controller);
    // The loop's encoder makes its buffer now, not in the first tick.
    (void)loop_encoder_.hand_command(safe_, 0);
    status_every_ = std::max<std::int64_t>(1, std::llround(config.daemon.rate_hz / config.daemon.status_rate_hz));
    stats_every_ = std::max<std::int64_t>(1, std::llround(config.daemon.rate_hz / config.daemon.stats_rate_hz));
    const ConstraintStateSettings& cs = config.daemon.constraint_state;
    if (cs.enable) {
      // A whole number of status periods: the snapshot's tick also sends GRASP_STATUS, with
      // the same state_seq (a reader can match the two).
      prediction_every_ = status_every_ * std::max<std::int64_t>(
          1, std::llround(config.daemon.status_rate_hz / cs.rate_hz));
      worker_ = std::make_unique<ConstraintStateWorker>(
          cs.analysis, config.daemon.rate_hz / static_cast<double>(prediction_every_),
          [this](const slip::GraspSnapshot& snap, const slip::GraspPrediction& p, double us) {
            encode_prediction(snap, p, us);
          },
          loop_cpu_);
    }
    t0_ns_ = monotonic_ns();
  }

  const std::string& url() const { return transport_->url(); }
  bool direct_io() const { return direct_; }
  void add_missing(std::int32_t bits) { realtime_missing_.fetch_or(bits); }

  int run(std::optional<double> duration) {
    const std::int64_t end_ns =
        duration ? monotonic_ns() + static_cast<std::int64_t>(*duration * 1e9) : INT64_MAX;
    // Held while the loop runs (released when run() returns).
    CpuLatencyRequest cpu_latency(config_.daemon.cpu_dma_latency_us);
    if (cpu_latency.asked() && !cpu_latency.held()) {
      std::fprintf(stderr, "[dexhand-daemon] warning: CPU latency %d us not held (%s): idle CPUs "
                   "may sleep deep and wake late\n", config_.daemon.cpu_dma_latency_us,
                   cpu_latency.error().c_str());
      add_missing(kMissingCpuLatency);
    }
    std::thread loop_thread([this, end_ns] { run_loop(end_ns); });
    std::thread publisher([this] {
      add_missing(realtime_io_thread("publisher", config_.daemon.realtime_priority - 2, io_cpu_));
      run_publisher();
    });
    if (worker_) {
      const std::string note = worker_->start();
      std::fprintf(stderr, "[dexhand-daemon] constraint state: seed 000's analysis at %.1f Hz on %s "
                   "(mu %.3g, twisting coefficient %.3g m), SCHED_OTHER, off CPU %d%s%s\n",
                   config_.daemon.rate_hz / static_cast<double>(prediction_every_),
                   config_.daemon.constraint_state.channel.c_str(),
                   config_.daemon.constraint_state.analysis.mu,
                   config_.daemon.constraint_state.analysis.twisting_coefficient, loop_cpu_,
                   note.empty() ? "" : "; warning: ", note.c_str());
    }
    // The threads inherited SIGINT / SIGTERM blocked: only this (the receiving) thread
    // takes them.
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    if (direct_) {
      // The loop receives; this thread only watches for the stop (a signal cuts the sleep).
      while (!loop_done_.load()) {
        if (g_stop.load()) loop_.stop();
        timespec ts{0, 20'000'000};
        nanosleep(&ts, nullptr);
      }
    } else {
      // This thread receives.
      while (!loop_done_.load()) {
        if (g_stop.load()) loop_.stop();
        input_.handle(20);
      }
    }
    loop_thread.join();
    if (worker_) worker_->stop();  // before the publisher, which sends its last result
    publisher_stop_.store(true);
    outputs_.notify();
    publisher.join();
    finish();
    return 0;
  }

 private:
  // ------------------------------------------------------------------ the loop thread
  void run_loop(std::int64_t end_ns) {
    const int prio = config_.daemon.realtime_priority;
    std::string granted;
    if (prio > 0) {
      const std::string missing = configure_realtime(prio);
      if (!missing.empty()) {
        std::fprintf(stderr,
                     "[dexhand-daemon] warning: real-time set-up incomplete, running on with "
                     "normal priority: %s(grant CAP_SYS_NICE / rtprio and memlock limits to "
                     "get them)\n",
                     missing.c_str());
        if (missing.find("SCHED_FIFO") != std::string::npos) add_missing(kMissingLoopFifo);
        if (missing.find("mlockall") != std::string::npos) add_missing(kMissingMemoryLock);
        if (missing.find("timer slack") != std::string::npos) add_missing(kMissingTimerSlack);
      } else {
        granted = "SCHED_FIFO " + std::to_string(prio) + ", memory locked, timer slack 1 us";
      }
    }
    if (loop_cpu_ >= 0) {
      const std::string err = pin_this_thread(loop_cpu_);
      if (err.empty()) {
        granted += (granted.empty() ? "" : ", ") + std::string("on CPU ") + std::to_string(loop_cpu_);
      } else {
        std::fprintf(stderr, "[dexhand-daemon] warning: loop not pinned to CPU %d (%s)\n",
                     loop_cpu_, err.c_str());
        add_missing(kMissingLoopPinning);
      }
    } else if (config_.daemon.loop_cpu != -2) {
      std::fprintf(stderr, "[dexhand-daemon] warning: loop CPU %d is not one this process may "
                   "use (%s)\n", config_.daemon.loop_cpu, allowed_cpus().c_str());
      add_missing(kMissingLoopPinning);
    }
    std::fprintf(stderr,
                 "[dexhand-daemon] loop: %s; cpu_dma_latency %s; I/O threads %s%s; %s\n",
                 granted.empty() ? "normal priority" : granted.c_str(),
                 (realtime_missing_.load() & kMissingCpuLatency) ? "not held"
                 : config_.daemon.cpu_dma_latency_us < 0
                     ? "not asked"
                     : (std::to_string(config_.daemon.cpu_dma_latency_us) + " us held").c_str(),
                 io_cpu_ >= 0 ? "on CPU " : "not pinned",
                 io_cpu_ >= 0 ? std::to_string(io_cpu_).c_str() : "",
                 direct_ ? "direct I/O (the loop reads the socket and sends HAND_COMMAND)"
                         : "I/O through the receive and publisher threads");
    if (shadow_) {
      std::fprintf(stderr, "[dexhand-daemon] warm step: a second controller steps on the last "
                   "state before the next is due (its command discarded)\n");
    }
    if (own_filter_why_not_.empty()) {
      std::fprintf(stderr, "[dexhand-daemon] own datagrams filtered by the kernel (its senders' "
                   "ports; peers on the URL still get them)\n");
    } else {
      std::fprintf(stderr, "[dexhand-daemon] own datagrams not filtered (%s): read back and "
                   "counted as unsubscribed\n", own_filter_why_not_.c_str());
    }
    if (realtime_missing_.load() != 0) {
      std::fprintf(stderr, "[dexhand-daemon] warning: real-time levers missing (bits %d, "
                   "CONTROLLER_STATS.realtime_missing)\n", realtime_missing_.load());
    }
    end_ns_ = end_ns;
    loop_.run([this](const TickTiming& t) { return tick(t); });
    loop_done_.store(true);
  }

  // The decoder checked every number; the trajectory's constructors cannot throw here.
  void apply_task(const TaskRequest& task) noexcept {
    // A task sent again (the sender re-sends until it sees the acknowledgment: a datagram
    // may be lost, a stall may delay GRASP_STATUS) is applied once: a MANIPULATE resent
    // would restart its trajectory from where the object is.
    if (task.task_id != 0 && task.task_id == last_task_id_) return;
    last_task_id_ = task.task_id;
    last_task_result_ = 0;  // grasp_status_t.TASK_APPLIED
    switch (task.request) {
      case TaskRequest::kEstop:
        controller_.estop();
        watchdog_.estop();
        trajectory_.clear();
        ++estops_;
        return;
      case TaskRequest::kReset:
        controller_.reset();
        watchdog_.reset();
        trajectory_.clear();
        return;
      case TaskRequest::kMode:
        break;
    }
    if (task.grip_force > 0.0) controller_.set_grip(task.grip_force);
    if (task.slip_threshold > 0.0) controller_.set_slip_threshold(task.slip_threshold);
    if (task.grasp_force_threshold > 0.0) controller_.set_close_threshold(task.grasp_force_threshold);
    if (task.mode == Mode::kSafe) {
      controller_.estop();
      watchdog_.estop();
      trajectory_.clear();
      ++estops_;
      return;
    }
    // HYBRID: the roles, selections and targets of every finger (seed 004 eq. 1), set
    // before the mode so that its first step runs them.
    if (task.mode == Mode::kHybrid && task.num_fingers == kNumFingers) {
      for (int f = 0; f < kNumFingers; ++f) {
        if (!controller_.set_finger_task(f, static_cast<FingerRole>(task.finger_role[f]),
                                         task.selection[f], task.finger_position[f],
                                         task.finger_force[f])) {
          last_task_result_ = 1;  // TASK_REFUSED
        }
        if (shadow_) {  // the warm step runs HYBRID's paths with the same roles
          shadow_->set_finger_task(f, static_cast<FingerRole>(task.finger_role[f]), task.selection[f],
                                   task.finger_position[f], task.finger_force[f]);
        }
      }
      if (last_task_result_ != 0) return;
    }
    trajectory_.clear();
    controller_.set_mode(task.mode);
    if (task.mode == Mode::kManipulate && task.trajectory != TaskRequest::kNoTrajectory) {
      trajectory_.set(task);
    } else if (task.mode == Mode::kManipulate && task.object_quaternion.norm() > 0.5) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      const Eigen::Quaterniond q(task.object_quaternion[0], task.object_quaternion[1],
                                 task.object_quaternion[2], task.object_quaternion[3]);
      pose.linear() = q.normalized().toRotationMatrix();
      pose.translation() = task.object_position;
      if (!controller_.set_object_reference(pose, task.object_twist,
                                            Eigen::Matrix<double, 6, 1>::Zero())) {
        last_task_result_ = 1;
      }
    }
  }

  /// MANIPULATE along the task's trajectory: the reference of this step (before it).
  /// The first step after the task fixes the base; a step at state time u samples
  /// s = (u - u_start) + dt, as the in-process loop sets the reference of its next step
  /// (GraspSequence: s = t + dt - t_manipulate).
  void trajectory_reference(const HandStateMessage& state, const ObjectState& object) noexcept {
    if (trajectory_.kind == TaskRequest::kNoTrajectory || controller_.mode() != Mode::kManipulate) {
      if (controller_.mode() != Mode::kManipulate) trajectory_.clear();
      return;
    }
    if (trajectory_.pending) {
      trajectory_.base = sim::manipulation_base(controller_.status(), object);
      trajectory_.start_utime = state.utime;
      trajectory_.start_seq = state.state.seq;
      trajectory_.pending = false;
    }
    const double s = static_cast<double>(state.utime - trajectory_.start_utime) * 1e-6 +
                     config_.controller.dt;
    Eigen::Isometry3d pose;
    sim::Vector6d twist, accel;
    trajectory_.get()->sample(s, trajectory_.base, pose, twist, accel);
    controller_.set_object_reference(pose, twist, accel);
  }

  GraspStatusExtras status_extras() const noexcept {
    GraspStatusExtras x;
    x.state_seq = last_state_seq_;
    x.task_id = last_task_id_;
    x.task_result = last_task_result_;
    x.saturated_ticks = saturated_ticks_;
    if (trajectory_.kind != TaskRequest::kNoTrajectory && !trajectory_.pending) {
      x.trajectory = static_cast<std::int8_t>(trajectory_.kind);
      x.trajectory_start_seq = trajectory_.start_seq;
      x.trajectory_base_position = trajectory_.base.translation();
      const Eigen::Quaterniond q(trajectory_.base.linear());
      x.trajectory_base_quaternion = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    }
    return x;
  }

  /// One tick: tasks, then every HAND_STATE that arrives until the state window of the
  /// period closes (state_wait_fraction of it) is answered at once; a tick with none
  /// repeats the last command (or sends the safe one). Status and stats at their rates.
  bool tick(const TickTiming& t) noexcept {
    const ThreadAllocationScope counting;
    // Compute time of the tick without the designed wait for a state: overruns are ticks
    // whose compute ran past the period (the loop's own count, deadline_misses, includes
    // the wait).
    tick_compute_ns_ = 0;
    const std::int64_t tasks_start = monotonic_ns();
    realtime_offset_ns_ = realtime_ns() - monotonic_ns();  // for the kernel's stamps
    // 1. Tasks (in order; none is lost while the ring has room).
    TaskRequest task;
    while (input_.tasks().pop(task)) apply_task(task);
    tick_compute_ns_ += monotonic_ns() - tasks_start;

    // 2. Serve the states of this period as they come, until the window closes.
    const std::int64_t window_end = t.deadline_ns + t.skipped * loop_.period_ns() + wait_ns_;
    std::int64_t lateness = t.wakeup_ns - t.deadline_ns;
    int served = 0;
    while (served < kMaxStatesPerTick) {
      bool fresh;
      if (direct_) {
        // Spinning for the first state only; later ones (a sender catching up after a
        // stall sends two in a period) are waited for on the socket.
        fresh = next_state_direct(t, window_end, served == 0);
      } else {
        const std::uint32_t seen = input_.state_signal().value();
        fresh = input_.hand_state().try_read_from_consumer(state_);
        if (!fresh && wait_ns_ > 0 && monotonic_ns() < window_end) {
          input_.state_signal().wait_until(seen, window_end);
          fresh = input_.hand_state().try_read_from_consumer(state_);
        }
      }
      if (!fresh) break;
      if (direct_ && served == 0) lock_phase(t);
      serve(true, lateness);
      lateness = 0;  // a stall is counted once, at the tick's wake-up
      ++served;
      if (wait_ns_ == 0) break;
    }
    if (served == 0) serve(false, lateness);

    // 3. Status and stats at their rates.
    const std::int64_t tail_start = monotonic_ns();
    bool outputs = !direct_ || slips_pushed_;
    slips_pushed_ = false;
    if (t.tick % status_every_ == 0) {
      status_sample_.status = controller_.status();
      status_sample_.mode = watchdog_.stale() ? Mode::kSafe : controller_.mode();
      status_sample_.utime = wall_utime();
      status_sample_.extras = status_extras();
      status_box_.write_from_producer(status_sample_);
      outputs = true;
    }
    if (t.tick % stats_every_ == 0) {
      stats_box_.write_from_producer(make_stats());
      outputs = true;
    }
    if (worker_ && t.tick % prediction_every_ == 0) {
      fill_snapshot(snapshot_);
      worker_->offer_from_rt(snapshot_);
    }
    if (outputs) outputs_.notify();
    const std::int64_t end = monotonic_ns();
    tick_compute_ns_ += end - tail_start;
    if (tick_compute_ns_ > loop_.period_ns()) ++compute_overruns_;
    return end < end_ns_;
  }

  /// Direct I/O: the newest HAND_STATE, read from the socket by this thread. Until
  /// state_spin_us after the deadline (while states come) it busy-polls the socket, so the
  /// state is taken the moment it lands, by a core that did not go idle; after that it
  /// sleeps on the socket (ppoll) until \p window_end. With several states queued (a burst
  /// after a stall) the newest wins and the others are counted as skipped.
  /// @note Real-time safe: no allocation, no locks; non-blocking reads and a bounded ppoll.
  bool next_state_direct(const TickTiming& t, std::int64_t window_end, bool may_spin) noexcept {
    // Spin only while states come and their phase holds: a sender whose states scatter
    // over the period (mean absolute phase error above half the spin) would be missed by
    // the spin as often as caught, for the CPU it costs.
    const bool spin = may_spin && spin_ns_ > 0 &&
                      t.deadline_ns - last_state_ns_ < kSpinWhileStatesWithinNs &&
                      phase_scatter_ns_ < 0.5 * static_cast<double>(spin_ns_);
    if (may_spin) spin ? ++spin_ticks_ : ++sleep_ticks_;
    if (may_spin) wait_kind_ = spin ? kSpun : kSlept;
    const std::int64_t spin_end = t.deadline_ns + spin_ns_;
    // The warm step takes the first part of the spin, once, if the state is not there yet.
    bool warm = spin && warm_pending_;
    while (true) {
      // Everything queued first (bounded): of several states the newest is taken and the
      // others counted as skipped by the box.
      const int got = input_.handle_ready(kMaxMessagesPerDrain);
      if (input_.hand_state().try_read_from_consumer(state_)) {
        last_state_ns_ = monotonic_ns();
        return true;
      }
      if (got > 0) continue;
      if (warm) {
        warm = false;
        warm_step();
        continue;
      }
      const std::int64_t now = monotonic_ns();
      if (now >= window_end) return false;
      if (spin && now < spin_end) {
        ++spin_polls_;
        continue;
      }
      const std::int64_t left = window_end - now;
      timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
      pollfd p{transport_->receive_fd(), POLLIN, 0};
      ppoll(&p, 1, &ts, nullptr);
    }
  }

  /// daemon.warm_step: the shadow controller steps on the last state the real one stepped
  /// (once per state; its command and slip events discarded), in the real one's mode, so
  /// the code, the shared hand model and the TLB the real step needs are warm when the
  /// state lands: a sleep of the loop lets other tasks evict them (BM_StepAfterSleep).
  /// @note Real-time safe: GraspController::step() (no allocation, no locks, no I/O).
  void warm_step() noexcept {
    warm_pending_ = false;
    const Mode mode = controller_.mode();
    if (mode == Mode::kSafe || shadow_->mode() == Mode::kSafe) return;
    shadow_->set_mode(mode);
    const std::int64_t start = monotonic_ns();
    (void)shadow_->step(warm_state_, warm_object_, warm_time_);
    shadow_->clear_slip_events();
    warm_us_.add(static_cast<double>(monotonic_ns() - start) * 1e-3);
    ++warm_steps_;
    wait_kind_ = kWarmed;
  }

  /// Direct I/O: nudge the deadlines so that states land state_lead_us after them (the
  /// sender's clock and ours both tick at the rate, so the phase holds between stalls).
  /// The error is the kernel's receive time of the tick's first state against deadline +
  /// lead, taken modulo the period. A median tracker: each state moves the deadlines
  /// kPhaseStepNs towards it, so the sender's late outliers (a Python simulator's
  /// wake-ups) do not drag the phase; after a silence of the sender the phase is taken
  /// at once from the first state.
  void lock_phase(const TickTiming& t) noexcept {
    if (state_.kernel_realtime_ns == 0) return;
    const std::int64_t period = loop_.period_ns();
    std::int64_t err =
        (state_.kernel_realtime_ns - realtime_offset_ns_ - t.deadline_ns - lead_ns_) % period;
    if (err >= period / 2) err -= period;
    if (err < -period / 2) err += period;
    phase_error_.add(static_cast<double>(err + period / 2) * 1e-3);
    phase_scatter_ns_ += (std::fabs(static_cast<double>(err)) - phase_scatter_ns_) / 16.0;
    if (t.deadline_ns - phase_locked_ns_ > kSpinWhileStatesWithinNs) {
      loop_.shift_deadlines(err);  // (re)acquire
      ++phase_acquisitions_;
    } else {
      loop_.shift_deadlines(err > 0 ? kPhaseStepNs : -kPhaseStepNs);
    }
    phase_locked_ns_ = t.deadline_ns;
  }

  /// Whether this fresh state is one of the plant's first, before any OBJECT_STATE, in a
  /// mode that reads the object, within first_object_wait_states_ states without one.
  bool awaits_first_object() const noexcept {
    return !have_object_ && mode_needs_object(controller_.mode()) &&
           first_object_waits_ < first_object_wait_states_;
  }

  /// Watchdog, then the command for a fresh state (step), or the safe or repeated one.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  void serve(bool fresh, std::int64_t lateness_ns) noexcept {
    const std::int64_t start = monotonic_ns();
    if (input_.object_state().try_read_from_consumer(object_)) have_object_ = true;

    // Ride-through (watchdog.ride_through, 150 ms): a late state is met as a hand driver
    // meets a late packet, by holding the last command, not by dropping the grip to the
    // pretension. Only a command stepped from a valid state in a mode that holds the object
    // (HOLD, MANIPULATE, HYBRID) and passed the last line below is held: it is safe and
    // bounded already (DESIGN.md: bad numbers never reach the actuators). The window is
    // bounded by the config (timeout + ride_through <= resume_within, <= 0.5 s) and counts
    // from the last valid state only, so no input can stretch it; past it, SAFE.
    const Watchdog::Action action = watchdog_.update(start, lateness_ns, fresh, may_ride_);
    if (action == Watchdog::Action::kTrip) {
      interrupted_mode_ = controller_.mode();
    } else if (action == Watchdog::Action::kIdle) {
      if (controller_.mode() != Mode::kSafe) controller_.set_mode(Mode::kIdle);
    }

    HandCommand cmd;
    if (watchdog_.stale()) {
      cmd = safe_;
      cmd.state_seq = last_state_seq_;
      may_ride_ = false;
    } else if (fresh && awaits_first_object()) {
      // The plant's first states, before its first OBJECT_STATE (the simulator sends a
      // tick's HAND_STATE, then its OBJECT_STATE, and the loop may step between the two):
      // a mode that reads the object (CLOSE, ...) is not stepped on an object not yet
      // received, which its input check would refuse (one SAFE tick and one refusal at
      // every start, measured). The hand gets IDLE's command (the pretension, the same
      // tensions as IDLE's step) and the task stands, to begin at the first state with an
      // object. Bounded (first_object_wait_states_): a tracker that sends nothing is
      // refused by the controller, as before.
      cmd = safe_;
      cmd.mode = Mode::kIdle;
      cmd.state_seq = state_.message.state.seq;
      last_state_seq_ = cmd.state_seq;
      ++first_object_waits_;
      may_ride_ = false;
    } else if (fresh) {
      HandState s = state_.message.state;
      s.time = static_cast<double>(state_.received_ns - t0_ns_) * 1e-9;
      ObjectState o = object_.message.object;
      if (!have_object_) o.valid = false;
      o.time = static_cast<double>(object_.received_ns - t0_ns_) * 1e-9;
      const double now = static_cast<double>(start - t0_ns_) * 1e-9;
      // From the kernel's receive time when known (direct I/O), else from the handler's.
      const std::int64_t age = state_.kernel_realtime_ns > 0
                                   ? start + realtime_offset_ns_ - state_.kernel_realtime_ns
                                   : start - state_.received_ns;
      state_age_.add(static_cast<double>(age) * 1e-3);
      trajectory_reference(state_.message, o);
      cmd = controller_.step(s, o, now);
      if (shadow_) {
        warm_state_ = s;
        warm_object_ = o;
        warm_time_ = now;
        warm_pending_ = true;
      }
      may_ride_ = cmd.mode == Mode::kHold || cmd.mode == Mode::kManipulate || cmd.mode == Mode::kHybrid;
      if (controller_.status().allocation_saturated) ++saturated_ticks_;
      cmd.state_seq = s.seq;
      last_state_seq_ = s.seq;
      if (config_.daemon.hold_after_close && controller_.mode() == Mode::kClose &&
          controller_.status().closing_done) {
        controller_.set_mode(Mode::kHold);  // from the next step
        ++auto_holds_;
      }
      ++steps_;
      const SlipReflex& slip = controller_.slip_reflex();
      for (int i = 0; i < slip.num_events(); ++i) {
        slips_.push(SlipSample{slip.event(i), wall_utime()});
        slips_pushed_ = true;
      }
      controller_.clear_slip_events();
    } else if (watchdog_.state() == Watchdog::State::kEstop) {
      // ESTOP (or mode SAFE) acts at once, not at the next state: a ride-through would
      // otherwise repeat the last HOLD command for up to its window.
      cmd = safe_;
      cmd.state_seq = last_state_seq_;
      may_ride_ = false;
    } else {
      cmd = last_command_;  // no new state in this period: repeat
      ++repeats_;
    }
    // Last line of defence: nothing non-finite or outside the tendon limits leaves.
    if (!cmd.tension.allFinite() ||
        (cmd.tension.array() < hand_.tension_min().array() - 1e-9).any() ||
        (cmd.tension.array() > hand_.tension_max().array() + 1e-9).any()) {
      const std::int64_t seq = cmd.state_seq;
      cmd = safe_;
      cmd.state_seq = seq;
      ++limit_violations_;
      may_ride_ = false;
    }
    last_command_ = cmd;
    cmd.seq = ++command_seq_;
    const std::int64_t ready = monotonic_ns();
    cmd.time = static_cast<double>(ready - t0_ns_) * 1e-9;
    if (fresh) {
      compute_.add(static_cast<double>(ready - start) * 1e-3);  // step()'s ticks only
      // By how the tick waited for its state (slept on the socket, spun, spun after the
      // warm step): what the wait does to the step. Direct I/O only.
      if (direct_) compute_by_wait_[wait_kind_].add(static_cast<double>(ready - start) * 1e-3);
    }
    if (direct_) {
      // Sent from here: no publisher thread to wake. A full socket buffer drops this one
      // command (counted); the next tick sends the next.
      const auto& b = loop_encoder_.hand_command(cmd, wall_utime());
      if (transport_->publish_now(config_.daemon.outputs.hand_command, b.data(), b.size()) != 0) {
        ++publish_errors_;
      }
      const std::int64_t sent = monotonic_ns();
      publish_delay_.add(static_cast<double>(sent - ready) * 1e-3);
      if (fresh && state_.kernel_realtime_ns > 0) {
        in_daemon_.add(static_cast<double>(sent + realtime_offset_ns_ - state_.kernel_realtime_ns) * 1e-3);
      }
    } else {
      commands_.push(cmd);
      outputs_.notify();
    }
    tick_compute_ns_ += monotonic_ns() - start;
  }

  /// The grasp of this tick for the analysis thread: the fingers the tracker has in contact
  /// (the controller's points, inward normals and the estimated force along the normal),
  /// the object's centre of mass (OBJECT_STATE: the object frame's origin is its COM,
  /// ObjectModel) and its weight (the object model's mass, the controller's gravity).
  /// @note Real-time safe: fixed-size copies only.
  void fill_snapshot(slip::GraspSnapshot& s) const noexcept {
    const ControllerStatus& st = controller_.status();
    s.state_seq = last_state_seq_;
    s.utime = status_sample_.utime;
    s.mode = static_cast<std::int8_t>(watchdog_.stale() ? Mode::kSafe : controller_.mode());
    s.grip = st.grip;
    s.num_contacts = 0;
    if (have_object_) {
      for (int f = 0; f < kNumFingers; ++f) {
        const ContactStatus& c = st.contacts[static_cast<std::size_t>(f)];
        if (!c.in_contact) continue;
        const auto k = static_cast<std::size_t>(s.num_contacts++);
        s.finger[k] = f;
        s.point[k] = c.point;
        s.inward_normal[k] = c.normal;
        s.normal_force[k] = c.force.dot(c.normal);
      }
    }
    s.com = object_.message.object.position;
    s.mass = controller_.object().mass;
    s.gravity = controller_.data().model.gravity_vector;
  }

  /// The analysis thread's callback: encode (its own encoder) and hand the bytes to the
  /// publisher. Not real-time (the analysis thread).
  void encode_prediction(const slip::GraspSnapshot& snap, const slip::GraspPrediction& p,
                         double analysis_us) {
    PredictionCounters n;
    n.analysed = worker_->analysed();
    n.failed = worker_->failed();
    n.no_grasp = worker_->no_grasp();
    n.analysis_us = analysis_us;
    const auto& b = prediction_encoder_.predicted_constraint_state(
        snap, p, config_.daemon.constraint_state.analysis, wall_utime(), n);
    if (b.size() > encoded_prediction_.bytes.size()) {
      ++predictions_too_large_;
      return;
    }
    encoded_prediction_.size = b.size();
    std::copy(b.begin(), b.end(), encoded_prediction_.bytes.begin());
    prediction_box_.write_from_producer(encoded_prediction_);
    outputs_.notify();
  }

  ControllerStatsSample make_stats() const noexcept {
    ControllerStatsSample s;
    const LoopStats& ls = loop_.stats();
    s.utime = wall_utime();
    s.ticks = ls.ticks + 1;
    s.overruns = compute_overruns_;
    s.deadline_misses = ls.overruns;
    s.late_ticks = ls.late_ticks;
    s.host_stalls = watchdog_.host_stalls();
    s.compute_p50_us = compute_.percentile(0.5);
    s.compute_p99_us = compute_.percentile(0.99);
    s.compute_max_us = compute_.max();
    s.wakeup_p50_us = ls.wakeup.percentile(0.5);
    s.wakeup_p99_us = ls.wakeup.percentile(0.99);
    s.wakeup_max_us = ls.wakeup.max();
    const InputCounters& c = input_.counters();
    s.rejected_malformed = c.malformed.load();
    s.rejected_bad_size = c.bad_size.load();
    s.rejected_non_finite = c.non_finite.load();
    s.rejected_out_of_range = c.out_of_range.load();
    s.rejected_out_of_order = c.out_of_order.load();
    s.rejected_by_controller = controller_.status().rejected_inputs;
    s.limit_violations = limit_violations_;
    s.rejected_inputs = c.rejected() + s.rejected_by_controller + s.limit_violations;
    s.tasks_dropped = c.tasks_dropped.load();
    if (const UdpmCounters* u = transport_->udpm_counters()) s.rejected_datagrams = u->refused();
    s.skipped_states = input_.skipped_states();
    s.watchdog_state = static_cast<std::int8_t>(watchdog_.state());
    s.watchdog_trips = watchdog_.trips();
    s.ride_throughs = watchdog_.ride_throughs();
    s.ride_through_max_us = watchdog_.ride_through_max() * 1e6;
    s.realtime_missing = realtime_missing_.load();
    return s;
  }

  // ------------------------------------------------------------- the publisher thread
  void run_publisher() {
    HandCommand cmd;
    StatusSample status;
    SlipSample slip;
    ControllerStatsSample stats;
    const auto& ch = config_.daemon.outputs;
    while (true) {
      const std::uint32_t seen = outputs_.value();
      bool any = false;
      while (commands_.pop(cmd)) {
        const auto& b = encoder_.hand_command(cmd, wall_utime());
        if (transport_->publish(ch.hand_command, b.data(), b.size()) != 0) ++publish_errors_;
        publish_delay_.add(static_cast<double>(monotonic_ns() - cmd_ready_ns(cmd)) * 1e-3);
        any = true;
      }
      if (status_box_.try_read_from_consumer(status)) {
        const auto& b = encoder_.grasp_status(status.status, status.mode, status.utime, status.extras);
        transport_->publish(ch.grasp_status, b.data(), b.size());
      }
      while (slips_.pop(slip)) {
        const auto& b = encoder_.slip_event(slip.event, slip.utime);
        transport_->publish(ch.slip_event, b.data(), b.size());
      }
      if (prediction_box_.try_read_from_consumer(prediction_out_)) {
        if (transport_->publish(config_.daemon.constraint_state.channel, prediction_out_.bytes.data(),
                                prediction_out_.size) == 0) {
          ++predictions_published_;
        } else {
          ++prediction_publish_errors_;
        }
      }
      if (stats_box_.try_read_from_consumer(stats)) {
        last_stats_ = stats;
        const auto& b = encoder_.controller_stats(stats);
        transport_->publish(ch.controller_stats, b.data(), b.size());
      }
      if (publisher_stop_.load() && !any) break;
      outputs_.wait_until(seen, monotonic_ns() + 20'000'000);
    }
  }

  double lead_us() const { return static_cast<double>(lead_ns_) * 1e-3; }
  double half_period_us() const { return static_cast<double>(loop_.period_ns()) * 0.5e-3; }

  std::int64_t cmd_ready_ns(const HandCommand& c) const {
    return t0_ns_ + static_cast<std::int64_t>(c.time * 1e9);
  }

  // ----------------------------------------------------------------------- shut-down
  void finish() {
    const auto& ch = config_.daemon.outputs;
    HandCommand cmd = safe_;
    cmd.state_seq = last_state_seq_;
    cmd.seq = ++command_seq_;
    const auto& b = encoder_.hand_command(cmd, wall_utime());
    transport_->publish(ch.hand_command, b.data(), b.size());
    const ControllerStatsSample s = make_stats();
    const auto& sb = encoder_.controller_stats(s);
    transport_->publish(ch.controller_stats, sb.data(), sb.size());
    const auto& c = input_.counters();
    std::fprintf(stderr,
                 "[dexhand-daemon] stopped: %lld ticks (%lld controller steps, %lld repeated "
                 "commands), %lld overruns (compute past the period), %lld deadline misses "
                 "(state wait included), %lld late ticks, %lld skipped deadlines, %lld host "
                 "stalls\n"
                 "  compute p50 %.1f us, p99 %.1f us, max %.1f us; wake-up p50 %.1f us, p99 %.1f "
                 "us, max %.1f us\n"
                 "  inputs: %lld states, %lld objects, %lld tasks; rejected %lld (malformed %lld, "
                 "bad size %lld, non-finite %lld, out of range %lld, out of order %lld (seq jumps "
                 "%lld); by the controller %lld); skipped states %lld; source restarts %lld (refused %lld); "
                 "awaiting the first object %lld (IDLE's command, not stepped)\n"
                 "  watchdog: %lld trips, %lld resumes, %lld ride-throughs (longest gap %.1f ms), state %d; estops %lld; CLOSE -> HOLD %lld; "
                 "commands dropped %lld; tasks dropped %lld; limit violations %lld; publish "
                 "errors %lld\n",
                 static_cast<long long>(s.ticks), static_cast<long long>(steps_),
                 static_cast<long long>(repeats_), static_cast<long long>(s.overruns),
                 static_cast<long long>(s.deadline_misses), static_cast<long long>(s.late_ticks),
                 static_cast<long long>(loop_.stats().skipped),
                 static_cast<long long>(s.host_stalls), s.compute_p50_us, s.compute_p99_us,
                 s.compute_max_us, s.wakeup_p50_us, s.wakeup_p99_us, s.wakeup_max_us,
                 static_cast<long long>(c.hand_states.load()),
                 static_cast<long long>(c.object_states.load()),
                 static_cast<long long>(c.tasks.load()), static_cast<long long>(s.rejected_inputs),
                 static_cast<long long>(c.malformed.load()),
                 static_cast<long long>(c.bad_size.load()),
                 static_cast<long long>(c.non_finite.load()),
                 static_cast<long long>(c.out_of_range.load()),
                 static_cast<long long>(c.out_of_order.load()),
                 static_cast<long long>(c.seq_jumps.load()),
                 static_cast<long long>(controller_.status().rejected_inputs),
                 static_cast<long long>(s.skipped_states),
                 static_cast<long long>(c.source_restarts.load()),
                 static_cast<long long>(c.restarts_refused.load()),
                 static_cast<long long>(first_object_waits_),
                 static_cast<long long>(watchdog_.trips()),
                 static_cast<long long>(watchdog_.resumes()),
                 static_cast<long long>(watchdog_.ride_throughs()), watchdog_.ride_through_max() * 1e3,
                 static_cast<int>(s.watchdog_state),
                 static_cast<long long>(estops_), static_cast<long long>(auto_holds_),
                 static_cast<long long>(commands_.dropped()),
                 static_cast<long long>(s.tasks_dropped),
                 static_cast<long long>(limit_violations_),
                 static_cast<long long>(publish_errors_.load()));
  if (worker_) {
    std::fprintf(stderr,
                 "  constraint state: %lld analyses published (%lld analysed, %lld failed, %lld "
                 "without a grasp; %lld publish errors, %lld too large), %lld snapshots "
                 "replaced unanalysed; analysis p50 %.0f us, p99 %.0f us, max %.0f us\n",
                 static_cast<long long>(predictions_published_.load()),
                 static_cast<long long>(worker_->analysed()),
                 static_cast<long long>(worker_->failed()),
                 static_cast<long long>(worker_->no_grasp()),
                 static_cast<long long>(prediction_publish_errors_.load()),
                 static_cast<long long>(predictions_too_large_.load()),
                 static_cast<long long>(worker_->overwritten()), worker_->analysis_us(0.5),
                 worker_->analysis_us(0.99), worker_->analysis_us(1.0));
  } else {
    std::fprintf(stderr, "  constraint state: off (daemon.constraint_state.enable)\n");
  }
  if (const UdpmCounters* u = transport_->udpm_counters()) {
    std::fprintf(stderr,
                 "  udpm: %lld datagrams, %lld messages, %lld unsubscribed; refused %lld (bad "
                 "header %lld, bad channel %lld, too large %lld, bad fragment %lld), %lld "
                 "incomplete evicted; own datagrams %s; %lld published through LCM\n",
                 static_cast<long long>(u->datagrams.load()),
                 static_cast<long long>(u->messages.load()),
                 static_cast<long long>(u->unsubscribed.load()),
                 static_cast<long long>(u->refused()),
                 static_cast<long long>(u->bad_header.load()),
                 static_cast<long long>(u->bad_channel.load()),
                 static_cast<long long>(u->too_large.load()),
                 static_cast<long long>(u->bad_fragment.load()),
                 static_cast<long long>(u->evicted.load()),
                 own_filter_why_not_.empty() ? "filtered by the kernel" : "not filtered",
                 static_cast<long long>(transport_->publish_fallbacks()));
  }
  std::fprintf(stderr,
               "  state age at step p50 %.1f us, p99 %.1f us, max %.1f us; command publish delay "
               "p50 %.1f us, p99 %.1f us, max %.1f us; allocations in ticks: %ld\n",
               state_age_.percentile(0.5), state_age_.percentile(0.99), state_age_.max(),
               publish_delay_.percentile(0.5), publish_delay_.percentile(0.99),
               publish_delay_.max(), counted_allocations());
  {
    // Where each late tick's time went (bench_daemon.py matches them with the bare loop's).
    const LoopStats& ls = loop_.stats();
    const std::int64_t n = std::min<std::int64_t>(ls.late_ticks, LoopStats::kLateLog);
    std::fprintf(stderr, "  late ticks (deadline ns, woke us after it, previous tick ended us after it, cpu):");
    for (std::int64_t i = ls.late_ticks - n; i < ls.late_ticks; ++i) {
      const LateTick& l = ls.late_log[static_cast<std::size_t>(i % LoopStats::kLateLog)];
      std::fprintf(stderr, " %lld,%.0f,%.0f,%d", static_cast<long long>(l.deadline_ns),
                   static_cast<double>(l.wakeup_ns - l.deadline_ns) * 1e-3,
                   static_cast<double>(l.previous_end_ns - l.deadline_ns) * 1e-3, l.cpu);
    }
    std::fprintf(stderr, "\n");
  }
  if (direct_) {
    std::fprintf(stderr,
                 "  direct I/O: state received -> command sent p50 %.1f us, p99 %.1f us; state "
                 "arrival after the deadline p1 %.0f us, p50 %.0f us, p99 %.0f "
                 "us (lead %.0f us, spin to %.0f us); %lld phase acquisitions; %.1f spin polls "
                 "per tick; spun in %lld ticks, slept in %lld (phase scatter %.0f us); realtime "
                 "missing %d; warm steps %lld (p50 %.1f us, p99 %.1f us); compute p50 in ticks that "
                 "slept %.1f us (%lld), spun %.1f us (%lld), spun after a warm step %.1f us (%lld)\n",
                 in_daemon_.percentile(0.5), in_daemon_.percentile(0.99),
                 phase_error_.percentile(0.01) - half_period_us() + lead_us(),
                 phase_error_.percentile(0.5) - half_period_us() + lead_us(),
                 phase_error_.percentile(0.99) - half_period_us() + lead_us(), lead_us(),
                 static_cast<double>(spin_ns_) * 1e-3, static_cast<long long>(phase_acquisitions_),
                 static_cast<double>(spin_polls_) / static_cast<double>(std::max<std::int64_t>(1, s.ticks)),
                 static_cast<long long>(spin_ticks_), static_cast<long long>(sleep_ticks_),
                 phase_scatter_ns_ * 1e-3,
                 realtime_missing_.load(), static_cast<long long>(warm_steps_),
                 warm_us_.percentile(0.5), warm_us_.percentile(0.99),
                 compute_by_wait_[kSlept].percentile(0.5), static_cast<long long>(compute_by_wait_[kSlept].count()),
                 compute_by_wait_[kSpun].percentile(0.5), static_cast<long long>(compute_by_wait_[kSpun].count()),
                 compute_by_wait_[kWarmed].percentile(0.5), static_cast<long long>(compute_by_wait_[kWarmed].count()));
  }
  }

  const HandModel& hand_;
  DaemonConfig config_;
  GraspController controller_;
  std::unique_ptr<MessageTransport> transport_;
  InputBridge input_;
  Watchdog watchdog_;
  PeriodicLoop loop_;
  MessageEncoder encoder_;  // publisher thread (and finish() after it stopped)
  MessageEncoder loop_encoder_;  // the loop's HAND_COMMAND (direct I/O)

  // Direct I/O and the phase lock.
  static constexpr int kMaxMessagesPerDrain = 64;
  static constexpr std::int64_t kSpinWhileStatesWithinNs = 20'000'000;  // no spin without a hand
  static constexpr std::int64_t kPhaseStepNs = 2'000;
  bool direct_ = false;
  int loop_cpu_ = -1, io_cpu_ = -1;
  std::int64_t lead_ns_ = 0, spin_ns_ = 0, last_state_ns_ = INT64_MIN / 2;
  std::int64_t realtime_offset_ns_ = 0;  // CLOCK_REALTIME - CLOCK_MONOTONIC, each tick
  std::int64_t phase_locked_ns_ = INT64_MIN / 2, phase_acquisitions_ = 0;
  std::int64_t spin_polls_ = 0, spin_ticks_ = 0, sleep_ticks_ = 0;
  double phase_scatter_ns_ = 0.0;  // low-passed |phase error|
  bool slips_pushed_ = false;
  LatencyHistogram phase_error_;  // state's arrival - (deadline + lead) + period / 2 (us)
  // daemon.warm_step: the shadow controller and the last state the real one stepped.
  std::unique_ptr<GraspController> shadow_;
  HandState warm_state_;
  ObjectState warm_object_;
  double warm_time_ = 0.0;
  bool warm_pending_ = false;
  std::int64_t warm_steps_ = 0;
  LatencyHistogram warm_us_;
  enum WaitKind { kSlept = 0, kSpun = 1, kWarmed = 2 };
  int wait_kind_ = kSlept;  // how this tick waited for its first state
  std::array<LatencyHistogram, 3> compute_by_wait_;  // compute (us) by WaitKind
  std::atomic<std::int32_t> realtime_missing_{0};
  std::string own_filter_why_not_;  // "" when the kernel drops our own datagrams

  // Loop-thread state.
  std::int64_t t0_ns_ = 0, end_ns_ = INT64_MAX, wait_ns_ = 0;
  std::int64_t status_every_ = 10, stats_every_ = 100;
  StampedHandState state_;
  StampedObjectState object_;
  bool have_object_ = false;
  // States answered with IDLE's command while awaiting the first OBJECT_STATE (see
  // serve), and their bound: the states of the controller's stale_after (20 at 1 kHz),
  // past which an object would be refused as stale anyway.
  std::int64_t first_object_waits_ = 0, first_object_wait_states_ = 1;
  HandCommand safe_, last_command_;
  bool may_ride_ = false;  // last_command_ may be held through a gap (see serve)
  std::int64_t command_seq_ = 0, last_state_seq_ = -1;
  std::int64_t steps_ = 0, repeats_ = 0, auto_holds_ = 0, limit_violations_ = 0, estops_ = 0;
  std::int64_t tick_compute_ns_ = 0, compute_overruns_ = 0;
  Mode interrupted_mode_ = Mode::kIdle;
  TaskTrajectory trajectory_;
  std::int64_t last_task_id_ = 0, saturated_ticks_ = 0;
  std::int8_t last_task_result_ = 0;
  LatencyHistogram compute_;
  LatencyHistogram state_age_;  // receive -> step start (us)
  LatencyHistogram publish_delay_;  // command ready -> published (us), publisher thread
  LatencyHistogram in_daemon_;  // direct I/O: kernel receive of the state -> command sent (us)
  StatusSample status_sample_;

  // Loop -> publisher.
  SpscRing<HandCommand, 256> commands_;
  SpscRing<SlipSample, 64> slips_;
  LatestValue<StatusSample> status_box_;
  LatestValue<ControllerStatsSample> stats_box_;
  WakeupSignal outputs_;
  ControllerStatsSample last_stats_;
  std::atomic<std::int64_t> publish_errors_{0};

  // Loop -> analysis thread -> publisher (daemon.constraint_state).
  struct EncodedPrediction {
    std::size_t size = 0;
    std::array<std::uint8_t, 4096> bytes{};
  };
  std::int64_t prediction_every_ = 50;
  slip::GraspSnapshot snapshot_;          // the loop's
  MessageEncoder prediction_encoder_;     // the analysis thread's
  EncodedPrediction encoded_prediction_;  // the analysis thread's
  EncodedPrediction prediction_out_;      // the publisher's
  LatestValue<EncodedPrediction> prediction_box_;
  std::atomic<std::int64_t> predictions_published_{0}, prediction_publish_errors_{0},
      predictions_too_large_{0};
  // Last: destroyed first, so its thread stops before what its callback uses goes.
  std::unique_ptr<ConstraintStateWorker> worker_;

  std::atomic<bool> loop_done_{false};
  std::atomic<bool> publisher_stop_{false};
};

}  // namespace

int main(int argc, char** argv) {
  const bool guard_active = allocation_counting_active();
  // SIGINT / SIGTERM from the start: one during start-up stops the daemon right after it
  // (a last safe command, the final stats, exit 0) instead of killing it.
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  Options opt;
  std::unique_ptr<HandModel> hand;
  std::unique_ptr<Daemon> daemon;
  try {
    opt = parse_options(argc, argv);
    hand = std::make_unique<HandModel>(HandModel::from_urdf(opt.urdf));
    DaemonConfig config = load_daemon_config(opt.config, *hand);
    if (!opt.lcm_url.empty()) {
      check_lcm_url(opt.lcm_url);
      config.daemon.lcm_url = opt.lcm_url;
    }
    if (opt.rate) set_daemon_rate(config, *opt.rate, *hand);
    resolve_cpus(config.daemon);
    // Warn when the kernel caps the receive buffer below what is asked.
    std::ifstream rmem("/proc/sys/net/core/rmem_max");
    long rmem_max = 0;
    if (rmem >> rmem_max && rmem_max < config.daemon.receive_buffer_bytes &&
        config.daemon.lcm_url.rfind("udpm://", 0) == 0) {
      std::fprintf(stderr,
                   "[dexhand-daemon] warning: net.core.rmem_max = %ld caps the %d-byte LCM "
                   "receive buffer (scripts/bootstrap raises it); bursts after a stall may be "
                   "lost\n",
                   rmem_max, config.daemon.receive_buffer_bytes);
    }
    // Block SIGINT / SIGTERM for the threads to come (Daemon::run unblocks its own).
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    daemon = std::make_unique<Daemon>(*hand, config);
    // This thread (the receiving one without direct I/O) runs SCHED_FIFO just below the
    // loop, on the I/O CPU; after the Daemon chose the loop's CPU from the process's set.
    // (LCM only publishes: it has no reader thread to inherit this.)
    daemon->add_missing(realtime_io_thread("receive", config.daemon.realtime_priority - 1,
                                           io_cpu_of(config.daemon)));
    std::fprintf(stderr,
                 "[dexhand-daemon] %s at %.0f Hz on %s; watchdog %.0f ms (ride through %.0f ms, "
                 "resume within %.0f ms); object %s\n",
                 opt.config.c_str(), config.daemon.rate_hz, daemon->url().c_str(),
                 config.daemon.watchdog.timeout * 1e3, config.daemon.watchdog.ride_through * 1e3,
                 config.daemon.watchdog.resume_within * 1e3,
                 config.controller.object.c_str());
    if (!guard_active) {
      std::fprintf(stderr, "[dexhand-daemon] warning: the allocation guard is not active; "
                   "'allocations in ticks' will read 0 regardless\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dexhand-daemon: error: %s\n", e.what());
    return 2;
  }
  return daemon->run(opt.duration);
}
