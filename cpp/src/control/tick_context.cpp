#include "dexhand/control/tick_context.hpp"

#include "dexhand/control/spd_inverse.hpp"

namespace dexhand {

void TickContext::update_finger_mass_inverses() noexcept {
  for (int f = 0; f < kNumFingers; ++f) finger_mass_inverse[f] = spd_inverse(FingerMatrix(finger_mass(f)));
}

}  // namespace dexhand
