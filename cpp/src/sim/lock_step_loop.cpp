#include "dexhand/sim/lock_step_loop.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "dexhand/sim/physics_tick.hpp"

namespace dexhand::sim {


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

void LockStepLoop::set_timed(bool on) {
  timed_ = on;
  if (!on) return;
  // One read's cost: the median gap between back-to-back reads.
  std::array<double, 65> t{};
  for (double& x : t) x = thread_cpu_seconds();
  std::array<double, 64> gap{};
  for (std::size_t i = 0; i < gap.size(); ++i) gap[i] = t[i + 1] - t[i];
  std::nth_element(gap.begin(), gap.begin() + 32, gap.end());
  timing_.clock_read_s = gap[32];
}

void LockStepLoop::set_disturbances(std::vector<WrenchProfile> disturbances) {
  for (const WrenchProfile& d : disturbances) d.check();
  disturbances_ = std::move(disturbances);
}

int LockStepLoop::run(std::int64_t& tick, int n) {
  int done = 0;
  std::array<double, 8> m{};  // the clock at the parts' ends (timed runs only)
  auto mark = [&](std::size_t i) {
    if (timed_) m[i] = thread_cpu_seconds();
  };
  for (; done < n && plant_.noise_ticks_left() > 0; ++done, ++tick) {
    const double t = static_cast<double>(tick) * dt_;
    mark(0);
    sense_physics(physics_, plant_, tick, t, contacts_, contact_buffer_, timed_ ? &m[1] : nullptr);
    mark(2);
    const HandCommand& cmd = controller_.step(plant_.hand_state(), plant_.object_state(), t);
    mark(3);
    plant_.record_status(controller_.status());
    const SlipReflex& slip = controller_.slip_reflex();
    if (slip.num_events() > 0) {
      for (int i = 0; i < slip.num_events(); ++i) events_.push_back(slip.event(i));
      controller_.clear_slip_events();
    }
    mark(4);
    if (sequence_ != nullptr) sequence_->after_step(t, plant_.object_state());
    Eigen::Vector3d force, torque;
    sum_wrenches(disturbances_, t, wrist_rotation_, force, torque);
    mark(5);
    const JointVector& tau = plant_.actuate(cmd, force, torque);
    mark(6);
    step_physics(physics_, tau, !disturbances_.empty(), force, torque, substeps_);
    mark(7);
    if (timed_) {
      const double c = timing_.clock_read_s;
      auto part = [&](std::size_t a, std::size_t b) { return m[b] - m[a] - c; };
      timing_.ticks += 1;
      timing_.total_s += m[7] - m[0] - 7.0 * c;
      timing_.queries_s += part(0, 1);
      timing_.sensors_s += part(1, 2);
      timing_.sense_s += part(0, 1) + part(1, 2);
      timing_.controller_s += part(2, 3);
      timing_.status_s += part(3, 4);
      timing_.reference_s += part(4, 5);
      timing_.actuate_s += part(5, 6);
      timing_.physics_s += part(6, 7);
    }
  }
  return done;
}

}  // namespace dexhand::sim
