#pragma once
// The Python GraspController: the C++ controller and the hand model it refers to (kept
// alive with it). Shared by bind_control.cpp and bind_sim.cpp (the lock-step loop steps it).
#include <memory>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand::python {

struct PyController {
  std::shared_ptr<const HandModel> hand;
  std::unique_ptr<GraspController> ctrl;
};

}  // namespace dexhand::python
