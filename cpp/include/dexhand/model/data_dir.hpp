#pragma once
/// \file
/// Where the bundled model files (urdf/: the hand, its tendon routing, objects/) are
/// found at run time, so that an installed library or daemon never reads the build
/// machine's source tree:
///   1. the directory in the environment variable DEXHAND_DATA_DIR, if set;
///   2. the installed package data beside the binary that holds this code (found with
///      dladdr): <dir>/urdf (the Python package: dexhand/_core.so + dexhand/urdf),
///      <dir>/../urdf (dexhand/bin/dexhand-daemon) and <dir>/../share/dexhand/urdf (a
///      prefix install: bin/ + share/dexhand/);
///   3. the source tree: the first urdf/ above the binary's directory (build trees live
///      inside it: build/tests/cpp/test_x -> urdf/).
/// A directory counts only if it holds utah_mit_hand.urdf.

#include <string>

namespace dexhand {

/// \brief The bundled data directory (its urdf/ folder), searched as above on every call.
/// \throws std::runtime_error listing the places searched if none holds the files, or if
///         DEXHAND_DATA_DIR is set to a directory without them (naming it).
std::string bundled_data_dir();

}  // namespace dexhand
