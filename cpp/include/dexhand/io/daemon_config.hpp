#pragma once
/// \file
/// The daemon's configuration file (YAML, read with yaml-cpp; config/daemon.yaml lists
/// every key with its default). Two sections:
///   daemon:      URL, rate, real-time priority, LCM buffers, publishing rates, channel
///                names, watchdog;
///   controller:  every gain, threshold and limit of ControllerConfig (with its slip,
///                contact and estimator sub-sections). dt is not a key: it is 1 / rate.
/// A missing key keeps its default. An unknown key, a value of the wrong type or out of
/// its range is refused with the file, the line, the dotted key and the allowed range.

#include <string>
#include <vector>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/io/input_bridge.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/rt/watchdog.hpp"
#include "dexhand/slip/grasp_prediction.hpp"

namespace dexhand {

constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct OutputChannels {
  std::string hand_command = "HAND_COMMAND";
  std::string grasp_status = "GRASP_STATUS";
  std::string slip_event = "SLIP_EVENT";
  std::string controller_stats = "CONTROLLER_STATS";
};

/// The analysis thread beside the loop (daemon.constraint_state): seed 000's predicted
/// constraint state of the grasp held, on its own channel (predicted_constraint_state_t).
struct ConstraintStateSettings {
  bool enable = true;
  /// Analyses per second at most (the newest snapshot each time): 10 Hz, as one analysis
  /// of a held 3-finger grasp takes 6-8 ms of a core here (exact cone enumeration on
  /// contact frames that are not axis-aligned), 25-60 ms under load.
  double rate_hz = 10.0;
  std::string channel = "PREDICTED_CONSTRAINT_STATE";
  /// What the analysis assumes (slip/grasp_prediction.hpp). The defaults are the
  /// simulator's block against the fingertips (controlled_pinch.simulator_friction:
  /// mu 0.6, c 2.8e-4 m; soda_can 0.5, 2.5e-4 m) and controlled_pinch's stiffness.
  slip::PredictionSettings analysis;
};

struct DaemonSettings {
  std::string lcm_url = kDefaultLcmUrl;  ///< must carry ttl=0 (or be memq://)
  double rate_hz = 1000.0;               ///< loop rate (Hz); the controller's dt = 1 / rate
  int realtime_priority = 80;            ///< SCHED_FIFO priority of the loop (0: do not ask)
  /// Fraction of a period a tick waits for the HAND_STATE of its period before it
  /// repeats the last command (0: never wait).
  double state_wait_fraction = 0.85;
  /// On udpm, the loop reads the socket and sends HAND_COMMAND itself (no thread hop
  /// either way); false: a receive thread and a publisher thread, as on memq.
  bool direct_io = true;
  /// Where the loop places its wake-up before the HAND_STATE stream (us): it nudges its
  /// deadlines until states arrive this long after them (direct_io only).
  double state_lead_us = 50.0;
  /// How long after its deadline the loop busy-polls the socket for the state before it
  /// sleeps on it (us; 0: never spin). Only while states come (direct_io only).
  double state_spin_us = 150.0;
  /// Before the state is due, the loop steps a second controller (same config, its
  /// command discarded) on the last state, so that the code and the hand model the real
  /// step runs are back in cache after the sleep (issue 19: step() p50 ~15 us warm, ~40 us
  /// after a 1 ms sleep). Only in ticks that would spin for the state (direct_io).
  bool warm_step = false;
  /// /dev/cpu_dma_latency held at this many us while running (-1: do not ask).
  int cpu_dma_latency_us = 0;
  /// The loop thread's CPU (-1: of the CPUs the process may use, those with the fewest
  /// other processes' real-time loops pinned at this priority or above (another daemon's),
  /// then the one that took the fewest device interrupts so far (/proc/interrupts), the
  /// last on a tie; -2: do not pin).
  int loop_cpu = -1;
  /// The I/O threads' CPU (receive, publish, main; -1: the first allowed CPU other than
  /// the loop's; -2: do not pin).
  int io_cpu = -1;
  int receive_buffer_bytes = 4 * 1024 * 1024;  ///< udpm kernel receive buffer (bytes)
  int queue_capacity = 1000;             ///< LCM subscription queue (messages)
  /// CLOSE -> HOLD as soon as the controller reports closing done (the grasp reflex of
  /// seed 004 sec. 6.1): a remote task script cannot react within a tick.
  bool hold_after_close = true;
  double status_rate_hz = 100.0;         ///< GRASP_STATUS rate (Hz)
  double stats_rate_hz = 10.0;           ///< CONTROLLER_STATS rate (Hz)
  WatchdogConfig watchdog;
  ConstraintStateSettings constraint_state;
  InputChannels inputs;
  OutputChannels outputs;
};

struct DaemonConfig {
  DaemonSettings daemon;
  ControllerConfig controller;
};

/// Parse YAML text. \p source names it in errors (a file name).
/// \throws std::invalid_argument "source:line: key ...: reason (allowed: range)".
DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source,
                                 const HandModel& hand);
/// Read and parse a file. \throws std::invalid_argument as above, or if it cannot be read.
DaemonConfig load_daemon_config(const std::string& path, const HandModel& hand);
/// Set the rate (and the controller's dt) and validate everything again.
void set_daemon_rate(DaemonConfig& config, double rate_hz, const HandModel& hand);
/// Every dotted key the file may hold, in file order.
std::vector<std::string> daemon_config_keys();

}  // namespace dexhand
