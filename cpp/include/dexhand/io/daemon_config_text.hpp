#pragma once
/// \file
/// The text of the shipped config/daemon.yaml, generated: the daemon section from
/// DaemonSettings' defaults, the controller section row by row from the controller's
/// parameter table (control/controller_parameters.hpp: its doc, range and unit as the
/// comment above each key, ControllerConfig's default as the value). The committed file
/// must equal it (test_daemon_config_text); regenerate it with
///   build/cpp/apps/dexhand-generate-config > config/daemon.yaml

#include <string>

namespace dexhand {

/// \brief config/daemon.yaml as it must be: every key of the daemon's file at its default.
/// Numbers are written so that they read back to the same double.
std::string default_daemon_config_yaml();

}  // namespace dexhand
