#pragma once
// pybullet's own C client API (bullet3 examples/SharedMemory/PhysicsClientC_API.h, as
// built into the pybullet module) on a physics client that the Python module connected.
//
// Why: the lock-step loop's per-tick pybullet calls cost ~45 us through the Python API
// (getJointStates alone 17 us: for every joint pybullet copies a ~2 kB joint-info record
// and builds tuples), a fifth of a tick. Through the C API on the same client, the same
// commands reach the same physics server and return the same numbers, without either.
//
// The client handle: pybullet.c keeps it in a static array (sPhysicsClients1), not
// exported; its address comes from the module file's ELF symbol table. The functions used
// are exported. When any of that is missing (a stripped or different build) the
// constructor throws with the reason and the host keeps to the Python API.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/model/hand_model.hpp"
#include "dexhand/sim/contact_summary.hpp"

namespace dexhand::python {

class PybulletCapi {
 public:
  /// \param module_path the loaded pybullet module's file (pybullet.__file__)
  /// \param client the physics client id the Python module returned from connect()
  /// \param torque_control pybullet.TORQUE_CONTROL
  /// \throws std::runtime_error naming what could not be found
  PybulletCapi(const std::string& module_path, int client, int torque_control);

  /// The bodies of the loop: the hand with its joints (pybullet's q and u indices, model
  /// order) and the object (-1: none).
  void set_bodies(int hand, const std::vector<int>& q_index, const std::vector<int>& u_index, int object);

  /// The hand's joint angles and velocities (model order), as getJointStates gives them.
  void joint_states(JointVector& q, JointVector& qd) const;
  /// A body's base pose (x, y, z, w) and twist, world frame, as
  /// getBasePositionAndOrientation and getBaseVelocity give them.
  void base_state(int body, Eigen::Vector3d& position, Eigen::Vector4d& orientation_xyzw,
                  Eigen::Vector3d& linear, Eigen::Vector3d& angular) const;
  /// The contact points between the hand and the object, as getContactPoints(hand,
  /// object) gives them; at most \p max are written, the count found is returned.
  int contact_points(sim::ContactPoint* out, int max) const;
  /// Torques on the hand's joints (TORQUE_CONTROL), then one physics step, \p substeps times.
  void torques_and_step(const JointVector& tau, int substeps) const;

  int hand() const { return hand_; }
  int object() const { return object_; }

 private:
  struct Api;
  /// One actual-state query (CMD_REQUEST_ACTUAL_STATE): pybullet's q and qdot arrays of a body.
  struct ActualState {
    const double* q = nullptr;
    const double* qd = nullptr;
    int nq = 0, nu = 0;
  };
  ActualState actual_state(int body) const;

  const Api* api_ = nullptr;
  void* client_ = nullptr;
  int torque_control_ = -1;
  int contacts_done_ = -1;  // the status type of a completed contact query
  int hand_ = -1;
  int object_ = -1;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> u_index_{};
};

}  // namespace dexhand::python
