#include "dexhand/sim/physics_tick.hpp"

#include <time.h>

#include <algorithm>

namespace dexhand::sim {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sense_physics(const PybulletPhysics& physics, SimulatedHand& plant, std::int64_t tick, double t,
                   bool contacts, std::vector<ContactPoint>& buffer, double* queried_s) {
  if (buffer.size() < static_cast<std::size_t>(kMaxPhysicsContacts)) buffer.resize(kMaxPhysicsContacts);
  JointVector q, qd;
  physics.joint_states(q, qd);
  Eigen::Vector3d pos = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  Eigen::Vector4d orn(0.0, 0.0, 0.0, 1.0);
  int nc = 0;
  if (physics.object() >= 0) {
    physics.base_state(physics.object(), pos, orn, v, w);
    if (contacts) nc = std::min(physics.contact_points(buffer.data(), kMaxPhysicsContacts), kMaxPhysicsContacts);
  }
  if (queried_s != nullptr) *queried_s = thread_cpu_seconds();
  plant.sense(tick, t, q, qd, pos, orn, v, w, buffer.data(), nc);
  sense_extra_objects(physics, plant, contacts, buffer);
}

void sense_extra_objects(const PybulletPhysics& physics, SimulatedHand& plant, bool contacts,
                         std::vector<ContactPoint>& buffer) {
  const std::vector<int>& extra = physics.extra_objects();
  const int m = std::min(static_cast<int>(extra.size()), plant.num_extra_objects());
  if (m == 0) return;
  if (buffer.size() < static_cast<std::size_t>(kMaxPhysicsContacts)) buffer.resize(kMaxPhysicsContacts);
  Eigen::Vector3d pos, v, w;
  Eigen::Vector4d orn;
  for (int k = 0; k < m; ++k) {
    physics.base_state(extra[k], pos, orn, v, w);
    int nc = 0;
    if (contacts) {
      nc = std::min(physics.contact_points(physics.hand(), extra[k], buffer.data(), kMaxPhysicsContacts),
                    kMaxPhysicsContacts);
    }
    plant.sense_extra_object(k, pos, orn, v, w, buffer.data(), nc);
  }
  if (!contacts) return;
  const int n = m + 1;
  auto body = [&](int i) { return i == 0 ? physics.object() : extra[i - 1]; };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const int nc = std::min(physics.contact_points(body(i), body(j), buffer.data(), kMaxPhysicsContacts),
                              kMaxPhysicsContacts);
      plant.sense_object_pair(object_pair_index(i, j, n), buffer.data(), nc);
    }
  }
}

void sum_wrenches(const std::vector<WrenchProfile>& profiles, double t, const Eigen::Matrix3d& wrist_rotation,
                  Eigen::Vector3d& force, Eigen::Vector3d& torque) {
  force.setZero();
  torque.setZero();
  for (const WrenchProfile& d : profiles) {
    const double s = d.scale(t);
    Eigen::Vector3d f = s * d.force, m = s * d.torque;
    if (d.palm_frame) {
      f = (wrist_rotation * f).eval();
      m = (wrist_rotation * m).eval();
    }
    force += f;
    torque += m;
  }
}

void step_physics(const PybulletPhysics& physics, const JointVector& tau, bool with_wrench,
                  const Eigen::Vector3d& force, const Eigen::Vector3d& torque, int substeps) {
  if (with_wrench && physics.object() >= 0) {
    physics.torques_wrench_and_step(tau, physics.object(), force, torque, substeps);
  } else {
    physics.torques_and_step(tau, substeps);
  }
}

}  // namespace dexhand::sim
