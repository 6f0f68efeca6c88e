#pragma once
// What the simulator's pybullet plugin (dexhand_pybullet_plugin.cpp) exports besides
// pybullet's plugin entry points, for PybulletPhysics (pybullet_physics.cpp), which finds
// them with dlsym in the plugin pybullet loaded. C linkage: they are looked up by name.
//
// The protocol: pybullet's loadPlugin calls initPlugin_dexhand, which takes a slot for
// that physics server and keeps the b3PluginContext's m_physClient (a client on the
// server's own command processor) in it. executePluginCommand with intArgs = [token] tags
// the server's slot with a token the caller chose and returns the slot's index; the caller
// then asks for the client by (slot, token), and for the context's command processor (the
// server's own, which the plugin API hands a plugin for processClientCommands) the same
// way. exitPlugin_dexhand (pybullet's unloadPlugin,
// its disconnect) frees the slot: from then on the lookup returns null.

#include <SharedMemory/PhysicsClientC_API.h>

extern "C" {
/// SHARED_MEMORY_MAGIC_NUMBER of the pybullet headers the plugin was built against (the
/// number its initPlugin returns to pybullet, which refuses the plugin if it is not its own).
typedef int (*DexhandPluginApiVersionFn)(void);
/// The physics client of slot \p slot if it is in use and tagged \p token, else null.
typedef b3PhysicsClientHandle (*DexhandPluginClientFn)(int slot, int token);
/// The PhysicsCommandProcessorInterface* of slot \p slot (b3PluginContext's
/// m_rpcCommandProcessorInterface) if it is in use and tagged \p token, else null.
typedef void* (*DexhandPluginCommandProcessorFn)(int slot, int token);
}

#define DEXHAND_PLUGIN_API_VERSION_SYMBOL "dexhand_pybullet_plugin_api_version"
#define DEXHAND_PLUGIN_CLIENT_SYMBOL "dexhand_pybullet_plugin_client"
#define DEXHAND_PLUGIN_COMMAND_PROCESSOR_SYMBOL "dexhand_pybullet_plugin_command_processor"
/// pybullet's loadPlugin postFix: the entry points are initPlugin_dexhand and so on.
#define DEXHAND_PLUGIN_POSTFIX "_dexhand"
