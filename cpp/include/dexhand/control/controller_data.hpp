#pragma once
/// \file
/// ControllerData: everything the GraspController keeps between ticks, made once from
/// the hand model (the Model/Data split of Pinocchio and Crocoddyl's createData, STYLE.md):
/// the model workspace, this tick's context, and each law's own state.

#include <array>
#include <cstdint>

#include "dexhand/control/command_shaper.hpp"
#include "dexhand/control/finger_law.hpp"
#include "dexhand/control/force_distribution_bank.hpp"
#include "dexhand/control/grasp_reflex.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/hybrid_law.hpp"
#include "dexhand/control/internal_force_law.hpp"
#include "dexhand/control/object_law.hpp"
#include "dexhand/control/tick_context.hpp"
#include "dexhand/model/hand_data.hpp"

namespace dexhand {

struct ControllerData {
  /// Allocates the model workspace for \p hand.
  explicit ControllerData(const HandModel& hand) : model(hand), tick(model) {}
  ControllerData(const ControllerData&) = delete;
  ControllerData& operator=(const ControllerData&) = delete;

  HandData model;    ///< FK, J, M, C qd, g at this tick's q, qd
  TickContext tick;  ///< this tick's measurements (refers to model)

  // --- The mode machine and its commands.
  Mode mode = Mode::kIdle;
  bool estopped = false;
  bool capture_pending = false;  ///< capture the reference and the posture at the next tick
  double grip_nominal = 0.0;     ///< N
  double close_threshold = 0.0;  ///< N
  double last_state_time = -1e300;  ///< s: of the last accepted state
  std::int64_t last_state_seq = -1;

  // --- References.
  ObjectReference reference;
  JointVector posture = JointVector::Zero();  ///< captured at the mode change (rad)

  // --- The laws' states.
  ObjectLawState object_law;
  InternalForceState internal_force;
  GraspFingerState grasp_fingers;
  GraspReflexState grasp_reflex;
  HybridTasks hybrid;
  /// The laws' outputs; tau_model of the last command is what the tendon force
  /// estimator subtracts next tick, force_command is reported in the status.
  LawOutput law;

  // --- HOLD and MANIPULATE: the last feasible distribution, kept as the fallback.
  std::array<Eigen::Vector3d, kNumFingers> fallback_force = zero_per_finger<Eigen::Vector3d>();
  unsigned fallback_mask = 0;
  bool grasp_established = false;  ///< a feasible distribution since the mode was entered
  unsigned active_mask_prev = 0;
  /// This tick's tendon rows of the distribution (config.tendon_rows), per grasp finger.
  std::array<FingerForceRows, kNumFingers> tendon_rows{};
  /// This tick's grasp_finger_bias per grasp finger in contact, computed once for the
  /// tendon rows and reused by the finger law (valid where bias_mask has the finger).
  std::array<GraspFingerBias, kNumFingers> finger_bias{};
  unsigned bias_mask = 0;

  CommandShaperState shaper;
};

}  // namespace dexhand
