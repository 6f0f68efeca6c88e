#pragma once
/// \file
/// GraspController: the 1 kHz tick pipeline of DESIGN.md in one real-time-safe step():
/// model (FK, J, M, C, g) -> contacts -> tendon force estimate -> slip reflex ->
/// force distribution (OSQP) -> control law (computed torque, or hybrid force/position
/// per finger) -> tendon allocation -> limits and watchdog.
///
/// Lifecycle (ros2_control / OSQP style): the constructor parses, allocates and sets up
/// every OSQP workspace (one per subset of the grasp fingers); step() and the command
/// setters allocate nothing, take no lock, throw nothing and do no I/O.
///
/// This file is the mode machine and step(); each stage is its own file: input_check,
/// force_distribution_bank, object_law, internal_force_law, finger_law, grasp_reflex
/// (beside slip_reflex), hybrid_law, command_shaper, over a TickContext, with what
/// persists between ticks in ControllerData.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "dexhand/control/contact_tracker.hpp"
#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/controller_data.hpp"
#include "dexhand/control/force_distribution_bank.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/hybrid_law.hpp"
#include "dexhand/control/input_check.hpp"
#include "dexhand/control/link_contact_force_estimator.hpp"
#include "dexhand/control/slip_reflex.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "dexhand/control/tendon_force_estimator.hpp"
#include "dexhand/model/object_model.hpp"

namespace dexhand {

struct ContactStatus {
  bool in_contact = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< palm frame (m)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< inward (palm frame)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();    ///< estimated, palm frame (N)
  Eigen::Vector3d force_command = Eigen::Vector3d::Zero();  ///< commanded contact force (N)
  double gap = 0.0;         ///< m
  double slip_ratio = 0.0;  ///< |f_t| / f_n of the estimate
  bool near_singular = false;
};

/// A contact on any finger link (configure_link_contacts): its force from the measured
/// tensions (LinkContactForceEstimator, seed 001 eq. 2).
struct LinkContactStatus {
  int finger = 0;                                     ///< model order
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< palm frame (m)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< into the object (palm frame)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();    ///< estimated force on the object (palm frame, N)
};

/// Link contacts at most: every link of every finger.
constexpr int kMaxLinkContacts = kNumFingers * LinkContactForceEstimator::kMaxContactsPerFinger;

struct ControllerStatus {
  double time = 0.0;
  Mode mode = Mode::kIdle;
  bool closing_done = false;      ///< CLOSE: the thumb's normal force passed the threshold
  std::uint32_t faults = 0;       ///< Fault bits of this tick (0 = command computed normally)
  std::array<ContactStatus, kNumFingers> contacts{};
  int num_contacts = 0;           ///< grasp fingers in contact
  double grip = 0.0;              ///< commanded grip (N), after the slip reflex
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  ///< desired - measured (m)
  Eigen::Vector3d rotation_error = Eigen::Vector3d::Zero();  ///< rotation vector (rad)
  Eigen::Matrix<double, 12, 1> internal_force_error = Eigen::Matrix<double, 12, 1>::Zero();
  double internal_force_error_norm = 0.0;  ///< |e_h| (N)
  // Force distribution.
  bool qp_solved = false;         ///< a QP ran this tick
  bool qp_feasible = false;
  int qp_status = 0;              ///< OSQP status value
  int qp_iterations = 0;
  double qp_solve_time_us = 0.0;
  double qp_margin = 0.0;
  bool used_fallback_forces = false;  ///< the QP failed; the last feasible forces were kept
  bool allocation_saturated = false;  ///< some tension was clipped at T_max
  /// Tendon-aware distribution (config.tendon_rows): the least tension left below
  /// T_max - tendon_margin (or above the pretension on the antagonist) by the distributed
  /// forces, over the grasp fingers' tendons (N; +inf when no QP ran with the rows).
  double tendon_slack = 0.0;
  /// Hard tendon rows (tendon_rows = 1) made the QP infeasible: the forces were
  /// distributed without them.
  bool tendon_rows_dropped = false;
  /// The largest exceedance of a tendon's limit by the distributed forces (N of tension,
  /// of T_max - tendon_margin or of the pretension; 0 when every limit is met or no QP ran
  /// with the rows). Soft rows (tendon_rows = 2): the least exceedance the cones and
  /// bounds allow.
  double tendon_violation = 0.0;
  /// The link contacts of configure_link_contacts (the first num_link_contacts entries),
  /// estimated this tick, and per finger |sum J_i^T f_i - tau_ext| (N m, 0 without contacts).
  int num_link_contacts = 0;
  std::array<LinkContactStatus, kMaxLinkContacts> link_contacts{};
  std::array<double, kNumFingers> link_torque_residual{};
  // Counters since construction.
  std::int64_t ticks = 0;
  std::int64_t rejected_inputs = 0;   ///< ticks whose input was rejected
  std::int64_t safe_ticks = 0;        ///< ticks that sent the safe command
  std::int64_t qp_failures = 0;
  std::int64_t slip_firings = 0;
  std::int64_t tendon_rows_dropped_ticks = 0;  ///< ticks with tendon_rows_dropped
  std::int64_t tendon_violation_ticks = 0;     ///< ticks with tendon_violation > 0
  // Stage times of this tick (us): model + contacts + tendon force estimate, slip reflex,
  // force distribution (QP), control law (without the QP), tendons + limits.
  std::array<double, 5> stage_us{};
};

class GraspController {
 public:
  /// \throws std::invalid_argument on a bad config (naming the key); std::runtime_error if
  ///         an OSQP set-up fails.
  GraspController(const HandModel& hand, const ObjectModel& object, const ControllerConfig& config);
  /// The object from config.object (a bundled name or a URDF path).
  GraspController(const HandModel& hand, const ControllerConfig& config);
  ~GraspController();
  GraspController(const GraspController&) = delete;
  GraspController& operator=(const GraspController&) = delete;

  /// \brief One control tick.
  /// \param[in] state  the hand's measurements
  /// \param[in] object the object's measurements (palm frame)
  /// \param[in] time   the controller's clock (s), for staleness and trajectories
  /// \return the command (valid until the next call).
  /// @note Real-time safe: no allocation, no locks, no I/O, never throws.
  const HandCommand& step(const HandState& state, const ObjectState& object, double time) noexcept;

  // --- Commands (mode changes are commands, never side effects). All real-time safe.
  /// Switch mode. SAFE is left only through reset(); entering HOLD or MANIPULATE captures
  /// the object reference at its measured pose.
  void set_mode(Mode mode) noexcept;
  /// ESTOP: SAFE until reset().
  void estop() noexcept;
  /// Leave SAFE (to IDLE) and clear the latched faults.
  void reset() noexcept;
  /// Nominal grip (N), clamped to [f_min, slip.max_grip].
  void set_grip(double grip) noexcept;
  /// MANIPULATE: the desired object trajectory at this instant (palm frame): pose, twist
  /// [v; w] and its derivative. \return false (ignored) on non-finite input.
  bool set_object_reference(const Eigen::Isometry3d& pose, const Eigen::Matrix<double, 6, 1>& twist,
                            const Eigen::Matrix<double, 6, 1>& acceleration) noexcept;
  /// HYBRID: finger \p f's role, selection diagonal (1 = position) in its task frame
  /// [n, t, o], the desired fingertip position (palm frame, m) and the desired force along
  /// the force-controlled axes (task frame, N). \return false on bad input.
  bool set_finger_task(int finger, FingerRole role, const Eigen::Vector3d& selection,
                       const Eigen::Vector3d& position, const Eigen::Vector3d& force) noexcept;
  /// HYBRID: command finger \p f on its joints (seed 001's P- and T-fingers,
  /// joint_task_law.hpp) until the next set_finger_task on it. \return false (ignored) on
  /// non-finite input or a selection outside [0, 1].
  bool set_finger_joint_task(int finger, const JointTask& task) noexcept;
  /// \brief Contacts on any finger link whose forces step() estimates every tick from the
  /// measured tensions (LinkContactForceEstimator: tau_ext = R T - (g + C qd) at the
  /// measured q, seed 001 eq. 2), reported in status().link_contacts. An empty list removes
  /// them. Not real-time: it allocates (call it between ticks, like the constructor).
  /// \throws std::invalid_argument as LinkContactForceEstimator's constructor.
  void configure_link_contacts(const std::vector<LinkContactSpec>& contacts,
                               const LinkContactForceEstimatorConfig& config = {});
  /// Move link contact \p i on its link (LinkContactForceEstimator::set_contact).
  /// @note Real-time safe.
  bool set_link_contact(int i, const Eigen::Vector3d& point_in_link,
                        const Eigen::Vector3d& normal_in_link) noexcept;
  /// The link-contact estimator (nullptr when no link contacts are configured).
  const LinkContactForceEstimator* link_estimator() const noexcept { return link_estimator_.get(); }
  /// Change the slip threshold (|f_t| / f_n), e.g. from TASK_COMMAND.
  void set_slip_threshold(double threshold) noexcept;
  /// Change the CLOSE threshold on the thumb's normal force (N).
  void set_close_threshold(double threshold) noexcept;
  /// \brief Gravity acceleration in the palm frame (m/s^2, dim 3), for a wrist that turns
  /// during a grasp: from the next step() on, g(q) and the object's weight in the object
  /// law (seed 003's w_gravity) use it, as config().gravity does at construction.
  /// \return false (ignored) on a non-finite vector or |g| >= 100 m/s^2 (the config's rule).
  /// Unlike dexhand::set_gravity(HandModel, HandData), this rebuilds no KDL solver: step()
  /// takes its terms from compute_all_terms(), which reads data().model.gravity_vector;
  /// the KDL reference solvers in data().model (joint_dynamics()) keep the start gravity.
  /// @note Real-time safe: no allocation, no locks, no I/O.
  bool set_gravity(const Eigen::Vector3d& gravity_palm) noexcept;

  const ControllerStatus& status() const noexcept { return status_; }
  const HandCommand& command() const noexcept { return command_; }
  Mode mode() const noexcept { return data_.mode; }
  const ControllerConfig& config() const noexcept { return config_; }
  const SlipReflex& slip_reflex() const noexcept { return slip_; }
  /// Clear the slip events after they were published.
  void clear_slip_events() noexcept { slip_.clear_events(); }
  const HandModel& hand() const noexcept { return hand_; }
  const ObjectModel& object() const noexcept { return object_; }
  /// What persists between ticks, and this tick's context (read-only).
  const ControllerData& data() const noexcept { return data_; }

 private:
  void enter_safe(std::uint32_t faults) noexcept;
  /// Model stage: FK, J, M, C, g; contacts; tendon force estimate -> data_.tick.
  void measure(const HandState& s, const ObjectState& o, double time) noexcept;
  /// HOLD and MANIPULATE: object law -> distribution -> internal force -> finger laws.
  /// \return fault bits (kFaultNoFeasibleForces when the grasp is lost to the QP).
  /// \param[out] qp_us wall time of the distribution (us), for stage_us
  std::uint32_t grasp_law(bool manipulate, double& qp_us) noexcept;
  /// The tendon rows of the distribution for the fingers of \p active (data_.tendon_rows).
  void fill_tendon_rows(unsigned active, const ObjectLawOutput& object) noexcept;
  void report() noexcept;

  const HandModel& hand_;
  ObjectModel object_;
  ControllerConfig config_;
  TendonAllocator allocator_;
  TendonForceEstimator estimator_;
  ContactTracker tracker_;
  SlipReflex slip_;
  ForceDistributionBank bank_;
  std::unique_ptr<LinkContactForceEstimator> link_estimator_;
  ControllerData data_;
  HandCommand command_;
  ControllerStatus status_;
};

}  // namespace dexhand
