#pragma once
/// \file
/// SimulatedHand: the per-tick plant models of the simulated Utah-MIT hand between the
/// physics engine and the controller, in one place so that the lock-step loop's glue costs
/// microseconds (issue 5: at least 5x real time with the controller and tendon models).
///
/// One tick, as python/dexhand/sim/simulation.py drives it:
///   sense(true joint states, true object pose and twist (world), contacts)
///     -> the measured HandState and ObjectState (sensor_models.hpp), the truth in the palm frame;
///   [the controller runs; record_status() keeps its status]
///   actuate(command, disturbance)
///     -> records the tick, advances the actuators by dt (tendon_actuators.hpp) and returns
///        the joint torques R T - b qd + tendon friction for the next physics step.
/// The physics engine itself (pybullet) stays with the host.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/model/hand_data.hpp"
#include "dexhand/model/hand_model.hpp"
#include "dexhand/sim/contact_summary.hpp"
#include "dexhand/sim/recorder.hpp"
#include "dexhand/sim/sensor_models.hpp"
#include "dexhand/sim/tendon_actuators.hpp"

namespace dexhand::sim {

struct SimulatedHandOptions {
  ActuatorParams actuators;
  /// Tendon friction as the explicit bristle model (true) or left to the host as an
  /// implicit per-joint friction bound (joint_friction() each tick).
  bool explicit_friction = true;
  SensorParams sensors;
  JointVector joint_bias = JointVector::Zero();    ///< rad, drawn by the host once
  TendonVector tension_bias = TendonVector::Zero();  ///< N, drawn by the host once
  double dt = 1e-3;                                ///< s, the control period
  bool has_object = true;
  bool record_contacts = true;
  /// Ticks between updates of the explicit friction's gains to the posture (M^-1(q)).
  int friction_gain_period = 20;
};

/// The true state of one tick, palm frame (quaternions w, x, y, z).
struct PlantTruth {
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  TendonVector tension = TendonVector::Zero();  ///< actuator tensions at the tick
  Eigen::Vector3d object_position = Eigen::Vector3d::Zero();
  Eigen::Vector4d object_quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  Eigen::Vector3d object_linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();
  ContactSummary contacts;  ///< palm frame
  LinkContacts link_contacts;  ///< palm frame, per hand link (sized by set_contact_groups)
  /// The objects beside the loop object (set_extra_objects), palm frame: object k + 1.
  struct ExtraObject {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector4d quaternion = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
    Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
    LinkContacts link_contacts;  ///< per hand link: the hand's contacts with this object
  };
  std::vector<ExtraObject> extra_objects;
  /// Per object pair (i, j), i < j, objects numbered 0 (the loop object) to m, pairs in
  /// the order (0, 1), (0, 2), .., (1, 2), ..: the contacts of object i's base (row 0: the
  /// force on object j, the merged point on i, the normal into j), palm frame.
  std::vector<LinkContacts> object_contacts;
};

/// Pairs of \p num_objects objects (i < j), in object_pair_index() order.
inline int num_object_pairs(int num_objects) { return num_objects * (num_objects - 1) / 2; }
/// The index of pair (i, j), i < j < num_objects: (0, 1), (0, 2), .., (0, n-1), (1, 2), ...
inline int object_pair_index(int i, int j, int num_objects) {
  return i * num_objects - i * (i + 1) / 2 + (j - i - 1);
}

class SimulatedHand {
 public:
  /// \p hand must outlive this. \throws std::invalid_argument on bad parameters (naming the field).
  SimulatedHand(const HandModel& hand, const SimulatedHandOptions& options);

  /// The palm frame's pose in the world: position (m), quaternion (x, y, z, w) and its
  /// rotation matrix (the host's, so both sides transform with the same numbers).
  void set_wrist(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
                 const Eigen::Matrix3d& rotation);
  /// \brief The palm frame's twist in the world (a wrist that moves, issue 16): the velocity
  /// of its origin (m/s) and its angular velocity (rad/s), world frame. From the next sense()
  /// on, the objects' twists are taken relative to the palm (as a camera on the hand sees
  /// them): v_palm = R^T (v - v_w - w_w x (p - p_w)), w_palm = R^T (w - w_w). Until it is
  /// called, the palm is at rest (a fixed wrist; the twists only rotated, as before).
  void set_wrist_twist(const Eigen::Vector3d& linear, const Eigen::Vector3d& angular);
  /// Contact group (0-3 fingers, 4 palm) of each hand link index of the physics engine;
  /// also sizes the per-link contact truth (channels contact_link_*, one row per link and
  /// the base first). \throws std::logic_error when called again with another link count
  void set_contact_groups(std::vector<int> group_of_link);

  /// \brief Record \p count objects beside the loop object (issue 17: several objects held
  /// at once): each tick their true pose and twist, the hand's contacts with each per link
  /// and the contacts of every object pair (the loop object is object 0; channels
  /// extra_object_*, extra_contact_link_*, object_contact_*). Call after
  /// set_contact_groups and before the first tick; then sense_extra_object() and
  /// sense_object_pair() after each sense(). Not real-time (adds channels).
  /// \throws std::logic_error without a loop object, after the first tick, or if called twice.
  void set_extra_objects(int count);
  int num_extra_objects() const { return static_cast<int>(truth_.extra_objects.size()); }
  /// After sense(): extra object \p k's (0-based) true base pose, quaternion (x, y, z, w)
  /// and twist (world), and the hand's contact points with it (body A the hand).
  /// \throws std::out_of_range for a bad \p k.
  void sense_extra_object(int k, const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
                          const Eigen::Vector3d& linear_velocity, const Eigen::Vector3d& angular_velocity,
                          const ContactPoint* contacts, int num_contacts);
  /// After sense(): the contact points of object pair \p pair (object_pair_index; body A
  /// object i, body B object j). \throws std::out_of_range for a bad \p pair.
  void sense_object_pair(int pair, const ContactPoint* contacts, int num_contacts);

  /// Standard normal draws for the next ticks, one row per tick per sensor (row-major,
  /// SensorParams::*_draws() columns each); the host refills when noise_ticks_left() is 0.
  void set_noise(const Eigen::Ref<const Eigen::MatrixXd>& joint, const Eigen::Ref<const Eigen::MatrixXd>& tension,
                 const Eigen::Ref<const Eigen::MatrixXd>& mocap);
  int noise_ticks_left() const { return noise_rows_ - noise_next_; }
  const SensorParams& sensor_params() const { return options_.sensors; }

  /// Read the truth of tick \p tick at time \p t (world frame in) and run the sensor models.
  /// Object arguments are ignored without an object. \throws std::logic_error when the
  /// noise is exhausted (a host bug).
  void sense(std::int64_t tick, double t, const JointVector& q, const JointVector& qd,
             const Eigen::Vector3d& object_position, const Eigen::Vector4d& object_quaternion_xyzw,
             const Eigen::Vector3d& object_linear_velocity, const Eigen::Vector3d& object_angular_velocity,
             const ContactPoint* contacts, int num_contacts);

  const HandState& hand_state() const { return hand_state_; }
  const ObjectState& object_state() const { return object_state_; }
  const PlantTruth& truth() const { return truth_; }

  /// Keep the controller's status of this tick (channels status_<name>, as recording.py).
  void record_status(const ControllerStatus& status);
  /// Add the status_<name> channels now (record_status adds them at its first call):
  /// a loop that will record statuses calls it before reserve(), so their memory too is
  /// written before the first tick. Idempotent.
  void add_status_channels();

  /// Apply a command for this tick (nullptr: keep the last one), record the tick, advance
  /// the actuators by dt and return the joint torques for the physics step (16, N m).
  /// \param[in] mode the command's mode as an int (-1: none)
  /// \param[in] state_seq the HandState::seq the command answers (-1: not given)
  /// \param[in] force_world, torque_world the disturbance on the object this tick (world)
  const JointVector& actuate(const TendonVector* command, int mode, std::int64_t state_seq,
                             const Eigen::Vector3d& force_world, const Eigen::Vector3d& torque_world);
  const JointVector& actuate(const HandCommand& command, const Eigen::Vector3d& force_world,
                             const Eigen::Vector3d& torque_world);

  /// diag(M^-1(q)) (16, 1/(kg m^2)) at the true posture of the last sense(); the explicit
  /// friction's gains follow it every friction_gain_period ticks.
  JointVector inverse_inertia();
  /// The tendon friction bound per joint (16, N m) of the last actuate().
  const JointVector& joint_friction() const { return joint_friction_; }
  /// The actuators jump to the latched command (the grasp taken as made before now).
  void preload() { actuators_.set_tension(actuators_.commanded()); }
  /// The first command jumps the actuators to it (Simulation(preload=True)).
  void set_preload_first_command(bool on) { preload_first_ = on; }

  const TendonActuators& actuators() const { return actuators_; }
  std::int64_t stale_commands() const { return stale_commands_; }
  const Recorder& recorder() const { return recorder_; }
  std::int64_t ticks_recorded() const { return rows_; }
  /// Reserve the recording's memory for \p ticks more ticks (no reallocation in the loop).
  void reserve(std::size_t ticks) { recorder_.reserve(static_cast<std::size_t>(rows_) + ticks); }
  /// Forget the rows recorded so far (their memory is kept): a long run takes its rows in
  /// chunks (recording(), then this) and its recording stays bounded.
  void clear_recording() {
    recorder_.clear();
    rows_ = 0;
  }
  /// From now on write every tick to \p path (Recorder::open_stream) and keep only the
  /// current tick in memory: a run of hours streams at a constant cost per tick. For hosts
  /// that record no controller status (dexhand sim --lcm).
  void stream_recording(const std::string& path, const std::string& meta_json) {
    recorder_.open_stream(path, meta_json);
    clear_recording();
  }
  void close_recording_stream() { recorder_.close_stream(); }
  std::size_t streamed_ticks() const { return recorder_.streamed_rows(); }

 private:
  void add_channels();
  void record(const TendonVector& sent, int mode, const Eigen::Vector3d& force_world,
              const Eigen::Vector3d& torque_world);
  void record_extra_objects();

  SimulatedHandOptions options_;
  const HandModel& hand_;
  HandData data_;
  JointVector q_lower_, q_upper_;
  TendonActuators actuators_;
  ElastoPlasticFriction friction_;
  JointSensors joint_sensors_;
  TensionSensors tension_sensors_;
  MotionCapture mocap_;
  std::vector<int> group_of_link_;

  Eigen::Vector3d wrist_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d wrist_xyzw_ = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
  Eigen::Matrix3d wrist_rotation_ = Eigen::Matrix3d::Identity();
  bool wrist_moves_ = false;  ///< set_wrist_twist was called
  Eigen::Vector3d wrist_linear_ = Eigen::Vector3d::Zero();   ///< world, m/s
  Eigen::Vector3d wrist_angular_ = Eigen::Vector3d::Zero();  ///< world, rad/s

  Eigen::MatrixXd noise_joint_, noise_tension_, noise_mocap_;  // rows: draws, cols: ticks
  int noise_rows_ = 0;
  int noise_next_ = 0;

  std::int64_t tick_ = 0;
  double time_ = 0.0;
  bool preload_first_ = true;
  HandState hand_state_;
  ObjectState object_state_;
  PlantTruth truth_;
  JointVector joint_friction_ = JointVector::Zero();
  JointVector tau_ = JointVector::Zero();
  std::int64_t stale_commands_ = 0;
  std::int64_t rows_ = 0;

  Recorder recorder_;
  struct Channels {
    int t, q, qd, q_true, qd_true, tension, tension_true, torque_true, torque_applied, command, applied,
        friction, mode, rejected;
    int object_position, object_quaternion, object_position_true, object_quaternion_true,
        object_linear_velocity_true, object_angular_velocity_true, disturbance_force,
        disturbance_torque;
    int contact_force, contact_normal_force, contact_count, contact_point;
    int link_force = -1, link_normal_force = -1, link_count = -1;
    int extra_position = -1, extra_quaternion = -1, extra_linear_velocity = -1,
        extra_angular_velocity = -1, extra_link_force = -1, extra_link_normal_force = -1,
        extra_link_count = -1;
    int pair_force = -1, pair_point = -1, pair_normal = -1, pair_normal_force = -1, pair_count = -1;
  } ch_{};
  std::vector<int> status_channels_;
};

}  // namespace dexhand::sim
