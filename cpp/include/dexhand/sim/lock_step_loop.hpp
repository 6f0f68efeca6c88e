#pragma once
/// \file
/// LockStepLoop: physics, plant, controller and the task's reference, N ticks per call,
/// with no Python in the loop: the C++ twin of python/dexhand/sim/simulation.py's
/// Simulation.run for a GraspController driven by a GraspSequence.
///
/// One tick at t = tick * dt, in the order of Simulation.run:
///   physics -> plant.sense (true joint states, object pose and twist, hand-object contacts)
///   -> controller.step(measured state, t) -> record the controller's status
///   -> sequence.after_step (mode changes, the next tick's object reference)
///   -> disturbances at t -> plant.actuate (records the tick, actuators advance dt)
///   -> physics: torques (and the disturbance wrench), stepSimulation, substeps times.
/// The same inputs and seed give the same numbers as the Python loop (tested bit for bit),
/// however the run is cut into calls.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/sim/grasp_sequence.hpp"
#include "dexhand/sim/pybullet_physics.hpp"
#include "dexhand/sim/simulated_hand.hpp"
#include "dexhand/sim/wrench_profile.hpp"

namespace dexhand::sim {

/// Where the loop's thread CPU time went (for the benchmark only: nothing in the loop reads
/// it). A part is the time between two clock reads less one read's cost (clock_read_s,
/// measured when timing is turned on): each part holds the end of one read and the start of
/// the next, which an untimed run does not do; total_s is less the reads within a tick.
struct LoopTiming {
  std::int64_t ticks = 0;
  double total_s = 0.0;       ///< the whole ticks
  double physics_s = 0.0;     ///< torque commands + stepSimulation (+ wrench)
  double controller_s = 0.0;  ///< GraspController::step
  double sense_s = 0.0;       ///< the physics queries and the sensor models (= the next two)
  double queries_s = 0.0;     ///< pybullet's joint, base and contact queries of the loop object
  double sensors_s = 0.0;     ///< the plant's sensor models, contact summary (and extra objects)
  double status_s = 0.0;      ///< recording the controller's status, its slip events
  double reference_s = 0.0;   ///< the sequence (mode changes, the next reference), disturbances
  double actuate_s = 0.0;     ///< actuators, tendon friction, recording the tick
  double clock_read_s = 0.0;  ///< one clock read (median of back-to-back reads), subtracted
};

class LockStepLoop {
 public:
  /// All must outlive the loop. \p sequence may be null (the controller's mode is left as is).
  /// \throws std::invalid_argument on dt <= 0 or substeps < 1
  LockStepLoop(const PybulletPhysics& physics, SimulatedHand& plant, GraspController& controller,
               GraspSequence* sequence, double dt, int substeps, bool contacts);

  /// External wrenches on the object (world or palm frame), summed in order each tick.
  /// \throws std::invalid_argument on a bad profile
  void set_disturbances(std::vector<WrenchProfile> disturbances);
  /// The palm frame's rotation in the world (for palm-frame disturbances).
  void set_wrist_rotation(const Eigen::Matrix3d& rotation) { wrist_rotation_ = rotation; }
  /// Measure where the time goes (the thread's CPU clock; off by default).
  void set_timed(bool on);

  /// Run up to \p n ticks starting at tick number \p tick (advanced); returns the ticks run,
  /// fewer than n when the plant's noise draws run out (the host refills and calls again).
  int run(std::int64_t& tick, int n);

  /// Slip events the controller raised, with their times, since the last clear.
  const std::vector<SlipEvent>& slip_events() const { return events_; }
  void clear_slip_events() { events_.clear(); }
  const LoopTiming& timing() const { return timing_; }
  void reset_timing() {  // keeps the measured clock_read_s
    const double c = timing_.clock_read_s;
    timing_ = LoopTiming{};
    timing_.clock_read_s = c;
  }

 private:
  const PybulletPhysics& physics_;
  SimulatedHand& plant_;
  GraspController& controller_;
  GraspSequence* sequence_;
  double dt_;
  int substeps_;
  bool contacts_;
  bool timed_ = false;
  Eigen::Matrix3d wrist_rotation_ = Eigen::Matrix3d::Identity();
  std::vector<WrenchProfile> disturbances_;
  std::vector<SlipEvent> events_;
  std::vector<ContactPoint> contact_buffer_;
  LoopTiming timing_;
};

}  // namespace dexhand::sim
