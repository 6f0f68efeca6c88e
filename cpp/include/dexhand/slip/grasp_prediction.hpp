#pragma once
/// \file
/// The predicted constraint state of a grasp a controller holds (seed 000 ch. 5-6 and
/// 3.2 on one tick's contacts): GraspSnapshot is a fixed-size copy of what the analysis
/// needs (the contacts the controller's tracker reports, the object's centre of mass and
/// weight), made in the 1 kHz tick without allocating; predict_constraint_state() runs the
/// analysis on it off the real-time path (it enumerates cones with cddlib and allocates).

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "dexhand/slip/constraint_state.hpp"

namespace dexhand::slip {

/// Contacts a snapshot holds at most (one per finger).
constexpr int kMaxSnapshotContacts = 4;

/// One tick's grasp, palm frame. Trivially copyable in effect (fixed-size Eigen members):
/// a LatestValue of it copies without allocating.
struct GraspSnapshot {
  GraspSnapshot() {
    point.fill(Eigen::Vector3d::Zero());  // Eigen's default constructor leaves them unset
    inward_normal.fill(Eigen::Vector3d::UnitZ());
  }
  std::int64_t state_seq = -1;  ///< the HAND_STATE seq the controller last stepped
  std::int64_t utime = 0;       ///< wall time of the tick (us)
  std::int8_t mode = 0;         ///< the controller's Mode as int
  double grip = 0.0;            ///< commanded grip (N)
  int num_contacts = 0;         ///< grasp fingers in contact (the first num_contacts below)
  std::array<int, kMaxSnapshotContacts> finger{};
  /// Contact points (m) and the tracker's inward unit normals (into the object), palm frame.
  std::array<Eigen::Vector3d, kMaxSnapshotContacts> point{};
  std::array<Eigen::Vector3d, kMaxSnapshotContacts> inward_normal{};
  /// The estimated contact force's component along the inward normal (N).
  std::array<double, kMaxSnapshotContacts> normal_force{};
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< object centre of mass, palm frame (m)
  double mass = 0.0;                                  ///< kg (the object model's)
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< palm frame (m/s^2, the controller's)
};

/// What the analysis assumes beyond the snapshot.
struct PredictionSettings {
  double mu = 0.6;  ///< Coulomb coefficient (eq. 6.2)
  /// c (m): each contact's twisting limit is c F (Bullet's spinning friction), i.e. the
  /// Hertz law beta F^(4/3) of eq. 6.17 with beta = c / F^(1/3) at the contact's force F
  /// (as controlled_pinch.slip_grasp_at); 0: no twisting limit (a point contact).
  double twisting_coefficient = 2.8e-4;
  /// Fingertip stiffness of eq. 5.1 in the contact frame: tangential (x, y), normal (N/m),
  /// about the normal (N m/rad); rotations about the tangents are free (0), as in
  /// controlled_pinch (K_T, K_N, K_TWIST).
  double tangential_stiffness = 1000.0, normal_stiffness = 2000.0, twist_stiffness = 0.05;
  /// Finite step of the unique-twist check (eq. 2.42, m or rad per unit twist) and the
  /// clearance tolerance (m) of the finite-motion narrowing of a multiple-twist result.
  double finite_step = 1e-3, finite_tolerance = 1e-12;
  /// Two contacts whose outward normals are within this angle (deg) of their line are
  /// analysed in the pinch frame with normals along the line (seed 000 sec. 2.5.1's
  /// tolerance band; controlled_pinch.measure_pinch: 0.3 deg, rounded, decided which sense
  /// of the spin about the line was permitted).
  double line_band_deg = 5.0;
};

/// The result, and every input in the analysis frame A (so that it can be run again).
struct GraspPrediction {
  GraspPrediction() {
    point.fill(Eigen::Vector3d::Zero());
    normal.fill(Eigen::Vector3d::UnitZ());
  }
  enum class Status { kAnalysed = 0, kNoGrasp = 1, kFailed = 2 };
  Status status = Status::kNoGrasp;
  std::string error;  ///< kFailed: what the analysis refused
  int num_contacts = 0;
  std::array<int, kMaxSnapshotContacts> finger{};
  std::array<int, kMaxSnapshotContacts> types{};  ///< thesis numbers 1..4
  int code = 0;                                   ///< [2, 3] -> 23
  SlipOutcome outcome = SlipOutcome::kHeld;
  bool finite_blocked = false;  ///< state_motion's eq. 2.43 verdict on a unique twist
  bool narrowed = false;        ///< a multiple-twist result narrowed to one by eq. 2.42
  Twist twist = Twist::Zero();  ///< unit [v; w] at the centre of mass, palm axes
  // The analysis frame A and its inputs.
  bool pinch_frame = false;
  Eigen::Matrix3d frame_axes = Eigen::Matrix3d::Identity();  ///< A's axes in palm (columns)
  Eigen::Vector3d frame_origin = Eigen::Vector3d::Zero();    ///< palm (m)
  std::array<Eigen::Vector3d, kMaxSnapshotContacts> point{};   ///< A (m)
  std::array<Eigen::Vector3d, kMaxSnapshotContacts> normal{};  ///< A, outward
  std::array<double, kMaxSnapshotContacts> normal_force{};     ///< N
  std::array<double, kMaxSnapshotContacts> beta{};             ///< eq. 6.17
  Wrench load = Wrench::Zero();  ///< at A's origin, A's axes
};

/// \brief The SlipGrasp of \p prediction's inputs (points, normals, beta, stiffness, mu:
/// plane local surfaces) and its grasp wrenches (contact frames, [0, 0, -F, 0, 0, 0]):
/// what predict_constraint_state analyses, for a caller that runs the library itself.
SlipGrasp prediction_grasp(const GraspPrediction& prediction, const PredictionSettings& settings,
                           std::vector<Wrench>& grasp_wrenches);

/// \brief The analysis inputs of \p snapshot in its frame A (status kAnalysed, no result
/// yet), or kNoGrasp for fewer than two contacts.
/// \throws std::invalid_argument naming the field: a non-finite number, a normal that is
///         not unit length, a normal force <= 0, a mass < 0, too many contacts.
GraspPrediction prediction_inputs(const GraspSnapshot& snapshot, const PredictionSettings& settings);

/// \brief Seed 000 eq. 5.9 + 6.17 (the constraint state), 3.2 with 2.43 (its motion) and,
/// for more than one twist, eq. 2.42 on T's generators (narrow_by_finite_motion): the
/// predicted constraint state of \p snapshot's grasp. Never throws: a refused input is
/// status kFailed with the reason in error.
/// @note Not real-time safe (allocates; cddlib): call it off the loop.
GraspPrediction predict_constraint_state(const GraspSnapshot& snapshot,
                                         const PredictionSettings& settings) noexcept;

/// \brief Seed 000 eq. 2.42 on a "more than one twist" result (eq. 3.2): of the generators
/// of \p motion's T (its rays, both signs of its lineality vectors), those whose finite
/// motion every touching contact's surface permits at grasp.finite_step (clearance
/// tolerance \p tol, m); \return true and the unit twist in \p twist if exactly one
/// direction is left. The C++ twin of dexhand.slip.narrow_by_finite_motion (same rules).
bool narrow_by_finite_motion(const SlipGrasp& grasp, const ConstraintState& state,
                             const SlipMotion& motion, double tol, Twist& twist);

}  // namespace dexhand::slip
