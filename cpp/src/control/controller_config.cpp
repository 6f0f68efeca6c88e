#include "dexhand/control/controller_config.hpp"

#include "dexhand/control/controller_parameters.hpp"

namespace dexhand {

// Each field against its row of the table, then the rules that tie fields together
// (controller_parameters.hpp): the one place a range is written.
void ControllerConfig::validate(const HandModel& hand) const {
  check_controller_ranges(*this);
  check_controller_rules(*this, hand);
}

}  // namespace dexhand
