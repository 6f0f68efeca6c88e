#include "dexhand/sim/lcm_hand_host.hpp"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <stdexcept>

#include "dexhand/io/lcm_codec.hpp"
#include "dexhand/io/udpm_receiver.hpp"
#include "dexhand/rt/periodic_loop.hpp"
#include "dexhand/rt/realtime_host.hpp"
#include "dexhand/sim/physics_tick.hpp"

namespace dexhand::sim {

namespace {

constexpr std::int64_t kCatchUpLimitNs = 50'000'000;  // a longer stall is not caught up

// The signal that stopped run() (SIGINT / SIGTERM while it runs with handle_signals).
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signo) { g_stop_signal = signo; }

// SIGINT and SIGTERM stop run() while it lives; the handlers before it come back after.
class StopSignals {
 public:
  explicit StopSignals(bool on) : on_(on) {
    if (!on_) return;
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: the sleep returns EINTR and the loop looks at the flag
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    if (!on_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  bool on_;
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

// The real-time levers, asked for by acquire_realtime(), undone when destroyed.
struct LcmHandHost::Levers {
  Levers(int priority, bool lock, int cpu, std::string& missing_text, std::int32_t& missing) {
    missing_text.clear();
    missing = 0;
    auto note = [&](const std::string& what, std::int32_t bit) {
      if (what.empty()) return;
      missing_text += (missing_text.empty() ? "" : ", ") + what;
      missing |= bit;
    };
    if (priority > 0) {
      had_sched_ = pthread_getschedparam(pthread_self(), &old_policy_, &old_param_) == 0;
      const std::string fifo = request_fifo(priority);
      fifo_ = fifo.empty();
      note(fifo, kMissingLoopFifo);
      old_slack_ = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
      const std::string slack = request_timer_slack();
      slack_ = slack.empty() && old_slack_ > 0;
      note(slack, kMissingTimerSlack);
    }
    if (lock) {
      const std::string m = lock_memory();
      locked_ = m.empty();
      note(m, kMissingMemoryLock);
    }
    if (cpu != -2) {
      const int c = choose_cpu(cpu, false);
      had_affinity_ = pthread_getaffinity_np(pthread_self(), sizeof(old_set_), &old_set_) == 0;
      const std::string err = c < 0 ? "CPU " + std::to_string(cpu) + " is not allowed (allowed: " + allowed_cpus() + ")"
                                    : pin_this_thread(c);
      note(err.empty() ? "" : "CPU pin (" + err + ")", kMissingLoopPinning);
    }
  }
  ~Levers() {
    if (had_affinity_) pthread_setaffinity_np(pthread_self(), sizeof(old_set_), &old_set_);
    if (locked_) munlockall();
    if (slack_) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(old_slack_), 0, 0, 0);
    if (fifo_ && had_sched_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  }
  Levers(const Levers&) = delete;
  Levers& operator=(const Levers&) = delete;

  bool had_sched_ = false, fifo_ = false, slack_ = false, locked_ = false, had_affinity_ = false;
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  long old_slack_ = 0;
  cpu_set_t old_set_{};
};

namespace {

void sleep_until(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1'000'000'000;
  ts.tv_nsec = deadline_ns % 1'000'000'000;
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);  // EINTR: the caller looks at its flags
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("LcmHandHost: ") + what);
}

}  // namespace

bool placer_releases(Mode mode) noexcept {
  return mode == Mode::kHold || mode == Mode::kManipulate || mode == Mode::kHybrid;
}

LcmHandHost::LcmHandHost(const PybulletPhysics& physics, SimulatedHand& plant, const LcmHandHostOptions& options)
    : physics_(physics), plant_(plant), options_(options), contacts_(kMaxPhysicsContacts), rng_(options.seed) {
  const LcmHandHostOptions& o = options_;
  require(o.dt > 0.0 && std::isfinite(o.dt), "dt must be a positive number of seconds");
  require(o.substeps >= 1, "substeps must be >= 1");
  require(o.command_timeout_s > 0.0 && std::isfinite(o.command_timeout_s),
          "command_timeout_s must be a positive number of seconds");
  require(o.fallback_tension.allFinite() && (o.fallback_tension.array() >= 0.0).all(),
          "fallback_tension must be finite tensions >= 0 N");
  require(o.noise_block >= 1, "noise_block must be >= 1 tick");
  require(o.drain_every >= 1, "drain_every must be >= 1 tick");
  require(o.max_datagrams_per_tick >= 1, "max_datagrams_per_tick must be >= 1");
  require(o.port >= 1 && o.port <= 65535, "port must be in [1, 65535]");
  require(o.realtime_priority >= 0 && o.realtime_priority <= 99, "realtime_priority must be in [0, 99]");
  require(o.cpu >= -2, "cpu must be a CPU number, -1 (the first allowed) or -2 (no pin)");
  for (const WrenchProfile& d : o.disturbances) d.check();

  const SensorParams& sp = plant_.sensor_params();
  noise_joint_.setZero(o.noise_block, sp.joint_draws());
  noise_tension_.setZero(o.noise_block, sp.tension_draws());
  noise_mocap_.setZero(o.noise_block, sp.mocap_draws());
  plant_.reserve(static_cast<std::size_t>(o.drain_every) + 1);
  require(o.placer_constraint >= -1, "placer_constraint must be a constraint id or -1");
  require(o.placer_constraint < 0 || physics_.object() >= 0, "a placer needs an object");
  placer_ = o.placer_constraint;
  if (o.pin_object && physics_.object() >= 0) {
    Eigen::Vector3d v, w;
    physics_.base_state(physics_.object(), pin_position_, pin_orientation_, v, w);
    pinned_ = true;
  }
  encoder_ = std::make_unique<MessageEncoder>();
  sender_ = std::make_unique<UdpmSender>(o.group, o.port);
  receiver_ = std::make_unique<UdpmReceiver>(o.group, o.port);
  receiver_->subscribe("HAND_COMMAND", [this](const void* data, std::size_t size) { on_command(data, size); });
  // Not our own HAND_STATE and OBJECT_STATE back (multicast loop). Without the filter
  // (refused by the kernel) they are read and counted as unsubscribed, as before.
  own_filtered_ = receiver_->ignore_source_port(sender_->local_port()) == 0;
}

LcmHandHost::~LcmHandHost() = default;

const std::string& LcmHandHost::acquire_realtime() {
  if (!levers_) {
    levers_ = std::make_unique<Levers>(options_.realtime_priority, options_.lock_memory, options_.cpu,
                                       realtime_missing_text_, realtime_missing_);
  }
  return realtime_missing_text_;
}

void LcmHandHost::release_realtime() { levers_.reset(); }

std::int64_t LcmHandHost::datagrams() const { return receiver_->counters().datagrams.load(); }
std::int64_t LcmHandHost::datagrams_refused() const { return receiver_->counters().refused(); }
std::int64_t LcmHandHost::datagrams_unsubscribed() const { return receiver_->counters().unsubscribed.load(); }

void LcmHandHost::on_command(const void* data, std::size_t size) {
  HandCommandMessage m;
  const DecodeStatus st = decode_hand_command(data, size, m);
  if (st != DecodeStatus::kOk && st != DecodeStatus::kNonFinite) {
    counters_.malformed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // Non-finite entries go on to the plant, which clamps and counts them (as a driver would).
  command_ = m.command.tension;
  command_mode_ = m.command.mode;
  have_command_ = true;
  last_command_ns_ = monotonic_ns();
  counters_.in_fallback.store(false, std::memory_order_relaxed);
  counters_.received.fetch_add(1, std::memory_order_relaxed);
}

void LcmHandHost::refill_noise() {
  for (Eigen::MatrixXd* m : {&noise_joint_, &noise_tension_, &noise_mocap_}) {
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = normal_(rng_);
  }
  plant_.set_noise(noise_joint_, noise_tension_, noise_mocap_);
}

void LcmHandHost::publish(double t) {
  const std::int64_t utime = options_.utime0 + std::llround(t * 1e6);
  const HandState& hs = plant_.hand_state();
  const std::vector<std::uint8_t>& a = encoder_->hand_state(hs, utime);
  if (sender_->send("HAND_STATE", a.data(), a.size()) != 0) counters_.send_errors.fetch_add(1);
  const std::vector<std::uint8_t>& b = encoder_->object_state(plant_.object_state(), hs.seq, utime);
  if (sender_->send("OBJECT_STATE", b.data(), b.size()) != 0) counters_.send_errors.fetch_add(1);
  counters_.sent.fetch_add(1, std::memory_order_relaxed);
}

void LcmHandHost::tick_once(std::int64_t tick) {
  const double t = static_cast<double>(tick) * options_.dt;
  if (plant_.noise_ticks_left() == 0) refill_noise();
  sense_physics(physics_, plant_, tick, t, options_.contacts, contacts_);
  publish(t);
  receiver_->handle_ready(64, options_.max_datagrams_per_tick);
  if (have_command_ && !counters_.in_fallback.load(std::memory_order_relaxed) &&
      static_cast<double>(monotonic_ns() - last_command_ns_) * 1e-9 > options_.command_timeout_s) {
    command_ = options_.fallback_tension;  // commands stopped: the safe tensions
    counters_.in_fallback.store(true, std::memory_order_relaxed);
    counters_.fallbacks.fetch_add(1, std::memory_order_relaxed);
  }
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  if (!options_.disturbances.empty()) sum_wrenches(options_.disturbances, t, options_.wrist_rotation, force, torque);
  const bool fallback = counters_.in_fallback.load(std::memory_order_relaxed);
  if (placer_ >= 0 && have_command_ && !fallback && placer_releases(command_mode_)) {
    physics_.remove_constraint(placer_);  // the grasp is made: the object is the fingers' alone
    placer_ = -1;
    counters_.placer_released_tick.store(tick, std::memory_order_relaxed);
  }
  // The command's mode goes in the recording (-1: the fall-back's pretension, no command).
  const int mode = have_command_ && !fallback ? static_cast<int>(command_mode_) : -1;
  const JointVector& tau = plant_.actuate(have_command_ ? &command_ : nullptr, mode, -1, force, torque);
  step_physics(physics_, tau, !options_.disturbances.empty(), force, torque, options_.substeps);
  if (pinned_) {
    physics_.reset_base(physics_.object(), pin_position_, pin_orientation_);
    if (have_command_) {  // the first command: let go, the grasp taken as made
      pinned_ = false;
      plant_.preload();
    }
  }
  counters_.clamped.store(plant_.actuators().counters().total(), std::memory_order_relaxed);
  if (!plant_.recorder().streaming() && (tick + 1) % options_.drain_every == 0) {
    const std::int64_t t0 = monotonic_ns();
    plant_.clear_recording();
    const std::int64_t took = monotonic_ns() - t0;
    if (took > counters_.bookkeeping_max_ns.load(std::memory_order_relaxed)) counters_.bookkeeping_max_ns.store(took);
  }
}

std::int64_t LcmHandHost::run(std::int64_t& tick, std::int64_t end_tick) {
  StopSignals signals(options_.handle_signals);
  stopped_by_signal_ = 0;
  const std::int64_t period = std::llround(options_.dt * 1e9);
  std::int64_t deadline = monotonic_ns(), done = 0;
  const bool by_signal = options_.handle_signals;
  auto stopping = [&] { return stop_.load(std::memory_order_relaxed) || (by_signal && g_stop_signal != 0); };
  while (!stopping() && (end_tick < 0 || tick < end_tick)) {
    const std::int64_t wake = monotonic_ns();
    wakeup_.add(static_cast<double>(wake - deadline) * 1e-3);
    if (wake - deadline > period) counters_.late_ticks.fetch_add(1, std::memory_order_relaxed);
    tick_once(tick);
    ++tick;
    ++done;
    counters_.tick.store(tick, std::memory_order_relaxed);
    const std::int64_t now = monotonic_ns();
    compute_.add(static_cast<double>(now - wake) * 1e-3);
    deadline += period;
    if (now - deadline > kCatchUpLimitNs) {  // a stall: do not try to catch it all up
      counters_.overruns.fetch_add((now - deadline) / period, std::memory_order_relaxed);
      deadline = now;
    }
    while (!stopping() && monotonic_ns() < deadline) sleep_until(deadline);
  }
  stopped_by_signal_ = by_signal ? static_cast<int>(g_stop_signal) : 0;
  return done;
}

}  // namespace dexhand::sim
