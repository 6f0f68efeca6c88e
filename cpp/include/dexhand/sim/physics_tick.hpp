#pragma once
/// \file
/// The two halves of a simulated tick between pybullet and the plant, shared by the hosts
/// that step the hand without Python: the lock-step loop (lock_step_loop.hpp) and the
/// hand's LCM host (lcm_hand_host.hpp).
///   sense_physics:  pybullet's true joint states, the object's base pose and twist and
///                   the hand-object contacts -> SimulatedHand::sense (the measured state);
///   step_physics:   the plant's joint torques (and the object's disturbance wrench) ->
///                   stepSimulation, substeps times.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dexhand/sim/pybullet_physics.hpp"
#include "dexhand/sim/simulated_hand.hpp"
#include "dexhand/sim/wrench_profile.hpp"

namespace dexhand::sim {

/// Contact points read per tick at most: far more than the hand's links can make (4 per
/// link pair).
constexpr int kMaxPhysicsContacts = 256;

/// Read tick \p tick (time \p t, s) from \p physics into \p plant. \p contacts: read the
/// hand-object contacts too; \p buffer holds them (resized to kMaxPhysicsContacts once).
/// \p queried_s (a benchmark's split; may be null): set to thread_cpu_seconds() once the
/// loop object's queries are done, before the plant's sensor models run.
void sense_physics(const PybulletPhysics& physics, SimulatedHand& plant, std::int64_t tick, double t,
                   bool contacts, std::vector<ContactPoint>& buffer, double* queried_s = nullptr);

/// The calling thread's CPU time (s; CLOCK_THREAD_CPUTIME_ID): what a part of a tick costs
/// without the time the thread spent preempted on a shared machine. One read is a system
/// call (~0.3 us here), so the timed loop subtracts its measured cost (LoopTiming).
double thread_cpu_seconds();

/// After plant.sense(): the truth of the extra objects (PybulletPhysics::extra_objects,
/// SimulatedHand::set_extra_objects): their base states, the hand's contacts with each and,
/// with \p contacts, every object pair's contacts. sense_physics() calls it.
void sense_extra_objects(const PybulletPhysics& physics, SimulatedHand& plant, bool contacts,
                         std::vector<ContactPoint>& buffer);

/// The sum of \p profiles at \p t (world frame, N and N m); palm-frame ones turned by
/// \p wrist_rotation (Simulation._disturbance_world, term for term).
void sum_wrenches(const std::vector<WrenchProfile>& profiles, double t, const Eigen::Matrix3d& wrist_rotation,
                  Eigen::Vector3d& force, Eigen::Vector3d& torque);

/// Torques \p tau on the hand, the wrench on the loop's object when \p with_wrench, then
/// stepSimulation, \p substeps times.
void step_physics(const PybulletPhysics& physics, const JointVector& tau, bool with_wrench,
                  const Eigen::Vector3d& force, const Eigen::Vector3d& torque, int substeps);

}  // namespace dexhand::sim
