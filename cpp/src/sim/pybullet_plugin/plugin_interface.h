#pragma once
// What the simulator's pybullet plugin (dexhand_pybullet_plugin.cpp) exports besides
// pybullet's plugin entry points, for PybulletPhysics (pybullet_physics.cpp), which finds
// them with dlsym in the plugin pybullet loaded. C linkage: they are looked up by name.
//
// The protocol: pybullet's loadPlugin calls initPlugin_dexhand, which takes a slot for
// that physics server and keeps the b3PluginContext's m_physClient (a client on the
// server's own command processor) in it. executePluginCommand with intArgs = [token] tags
// the server's slot with a token the caller chose and returns the slot's index; the caller
// then asks for the client by (slot, token). exitPlugin_dexhand (pybullet's unloadPlugin,
// its disconnect) frees the slot: from then on the lookup returns null.

#include <SharedMemory/PhysicsClientC_API.h>

extern "C" {
/// SHARED_MEMORY_MAGIC_NUMBER of the pybullet headers the plugin was built against (the
/// number its initPlugin returns to pybullet, which refuses the plugin if it is not its own).
typedef int (*DexhandPluginApiVersionFn)(void);
/// The physics client of slot \p slot if it is in use and tagged \p token, else null.
typedef b3PhysicsClientHandle (*DexhandPluginClientFn)(int slot, int token);
}

#define DEXHAND_PLUGIN_API_VERSION_SYMBOL "dexhand_pybullet_plugin_api_version"
#define DEXHAND_PLUGIN_CLIENT_SYMBOL "dexhand_pybullet_plugin_client"
/// pybullet's loadPlugin postFix: the entry points are initPlugin_dexhand and so on.
#define DEXHAND_PLUGIN_POSTFIX "_dexhand"
