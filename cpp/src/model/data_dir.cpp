#include "dexhand/model/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace dexhand {

namespace {

namespace fs = std::filesystem;

bool holds_bundle(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "utah_mit_hand.urdf", ec);
}

// The file of the binary (executable or shared object) that contains this function.
fs::path this_binary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&holds_bundle), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  return ec ? fs::path(info.dli_fname) : p;
}

}  // namespace

std::string bundled_data_dir() {
  if (const char* env = std::getenv("DEXHAND_DATA_DIR"); env != nullptr && *env != '\0') {
    if (holds_bundle(env)) return fs::path(env).string();
    throw std::runtime_error(std::string("DEXHAND_DATA_DIR=") + env +
                             " does not hold utah_mit_hand.urdf");
  }
  std::vector<fs::path> tried;
  const fs::path dir = this_binary().parent_path();
  if (!dir.empty()) {
    for (const fs::path& c : {dir / "urdf", dir / ".." / "urdf", dir / ".." / "share" / "dexhand" / "urdf"}) {
      if (holds_bundle(c)) return c.lexically_normal().string();
      tried.push_back(c.lexically_normal());
    }
    for (fs::path up = dir; !up.empty() && up != up.root_path(); up = up.parent_path()) {
      if (holds_bundle(up / "urdf")) return (up / "urdf").string();
    }
    tried.push_back(dir / "... (every urdf/ above)");
  }
  std::string list;
  for (const auto& t : tried) list += " " + t.string();
  throw std::runtime_error("the bundled model files (utah_mit_hand.urdf) were not found; set "
                           "DEXHAND_DATA_DIR, or install the package data (searched:" + list + ")");
}

}  // namespace dexhand
