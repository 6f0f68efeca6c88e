#include "dexhand/sim/lock_step_loop.hpp"

#include <time.h>

#include <algorithm>
#include <stdexcept>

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
constexpr int kMaxContacts = 256;  // far more than the hand's links can make (4 per link pair)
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
      contact_buffer_(kMaxContacts) {
  if (!(dt > 0.0) || substeps < 1) throw std::invalid_argument("LockStepLoop: need dt > 0 (s) and substeps >= 1");
}

void LockStepLoop::set_disturbances(std::vector<WrenchProfile> disturbances) {
  for (const WrenchProfile& d : disturbances) d.check();
  disturbances_ = std::move(disturbances);
}

void LockStepLoop::disturbance(double t, Eigen::Vector3d& force, Eigen::Vector3d& torque) const {
  // Simulation._disturbance_world: the sum in order, each scaled, palm ones turned.
  force.setZero();
  torque.setZero();
  for (const WrenchProfile& d : disturbances_) {
    const double s = d.scale(t);
    Eigen::Vector3d f = s * d.force, m = s * d.torque;
    if (d.palm_frame) {
      f = (wrist_rotation_ * f).eval();
      m = (wrist_rotation_ * m).eval();
    }
    force += f;
    torque += m;
  }
}

int LockStepLoop::run(std::int64_t& tick, int n) {
  const int object = physics_.object();
  int done = 0;
  double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0, t4 = 0.0;
  for (; done < n && plant_.noise_ticks_left() > 0; ++done, ++tick) {
    const double t = static_cast<double>(tick) * dt_;
    if (timed_) t0 = Clock::now();
    // Sense (SimulatedHand.sense_capi).
    JointVector q, qd;
    physics_.joint_states(q, qd);
    Eigen::Vector3d pos = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    Eigen::Vector4d orn(0.0, 0.0, 0.0, 1.0);
    int nc = 0;
    if (object >= 0) {
      physics_.base_state(object, pos, orn, v, w);
      if (contacts_) nc = std::min(physics_.contact_points(contact_buffer_.data(), kMaxContacts), kMaxContacts);
    }
    plant_.sense(tick, t, q, qd, pos, orn, v, w, contact_buffer_.data(), nc);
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
    disturbance(t, force, torque);
    const JointVector& tau = plant_.actuate(cmd, force, torque);
    if (timed_) t3 = Clock::now();
    if (object >= 0 && !disturbances_.empty()) {
      physics_.torques_wrench_and_step(tau, object, force, torque, substeps_);
    } else {
      physics_.torques_and_step(tau, substeps_);
    }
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
