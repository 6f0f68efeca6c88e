#pragma once
// The Python GraspController: the C++ controller and the hand model it refers to (kept
// alive with it). Shared by bind_control.cpp and bind_sim.cpp (the lock-step loop steps it).
#include <memory>

#include <pybind11/pybind11.h>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand::python {

struct PyController {
  std::shared_ptr<const HandModel> hand;
  std::unique_ptr<GraspController> ctrl;
};

/// A slip reflex event as Python sees it (GraspController.slip_events, LockStepLoop.slip_events).
inline pybind11::dict slip_event_dict(const SlipEvent& e) {
  pybind11::dict d;
  d["finger"] = e.finger;
  d["ratio"] = e.ratio;
  d["threshold"] = e.threshold;
  d["action"] = e.action == SlipEvent::kRaiseGrip ? "raise_grip" : "release";
  d["grip"] = e.grip_before;
  d["time"] = e.time;
  return d;
}

}  // namespace dexhand::python
