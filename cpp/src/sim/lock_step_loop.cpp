#include "dexhand/sim/lock_step_loop.hpp"

#include <time.h>

#include <stdexcept>

#include "dexhand/sim/physics_tick.hpp"

namespace dexhand::sim {

namespace {
// The thread's CPU time: on a shared machine, what the loop's parts cost without the time
// the thread spent preempted (which a wall clock charges to whichever part it hit).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};
double seconds(double a, double b) { return b - a; }
}  // namespace

LockStepLoop::LockStepLoop(const PybulletPhysics& physics, SimulatedHand& plant, GraspController& controller,
                           GraspSequence* sequence, double dt, int substeps, bool contacts)
    : physics_(physics),
      plant_(plant),
      controller_(controller),
      sequence_(sequence),
      dt_(dt),
      substeps_(substeps),
      contacts_(contacts),
      contact_buffer_(kMaxPhysicsContacts) {
  if (!(dt > 0.0) || substeps < 1) throw std::invalid_argument("LockStepLoop: need dt > 0 (s) and substeps >= 1");
  plant_.add_status_channels();  // every tick records one: their memory is reserved with the rest
}

void LockStepLoop::set_disturbances(std::vector<WrenchProfile> disturbances) {
  for (const WrenchProfile& d : disturbances) d.check();
  disturbances_ = std::move(disturbances);
}

int LockStepLoop::run(std::int64_t& tick, int n) {
  int done = 0;
  double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0, t4 = 0.0;
  for (; done < n && plant_.noise_ticks_left() > 0; ++done, ++tick) {
    const double t = static_cast<double>(tick) * dt_;
    if (timed_) t0 = Clock::now();
    sense_physics(physics_, plant_, tick, t, contacts_, contact_buffer_);
    if (timed_) t1 = Clock::now();
    const HandCommand& cmd = controller_.step(plant_.hand_state(), plant_.object_state(), t);
    if (timed_) t2 = Clock::now();
    plant_.record_status(controller_.status());
    const SlipReflex& slip = controller_.slip_reflex();
    if (slip.num_events() > 0) {
      for (int i = 0; i < slip.num_events(); ++i) events_.push_back(slip.event(i));
      controller_.clear_slip_events();
    }
    if (sequence_ != nullptr) sequence_->after_step(t, plant_.object_state());
    Eigen::Vector3d force, torque;
    sum_wrenches(disturbances_, t, wrist_rotation_, force, torque);
    const JointVector& tau = plant_.actuate(cmd, force, torque);
    if (timed_) t3 = Clock::now();
    step_physics(physics_, tau, !disturbances_.empty(), force, torque, substeps_);
    if (timed_) {
      t4 = Clock::now();
      timing_.ticks += 1;
      timing_.total_s += seconds(t0, t4);
      timing_.sense_s += seconds(t0, t1);
      timing_.controller_s += seconds(t1, t2);
      timing_.physics_s += seconds(t3, t4);
    }
  }
  return done;
}

}  // namespace dexhand::sim
