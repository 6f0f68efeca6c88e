#pragma once
/// \file
/// PybulletPhysics: the simulator's physics backend, pybullet's C client API on the
/// physics client that pybullet hands to the simulator's plugin (loadPlugin; see
/// cpp/src/sim/pybullet_plugin/). The same commands reach the same physics server as the
/// Python module's, and return the same numbers, without the Python API's per-call tuples
/// and its ~2 kB joint-info copy per joint (getJointStates alone costs 17 us).
///
/// Everything it uses is pybullet's public interface: the plugin API and the exported
/// functions of PhysicsClientC_API.h (found with dlsym in the loaded pybullet module, so
/// the commands run in pybullet's own code), declared by the headers of the pinned
/// pybullet's sdist (build/deps/pybullet-<version>, scripts/bootstrap); the contact
/// structs are those headers' b3ContactPointData. The state and contact queries go to the
/// server's command processor that the plugin API hands the plugin (its
/// PhysicsCommandProcessorInterface, with SharedMemoryCommands.h's command and status
/// structs, which the magic number versions), read in place (set_direct_queries). The plugin's magic number is pybullet's
/// version gate; the constructor checks the module's getAPIVersion against the headers'
/// too. Any failure throws std::runtime_error naming what and where; the Python host then
/// keeps to pybullet's Python API (python/dexhand/sim/world.py).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/model/hand_model.hpp"
#include "dexhand/sim/contact_summary.hpp"

namespace dexhand::sim {

class PybulletPhysics {
 public:
  /// \param pybullet_module the loaded pybullet module's file (pybullet.__file__)
  /// \param plugin_path the simulator's plugin file, as given to pybullet's loadPlugin
  /// \param slot what executePluginCommand(plugin, intArgs=[token]) returned
  /// \param token the token given to that executePluginCommand (>= 0)
  /// \throws std::runtime_error naming what could not be found or does not match
  PybulletPhysics(const std::string& pybullet_module, const std::string& plugin_path, int slot, int token);

  /// SHARED_MEMORY_MAGIC_NUMBER of the pybullet headers dexhand was built against.
  static int header_api_version();
  /// The pinned pybullet version whose sdist gave those headers (scripts/requirements.txt).
  static std::string header_pybullet_version();
  /// The magic number the plugin file returns to pybullet (it loads the file).
  /// \throws std::runtime_error when the file cannot be loaded or is not the plugin
  static int plugin_api_version(const std::string& plugin_path);
  /// A fresh token for executePluginCommand (per process, increasing).
  static int next_token();

  /// The bodies of the loop: the hand with its joints (pybullet's q and u indices, model
  /// order) and the object (-1: none).
  void set_bodies(int hand, const std::vector<int>& q_index, const std::vector<int>& u_index, int object);

  /// The hand's joint angles and velocities (model order), as getJointStates gives them.
  void joint_states(JointVector& q, JointVector& qd) const;
  /// A body's base pose (x, y, z, w) and twist, world frame, as
  /// getBasePositionAndOrientation and getBaseVelocity give them.
  void base_state(int body, Eigen::Vector3d& position, Eigen::Vector4d& orientation_xyzw,
                  Eigen::Vector3d& linear, Eigen::Vector3d& angular) const;
  /// One revolute joint's (q, qd) of any body (pybullet's q and u indices).
  void joint_state(int body, int q_index, int u_index, double& q, double& qd) const;
  /// The contact points between bodies \p a and \p b (-1: any), as getContactPoints(a, b)
  /// gives them; at most \p max are written, the count found is returned.
  int contact_points(int a, int b, ContactPoint* out, int max) const;
  /// The hand-object contacts of set_bodies().
  int contact_points(ContactPoint* out, int max) const { return contact_points(hand_, object_, out, max); }
  /// Torques on the hand's joints (TORQUE_CONTROL), then one physics step, \p substeps times.
  void torques_and_step(const JointVector& tau, int substeps) const;
  /// As torques_and_step, with a force at \p body's centre of mass and a torque (world
  /// frame, N and N m) applied before every step, as World.step applies them through the
  /// Python API (each only when not all zero; the force at the base position read first).
  void torques_wrench_and_step(const JointVector& tau, int body, const Eigen::Vector3d& force,
                               const Eigen::Vector3d& torque, int substeps) const;

  /// Put \p body's base at \p position with \p orientation_xyzw (world) and zero velocity,
  /// as resetBasePositionAndOrientation + resetBaseVelocity (a pinned object, World.reset_body).
  void reset_base(int body, const Eigen::Vector3d& position, const Eigen::Vector4d& orientation_xyzw) const;

  /// Remove the user constraint \p constraint (pybullet's createConstraint id), as
  /// pybullet.removeConstraint (the placer, python/dexhand/sim/placer.py). \return whether
  /// pybullet removed it (false: no such constraint).
  bool remove_constraint(int constraint) const;

  /// The plugin still holds the client (false after pybullet unloaded it or disconnected).
  bool connected() const;
  /// Whether the state and contact queries go straight to the server's command processor
  /// (the one pybullet's plugin API hands the plugin, b3PluginContext's
  /// m_rpcCommandProcessorInterface), their status and data read in place (the default
  /// when pybullet hands one), or through the client, which copies 30 kB per query (the
  /// same numbers: tests/python/test_sim_pybullet_plugin.py).
  /// \throws std::runtime_error turning it on where pybullet handed no processor
  void set_direct_queries(bool on);
  bool direct_queries() const { return direct_queries_; }
  int hand() const { return hand_; }
  int object() const { return object_; }
  /// The objects beside the loop object whose truth the loop reads too (issue 17:
  /// SimulatedHand::set_extra_objects), in the plant's order.
  void set_extra_objects(std::vector<int> bodies) { extra_objects_ = std::move(bodies); }
  const std::vector<int>& extra_objects() const { return extra_objects_; }

 private:
  struct Api;
  struct Direct;  // the direct queries' status and stream buffer (scratch, not thread-safe)
  struct ActualState {
    const double* q = nullptr;
    const double* qd = nullptr;
    int nq = 0, nu = 0;
  };
  ActualState actual_state(int body) const;
  void send_torques(void* client, const JointVector& tau) const;
  void* client() const;     // throws when the plugin no longer holds it
  void* processor() const;  // the server's command processor; throws as client()

  const Api* api_ = nullptr;
  int slot_ = -1;
  int token_ = -1;
  std::shared_ptr<Direct> direct_;
  bool direct_queries_ = false;
  int hand_ = -1;
  int object_ = -1;
  std::vector<int> extra_objects_;
  std::array<int, kNumJoints> q_index_{};
  std::array<int, kNumJoints> u_index_{};
};

}  // namespace dexhand::sim
