#include "dexhand/sim/physics_tick.hpp"

#include <algorithm>

namespace dexhand::sim {

void sense_physics(const PybulletPhysics& physics, SimulatedHand& plant, std::int64_t tick, double t,
                   bool contacts, std::vector<ContactPoint>& buffer) {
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
  plant.sense(tick, t, q, qd, pos, orn, v, w, buffer.data(), nc);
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
