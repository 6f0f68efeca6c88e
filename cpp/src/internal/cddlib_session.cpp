#include "cddlib_session.hpp"

#define GMPRATIONAL 1
#include <cddlib/setoper.h>
#include <cddlib/cdd.h>

namespace dexhand::internal {

std::unique_lock<std::recursive_mutex> cddlib_session() {
  static std::recursive_mutex m;
  static std::once_flag once;
  std::unique_lock<std::recursive_mutex> lock(m);
  std::call_once(once, [] { dd_set_global_constants(); });
  return lock;
}

}  // namespace dexhand::internal
