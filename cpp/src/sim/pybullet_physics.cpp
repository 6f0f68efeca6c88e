#include "dexhand/sim/pybullet_physics.hpp"

#include <dlfcn.h>

#include <SharedMemory/PhysicsClientC_API.h>
#include <SharedMemory/PhysicsCommandProcessorInterface.h>
#include <SharedMemory/SharedMemoryCommands.h>
#include <SharedMemory/SharedMemoryPublic.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "pybullet_plugin/plugin_interface.h"

namespace dexhand::sim {

namespace {

// A loaded library's handle (RTLD_NOLOAD: never a second copy), or an error naming it.
void* loaded(const std::string& path, const char* what) {
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!lib) throw std::runtime_error(std::string(what) + " " + path + " is not loaded in this process");
  return lib;
}

// Not named bind: with a std::string argument, ADL would pick std::bind.
template <typename Fn>
void bind_symbol(void* lib, Fn& slot, const char* name, const std::string& where) {
  void* p = dlsym(lib, name);
  if (!p) throw std::runtime_error(where + ": no exported " + name);
  slot = reinterpret_cast<Fn>(p);
}

}  // namespace

// pybullet's C API functions, typed by the pinned pybullet's own declarations.
struct PybulletPhysics::Api {
#define DEXHAND_B3(name) decltype(&::name) name = nullptr
  DEXHAND_B3(b3CanSubmitCommand);
  DEXHAND_B3(b3SubmitClientCommandAndWaitStatus);
  DEXHAND_B3(b3GetStatusType);
  DEXHAND_B3(b3RequestActualStateCommandInit);
  DEXHAND_B3(b3GetStatusActualState);
  DEXHAND_B3(b3InitRequestContactPointInformation);
  DEXHAND_B3(b3SetContactFilterBodyA);
  DEXHAND_B3(b3SetContactFilterBodyB);
  DEXHAND_B3(b3GetContactPointInformation);
  DEXHAND_B3(b3JointControlCommandInit2);
  DEXHAND_B3(b3JointControlSetDesiredForceTorque);
  DEXHAND_B3(b3InitStepSimulationCommand);
  DEXHAND_B3(b3ApplyExternalForceCommandInit);
  DEXHAND_B3(b3ApplyExternalForce);
  DEXHAND_B3(b3ApplyExternalTorque);
  DEXHAND_B3(b3CreatePoseCommandInit);
  DEXHAND_B3(b3CreatePoseCommandSetBasePosition);
  DEXHAND_B3(b3CreatePoseCommandSetBaseOrientation);
  DEXHAND_B3(b3CreatePoseCommandSetBaseLinearVelocity);
  DEXHAND_B3(b3CreatePoseCommandSetBaseAngularVelocity);
  DEXHAND_B3(b3InitRemoveUserConstraintCommand);
#undef DEXHAND_B3
  DexhandPluginClientFn plugin_client = nullptr;
  DexhandPluginCommandProcessorFn plugin_processor = nullptr;

  static const Api& of(const std::string& pybullet_module, const std::string& plugin_path);
};

const PybulletPhysics::Api& PybulletPhysics::Api::of(const std::string& pybullet_module,
                                                     const std::string& plugin_path) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, Api> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(pybullet_module, plugin_path);
  if (auto it = cache.find(key); it != cache.end()) return it->second;

  const std::string where = "pybullet C API (" + pybullet_module + ")";
  // Handles kept for the process: the plugin stays mapped while a PybulletPhysics may use it.
  void* pb = loaded(pybullet_module, "the pybullet module");
  void* plugin = loaded(plugin_path, "the simulator's pybullet plugin");
  Api api;
#define DEXHAND_BIND(name) bind_symbol(pb, api.name, #name, where)
  DEXHAND_BIND(b3CanSubmitCommand);
  DEXHAND_BIND(b3SubmitClientCommandAndWaitStatus);
  DEXHAND_BIND(b3GetStatusType);
  DEXHAND_BIND(b3RequestActualStateCommandInit);
  DEXHAND_BIND(b3GetStatusActualState);
  DEXHAND_BIND(b3InitRequestContactPointInformation);
  DEXHAND_BIND(b3SetContactFilterBodyA);
  DEXHAND_BIND(b3SetContactFilterBodyB);
  DEXHAND_BIND(b3GetContactPointInformation);
  DEXHAND_BIND(b3JointControlCommandInit2);
  DEXHAND_BIND(b3JointControlSetDesiredForceTorque);
  DEXHAND_BIND(b3InitStepSimulationCommand);
  DEXHAND_BIND(b3ApplyExternalForceCommandInit);
  DEXHAND_BIND(b3ApplyExternalForce);
  DEXHAND_BIND(b3ApplyExternalTorque);
  DEXHAND_BIND(b3CreatePoseCommandInit);
  DEXHAND_BIND(b3CreatePoseCommandSetBasePosition);
  DEXHAND_BIND(b3CreatePoseCommandSetBaseOrientation);
  DEXHAND_BIND(b3CreatePoseCommandSetBaseLinearVelocity);
  DEXHAND_BIND(b3CreatePoseCommandSetBaseAngularVelocity);
  DEXHAND_BIND(b3InitRemoveUserConstraintCommand);
#undef DEXHAND_BIND
  DexhandPluginApiVersionFn plugin_version = nullptr;
  bind_symbol(plugin, plugin_version, DEXHAND_PLUGIN_API_VERSION_SYMBOL, "the plugin " + plugin_path);
  bind_symbol(plugin, api.plugin_client, DEXHAND_PLUGIN_CLIENT_SYMBOL, "the plugin " + plugin_path);
  bind_symbol(plugin, api.plugin_processor, DEXHAND_PLUGIN_COMMAND_PROCESSOR_SYMBOL, "the plugin " + plugin_path);
  if (plugin_version() != SHARED_MEMORY_MAGIC_NUMBER) {
    throw std::runtime_error("the simulator's pybullet plugin " + plugin_path + " was built for pybullet API " +
                             std::to_string(plugin_version()) + ", dexhand for " +
                             std::to_string(SHARED_MEMORY_MAGIC_NUMBER));
  }
  return cache.emplace(key, api).first->second;
}

// The queries' status and data when they go straight to the server's command processor:
// its status and its stream buffer of our own, read in place. Through the client
// (PhysicsDirect), every actual-state status is copied whole into the client's cache
// (SendActualStateSharedMemoryStorage, 30 kB, whatever the body's size) and every contact
// request copies its 30 kB SharedMemoryCommand first: 3 such copies a tick, measured
// 2.9 % + 1.2 % of the hold tick (perf), ~90 kB of memcpy.
struct PybulletPhysics::Direct {
  SharedMemoryStatus status{};
  std::vector<char> buffer;
  void fit(std::size_t bytes) {
    if (buffer.size() < bytes) buffer.resize(bytes);
  }
};

int PybulletPhysics::header_api_version() { return SHARED_MEMORY_MAGIC_NUMBER; }

std::string PybulletPhysics::header_pybullet_version() { return DEXHAND_PYBULLET_VERSION; }

int PybulletPhysics::plugin_api_version(const std::string& plugin_path) {
  // RTLD_LOCAL: pybullet's own dlopen of the same file later finds this copy and makes it global.
  void* lib = dlopen(plugin_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* err = dlerror();
    throw std::runtime_error("the simulator's pybullet plugin cannot be loaded: " +
                             std::string(err ? err : plugin_path));
  }
  DexhandPluginApiVersionFn version = nullptr;
  bind_symbol(lib, version, DEXHAND_PLUGIN_API_VERSION_SYMBOL, plugin_path + " (not the simulator's plugin?)");
  return version();  // the handle stays open: the plugin is loaded next anyway
}

int PybulletPhysics::next_token() {
  static std::atomic<int> next{1};
  return next.fetch_add(1);
}

PybulletPhysics::PybulletPhysics(const std::string& pybullet_module, const std::string& plugin_path, int slot,
                                 int token)
    : api_(&Api::of(pybullet_module, plugin_path)), slot_(slot), token_(token), direct_(std::make_shared<Direct>()) {
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  if (!api_->b3CanSubmitCommand(c)) {
    throw std::runtime_error("pybullet C API: the plugin's physics client cannot take commands");
  }
  direct_->fit(std::max(sizeof(SendActualStateSharedMemoryStorage), 258 * sizeof(b3ContactPointData)));
  direct_queries_ = api_->plugin_processor(slot_, token_) != nullptr;
}

void* PybulletPhysics::processor() const {
  void* p = api_->plugin_processor(slot_, token_);
  if (p == nullptr) {
    throw std::runtime_error("pybullet C API: the plugin holds no command processor in slot " +
                             std::to_string(slot_) + " with token " + std::to_string(token_) +
                             " (unloaded, or disconnected)");
  }
  return p;
}

void PybulletPhysics::set_direct_queries(bool on) {
  if (on && api_->plugin_processor(slot_, token_) == nullptr) {
    throw std::runtime_error("pybullet C API: this pybullet handed the plugin no command processor");
  }
  direct_queries_ = on;
}

bool PybulletPhysics::connected() const { return api_->plugin_client(slot_, token_) != nullptr; }

void* PybulletPhysics::client() const {
  b3PhysicsClientHandle c = api_->plugin_client(slot_, token_);
  if (c == nullptr) {
    throw std::runtime_error("pybullet C API: the plugin holds no physics client in slot " + std::to_string(slot_) +
                             " with token " + std::to_string(token_) + " (unloaded, or disconnected)");
  }
  return c;
}

void PybulletPhysics::set_bodies(int hand, const std::vector<int>& q_index, const std::vector<int>& u_index,
                                 int object) {
  if (q_index.size() != kNumJoints || u_index.size() != kNumJoints) {
    throw std::invalid_argument("PybulletPhysics.set_bodies: need 16 q and 16 u indices");
  }
  hand_ = hand;
  object_ = object;
  for (std::size_t i = 0; i < kNumJoints; ++i) {
    q_index_[i] = q_index[i];
    u_index_[i] = u_index[i];
  }
}

PybulletPhysics::ActualState PybulletPhysics::actual_state(int body) const {
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  ActualState st;
  if (direct_queries_) {
    // The command built by the C API's own initialiser, processed by the server the
    // client would hand it to; the status and the state read where the server wrote them.
    const auto& cmd = *reinterpret_cast<const SharedMemoryCommand*>(api_->b3RequestActualStateCommandInit(c, body));
    Direct& d = *direct_;
    auto* proc = static_cast<PhysicsCommandProcessorInterface*>(processor());
    if (!proc->processCommand(cmd, d.status, d.buffer.data(), static_cast<int>(d.buffer.size())) ||
        d.status.m_type != CMD_ACTUAL_STATE_UPDATE_COMPLETED) {
      throw std::runtime_error("pybullet C API: reading body " + std::to_string(body) + "'s state failed");
    }
    const auto* details = reinterpret_cast<const SendActualStateSharedMemoryStorage*>(d.buffer.data());
    st.q = details->m_actualStateQ;
    st.qd = details->m_actualStateQdot;
    st.nq = d.status.m_sendActualStateArgs.m_numDegreeOfFreedomQ;
    st.nu = d.status.m_sendActualStateArgs.m_numDegreeOfFreedomU;
    return st;
  }
  const double *frame = nullptr, *reaction = nullptr;
  int id = -1;
  b3SharedMemoryStatusHandle status =
      api_->b3SubmitClientCommandAndWaitStatus(c, api_->b3RequestActualStateCommandInit(c, body));
  if (api_->b3GetStatusType(status) != CMD_ACTUAL_STATE_UPDATE_COMPLETED ||
      !api_->b3GetStatusActualState(status, &id, &st.nq, &st.nu, &frame, &st.q, &st.qd, &reaction)) {
    throw std::runtime_error("pybullet C API: reading body " + std::to_string(body) + "'s state failed");
  }
  return st;
}

void PybulletPhysics::joint_states(JointVector& q, JointVector& qd) const {
  const ActualState st = actual_state(hand_);
  for (int i = 0; i < kNumJoints; ++i) {
    const int qi = q_index_[static_cast<std::size_t>(i)], ui = u_index_[static_cast<std::size_t>(i)];
    if (qi < 0 || qi >= st.nq || ui < 0 || ui >= st.nu) {
      throw std::runtime_error("pybullet C API: joint index out of range");
    }
    q[i] = st.q[qi];
    qd[i] = st.qd[ui];
  }
}

void PybulletPhysics::joint_state(int body, int q_index, int u_index, double& q, double& qd) const {
  const ActualState st = actual_state(body);
  if (q_index < 0 || q_index >= st.nq || u_index < 0 || u_index >= st.nu) {
    throw std::runtime_error("pybullet C API: body " + std::to_string(body) + " has no q index " +
                             std::to_string(q_index) + " / u index " + std::to_string(u_index));
  }
  q = st.q[q_index];
  qd = st.qd[u_index];
}

void PybulletPhysics::base_state(int body, Eigen::Vector3d& position, Eigen::Vector4d& orientation_xyzw,
                                 Eigen::Vector3d& linear, Eigen::Vector3d& angular) const {
  const ActualState st = actual_state(body);
  if (st.nq < 7 || st.nu < 6) {
    throw std::runtime_error("pybullet C API: body " + std::to_string(body) + " has no free base");
  }
  // pybullet.c: position actualStateQ[0..2], orientation [3..6]; velocity actualStateQdot[0..5].
  position = Eigen::Vector3d(st.q[0], st.q[1], st.q[2]);
  orientation_xyzw = Eigen::Vector4d(st.q[3], st.q[4], st.q[5], st.q[6]);
  linear = Eigen::Vector3d(st.qd[0], st.qd[1], st.qd[2]);
  angular = Eigen::Vector3d(st.qd[3], st.qd[4], st.qd[5]);
}

int PybulletPhysics::contact_points(int a, int b, ContactPoint* out, int max) const {
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  b3SharedMemoryCommandHandle cmd = api_->b3InitRequestContactPointInformation(c);
  if (a >= 0) api_->b3SetContactFilterBodyA(cmd, a);
  if (b >= 0) api_->b3SetContactFilterBodyB(cmd, b);
  b3ContactInformation info{};
  if (direct_queries_) {
    // One request from index 0 with room for max + 1 points (the server keeps one slot
    // spare): the first max points and, from the copied and remaining counts, how many
    // there are, which is what the client's loop of requests would give.
    Direct& d = *direct_;
    d.fit((static_cast<std::size_t>(std::max(max, 0)) + 2) * sizeof(b3ContactPointData));
    auto* proc = static_cast<PhysicsCommandProcessorInterface*>(processor());
    if (!proc->processCommand(*reinterpret_cast<const SharedMemoryCommand*>(cmd), d.status, d.buffer.data(),
                              static_cast<int>(d.buffer.size())) ||
        d.status.m_type != CMD_CONTACT_POINT_INFORMATION_COMPLETED) {
      throw std::runtime_error("pybullet C API: the contact query failed");
    }
    const SendContactDataArgs& args = d.status.m_sendContactPointArgs;
    info.m_numContactPoints = args.m_numContactPointsCopied + args.m_numRemainingContactPoints;
    info.m_contactPointData = reinterpret_cast<b3ContactPointData*>(d.buffer.data());
  } else {
    if (api_->b3GetStatusType(api_->b3SubmitClientCommandAndWaitStatus(c, cmd)) !=
        CMD_CONTACT_POINT_INFORMATION_COMPLETED) {
      throw std::runtime_error("pybullet C API: the contact query failed");
    }
    api_->b3GetContactPointInformation(c, &info);
  }
  const int n = std::min(info.m_numContactPoints, max);
  auto v3 = [](const double* d) { return Eigen::Vector3d(d[0], d[1], d[2]); };
  for (int i = 0; i < n; ++i) {
    const b3ContactPointData& d = info.m_contactPointData[i];
    ContactPoint& p = out[i];
    p.flags = d.m_contactFlags;
    p.body_a = d.m_bodyUniqueIdA;
    p.body_b = d.m_bodyUniqueIdB;
    p.link = d.m_linkIndexA;
    p.link_b = d.m_linkIndexB;
    p.position_on_a = v3(d.m_positionOnAInWS);
    p.position_on_b = v3(d.m_positionOnBInWS);
    p.normal_on_b = v3(d.m_contactNormalOnBInWS);
    p.distance = d.m_contactDistance;
    p.normal_force = d.m_normalForce;
    p.friction1 = d.m_linearFrictionForce1;
    p.dir1 = v3(d.m_linearFrictionDirection1);
    p.friction2 = d.m_linearFrictionForce2;
    p.dir2 = v3(d.m_linearFrictionDirection2);
  }
  return info.m_numContactPoints;
}

void PybulletPhysics::send_torques(void* client, const JointVector& tau) const {
  auto* c = static_cast<b3PhysicsClientHandle>(client);
  b3SharedMemoryCommandHandle cmd = api_->b3JointControlCommandInit2(c, hand_, CONTROL_MODE_TORQUE);
  for (int i = 0; i < kNumJoints; ++i) {
    api_->b3JointControlSetDesiredForceTorque(cmd, u_index_[static_cast<std::size_t>(i)], tau[i]);
  }
  api_->b3SubmitClientCommandAndWaitStatus(c, cmd);
}

void PybulletPhysics::torques_and_step(const JointVector& tau, int substeps) const {
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  for (int s = 0; s < substeps; ++s) {
    send_torques(c, tau);
    api_->b3SubmitClientCommandAndWaitStatus(c, api_->b3InitStepSimulationCommand(c));
  }
}

void PybulletPhysics::torques_wrench_and_step(const JointVector& tau, int body, const Eigen::Vector3d& force,
                                              const Eigen::Vector3d& torque, int substeps) const {
  const bool has_force = (force.array() != 0.0).any(), has_torque = (torque.array() != 0.0).any();
  if (!has_force && !has_torque) {
    torques_and_step(tau, substeps);
    return;
  }
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  for (int s = 0; s < substeps; ++s) {
    send_torques(c, tau);
    if (has_force) {
      const ActualState st = actual_state(body);
      if (st.nq < 3) throw std::runtime_error("pybullet C API: body " + std::to_string(body) + " has no base");
      b3SharedMemoryCommandHandle cmd = api_->b3ApplyExternalForceCommandInit(c);
      api_->b3ApplyExternalForce(cmd, body, -1, force.data(), st.q, EF_WORLD_FRAME);
      api_->b3SubmitClientCommandAndWaitStatus(c, cmd);
    }
    if (has_torque) {
      b3SharedMemoryCommandHandle cmd = api_->b3ApplyExternalForceCommandInit(c);
      api_->b3ApplyExternalTorque(cmd, body, -1, torque.data(), EF_WORLD_FRAME);
      api_->b3SubmitClientCommandAndWaitStatus(c, cmd);
    }
    api_->b3SubmitClientCommandAndWaitStatus(c, api_->b3InitStepSimulationCommand(c));
  }
}

void PybulletPhysics::reset_base(int body, const Eigen::Vector3d& position,
                                 const Eigen::Vector4d& orientation_xyzw) const {
  // pybullet.c's resetBasePositionAndOrientation and resetBaseVelocity(0, 0) in one command.
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  b3SharedMemoryCommandHandle cmd = api_->b3CreatePoseCommandInit(c, body);
  api_->b3CreatePoseCommandSetBasePosition(cmd, position[0], position[1], position[2]);
  api_->b3CreatePoseCommandSetBaseOrientation(cmd, orientation_xyzw[0], orientation_xyzw[1], orientation_xyzw[2],
                                              orientation_xyzw[3]);
  const double zero[3] = {0.0, 0.0, 0.0};
  api_->b3CreatePoseCommandSetBaseLinearVelocity(cmd, zero);
  api_->b3CreatePoseCommandSetBaseAngularVelocity(cmd, zero);
  api_->b3SubmitClientCommandAndWaitStatus(c, cmd);  // pybullet.c does not read its status either
}

bool PybulletPhysics::remove_constraint(int constraint) const {
  // pybullet.c's removeConstraint: one command, its status says whether it was removed.
  auto* c = static_cast<b3PhysicsClientHandle>(client());
  const b3SharedMemoryStatusHandle st =
      api_->b3SubmitClientCommandAndWaitStatus(c, api_->b3InitRemoveUserConstraintCommand(c, constraint));
  return api_->b3GetStatusType(st) == CMD_REMOVE_USER_CONSTRAINT_COMPLETED;
}

}  // namespace dexhand::sim
