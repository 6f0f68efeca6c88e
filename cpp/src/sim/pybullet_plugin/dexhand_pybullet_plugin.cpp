// The simulator's pybullet plugin: pybullet's supported way to reach its physics server
// from compiled code (bullet3 examples/SharedMemory/plugins/b3PluginAPI.h, as the
// pdControl and collisionFilter plugins use it). pybullet's loadPlugin dlopens this
// library and calls initPlugin_dexhand with a b3PluginContext whose m_physClient is a
// physics client on the same command processor as the Python module's client; the
// simulator's C++ loop (PybulletPhysics) sends its per-tick commands through it.
//
// Version gate: initPlugin returns SHARED_MEMORY_MAGIC_NUMBER of the headers this was
// built against (the pinned pybullet's sdist, scripts/bootstrap); pybullet refuses a
// plugin whose number is not its own, so a client whose command and status structs differ
// from these headers is never handed out. DEXHAND_PLUGIN_MAGIC_NUMBER overrides the
// number only for the test build that checks the refusal.

#include <SharedMemory/PhysicsClientC_API.h>
#include <SharedMemory/SharedMemoryPublic.h>
#include <SharedMemory/plugins/b3PluginAPI.h>
#include <SharedMemory/plugins/b3PluginContext.h>

#include <mutex>

#include "plugin_interface.h"

#ifndef DEXHAND_PLUGIN_MAGIC_NUMBER
#define DEXHAND_PLUGIN_MAGIC_NUMBER SHARED_MEMORY_MAGIC_NUMBER
#endif

namespace {

struct Slot {
  b3PhysicsClientHandle client = nullptr;
  void* processor = nullptr;  // the context's m_rpcCommandProcessorInterface
  int token = -1;
  bool used = false;
};

// One slot per physics server that loaded the plugin; more than any process connects.
constexpr int kSlots = 256;
Slot g_slots[kSlots];
std::mutex g_mutex;

}  // namespace

extern "C" {

B3_SHARED_API int initPlugin_dexhand(struct b3PluginContext* context) {
  std::lock_guard<std::mutex> lock(g_mutex);
  context->m_userPointer = nullptr;
  for (Slot& s : g_slots) {
    if (!s.used) {
      s = Slot{context->m_physClient, context->m_rpcCommandProcessorInterface, -1, true};
      context->m_userPointer = &s;
      break;
    }
  }
  // No free slot: still the right version, but executePluginCommand will say -1.
  return DEXHAND_PLUGIN_MAGIC_NUMBER;
}

B3_SHARED_API void exitPlugin_dexhand(struct b3PluginContext* context) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (auto* s = static_cast<Slot*>(context->m_userPointer)) *s = Slot{};
  context->m_userPointer = nullptr;
}

/// intArgs = [token]: tag this server's slot; returns the slot's index (-1: no slot, or
/// no token given).
B3_SHARED_API int executePluginCommand_dexhand(struct b3PluginContext* context,
                                              const struct b3PluginArguments* arguments) {
  std::lock_guard<std::mutex> lock(g_mutex);
  auto* s = static_cast<Slot*>(context->m_userPointer);
  if (s == nullptr || arguments == nullptr || arguments->m_numInts < 1 || arguments->m_ints[0] < 0) return -1;
  s->token = arguments->m_ints[0];
  if (context->m_rpcCommandProcessorInterface != nullptr) s->processor = context->m_rpcCommandProcessorInterface;
  return static_cast<int>(s - g_slots);
}

B3_SHARED_API int dexhand_pybullet_plugin_api_version(void) { return DEXHAND_PLUGIN_MAGIC_NUMBER; }

B3_SHARED_API b3PhysicsClientHandle dexhand_pybullet_plugin_client(int slot, int token) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (slot < 0 || slot >= kSlots || token < 0) return nullptr;
  const Slot& s = g_slots[slot];
  return s.used && s.token == token ? s.client : nullptr;
}

B3_SHARED_API void* dexhand_pybullet_plugin_command_processor(int slot, int token) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (slot < 0 || slot >= kSlots || token < 0) return nullptr;
  const Slot& s = g_slots[slot];
  return s.used && s.token == token ? s.processor : nullptr;
}

}  // extern "C"
