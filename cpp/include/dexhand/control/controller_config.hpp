#pragma once
/// \file
/// ControllerConfig: every gain, threshold and limit of the GraspController, with
/// defaults for the Utah-MIT hand model and a validate() that names the bad key.

#include <string>

#include "dexhand/control/contact_tracker.hpp"
#include "dexhand/control/slip_reflex.hpp"
#include "dexhand/control/tendon_force_estimator.hpp"
#include "dexhand/model/hand_model.hpp"

namespace dexhand {

struct ControllerConfig {
  double dt = 1e-3;  ///< tick period (s)
  /// The grasped object: a bundled name (block, cassette, card, soda_can, sphere, pen)
  /// or the path of an object URDF.
  std::string object = "block";
  /// Gravity acceleration in the palm frame (m/s^2): the wrist's orientation.
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);

  // --- Tendons and command limits
  double pretension = 2.0;           ///< N in every tendon: the safe command
  double max_tension_rate = 4000.0;  ///< N/s, the fastest tendon of a finger (the finger scaled as a whole)

  // --- The grasp
  /// Fingers that take part in the grasp, bit f for finger f (thumb 1, index 2,
  /// middle 4, ring 8). Seed 004 uses three fingers (thumb, index, middle) for stability.
  unsigned grasp_fingers = 0x7;
  /// Friction coefficient of the force distribution's cones. Keep it below the slip
  /// threshold: forces planned inside |f_t|/f_n <= mu leave the slip reflex for disturbances.
  double mu = 0.3;
  int cone_sides = 8;       ///< sides of the linearised friction pyramids
  double f_min = 0.3;       ///< N: least normal force per contact in the distribution
  double f_max = 12.0;      ///< N: most normal force per contact
  double grip = 2.0;        ///< N: nominal grip (desired normal force of the internal force)

  // --- Computed torque (seed 003, Li, Hsu and Sastry 1989)
  double kp_position = 100.0;  ///< K_u for the object position (1/s^2)
  double kv_position = 20.0;   ///< K_v for the object position (1/s)
  double kp_rotation = 100.0;  ///< K_u for the object orientation (1/s^2)
  double kv_rotation = 20.0;   ///< K_v for the object orientation (1/s)
  double ks_internal = 20.0;   ///< K_s for the internal force error (1/s)
  /// Integral action on the object pose error (1/s^3), an addition to seed 003's law: the
  /// object impedance is scaled by the object's small mass, so an unmodelled pull would
  /// otherwise move the object by m g / (m K_u). 0 gives exactly the designed second-order
  /// error dynamics; stable while ki < kv * kp.
  double ki_position = 0.0;
  double ki_rotation = 0.0;
  /// Fingertip stiffness in HOLD and MANIPULATE (seed 004 sec. 6, F = K dx): each grasp
  /// finger's contact point is pulled toward where it sits on the object's reference
  /// pose. Against an unmodelled pull the grasp is then as stiff as the fingers together
  /// (3 x 300 N/m), not as the object's mass times K_u; 0 leaves seed 003's law alone.
  double grasp_stiffness = 300.0;  ///< N/m per finger
  double grasp_damping = 2.0;      ///< N s/m per finger
  /// Where the fingertip stiffness pulls (issue 14). 0: toward the contact point captured on
  /// the object at HOLD, carried by the reference pose. The round fingertips roll, so that
  /// object-fixed point drifts from the contact as the object moves: in the stepped pinch the
  /// spring then pushes along the motion and the block settles 0.08 x the level past it
  /// (measured: 10.86 mm at 10, 21.61 at 20). 1: toward the current contact point carried by
  /// the object's pose error, target = T_ref T_obj^-1 c, so the spring is F = K dx with dx the
  /// pose error at the contact and does not drift with rolling (10 -> 9.9x mm). 0 is the
  /// default: the other tasks were tuned with it.
  int grasp_stiffness_rolling = 0;
  /// Thin objects (issue 14, the card): when one of three grasp contacts opposes the other
  /// two (normals within 8 deg of antiparallel) across less than this along its normal (m),
  /// the distribution plans it on their line (ForceDistributionBankSettings). 0 = off; the
  /// 2 mm default reaches the 0.76 mm card and no other bundled object.
  double line_contact_thickness = 0.002;
  /// The thin plate's tilt about that line (line_roll_law.hpp, issue 14): a null-space
  /// force on the lone contact's tip centre, -(K e_l + D w_l) (l x r), that rolls the tip to
  /// where the reference's tilt puts its centre (K on the arc e_l |r| at the centre, N/m;
  /// D N s/m per m of |r|). 0 = off (the default: only the pinch task sets it).
  double line_roll_stiffness = 0.0;
  double line_roll_damping = 0.0;
  /// Object-level rotational stiffness added to the wrench the distribution must produce
  /// (N m/rad, N m s/rad): K_u alone is scaled by the object's tiny inertia, and round
  /// fingertips roll, so without it a held block settles a few degrees off. 0 = seed 003.
  double object_rotation_stiffness = 0.3;
  double object_rotation_damping = 0.01;
  double max_internal_correction = 4.0;  ///< N: bound on |K_s integral e_h| (2-norm)
  double max_object_acceleration = 20.0;  ///< m/s^2 (and rad/s^2): bound on the commanded acceleration
  double qp_time_limit_us = 200.0;  ///< bound on one force-distribution solve (us)
  /// Tendon-aware distribution (issue 14): 1 = the distribution's forces keep each tendon
  /// of the grasp fingers within [pretension, T_max - tendon_margin] once the finger's other
  /// torques (model, fingertip stiffness, internal-force correction, posture, joint-limit
  /// push) are paid: the tendon limits are linear in the contact forces (d = A^-1 (b +
  /// Jc^T F)), so they are rows of the QP. 1: hard rows; infeasible with them, solved again
  /// without, and the tendons saturate as before (ControllerStatus::tendon_rows_dropped).
  /// 2 (unfinished, issue 14): soft rows, one solve; where the cones and bounds leave no
  /// forces within every tendon's limits, the forces that exceed them least (the largest
  /// exceedance, ControllerStatus::tendon_violation). Measured in
  /// test_grasp_controller.cpp (DISABLED_Issue14Soft...): 30 of 400 ticks not verified and a
  /// higher peak tension than 1, so it is not the default. 0 = cones only.
  int tendon_rows = 1;
  /// N below T_max kept free for what changes within the tick (the internal-force
  /// integral's step, the rate limit).
  double tendon_margin = 1.0;

  // --- Redundancy: 4 joints per finger, 3 hard-finger constraints -> a null-space posture task
  double posture_kp = 0.05;   ///< N m/rad toward the posture captured at the mode change
  double posture_kd = 0.001;  ///< N m s/rad
  double damping_lambda = 0.005;  ///< m/rad: damping of the per-finger pseudo-inverses

  // --- Free fingers and CLOSE (grasp reflex, seed 004 sec. 6.1)
  double finger_kd = 0.001;           ///< N m s/rad joint damping of fingers not in the grasp
  double close_speed = 0.2;           ///< m/s: fingertip set-point speed toward the object
  double close_stiffness = 300.0;     ///< N/m: fingertip stiffness while closing
  double close_damping = 1.0;         ///< N s/m: fingertip damping while closing
  double close_max_force = 3.0;       ///< N: bound on a closing fingertip force
  double close_threshold = 1.0;       ///< N: thumb normal force that ends closing
  int close_debounce_ticks = 5;

  // --- Hybrid force/position (seed 004 eq. 1) and stiffness control (seed 004 sec. 6)
  double hybrid_stiffness = 300.0;  ///< N/m along position-controlled axes (F = K dx)
  double hybrid_damping = 3.0;      ///< N s/m
  double hybrid_force_gain = 0.5;   ///< proportional correction on the force error (1)

  // --- HYBRID joint tasks (seed 001 P- and T-fingers on the joints; joint_task_law.hpp)
  double joint_hold_kp = 0.3;          ///< N m/rad: position-controlled joints toward their target
  double joint_hold_kd = 0.001;        ///< N m s/rad: their damping
  double joint_torque_damping = 0.0;   ///< N m s/rad: viscous damping on torque-controlled joints

  // --- Input checks and watchdog
  double stale_after = 0.02;        ///< s: a state older than this is stale -> safe command
  double joint_margin = 0.3;        ///< rad: q beyond the limits by more is rejected
  double max_joint_velocity = 60.0;  ///< rad/s: |qd| above is rejected
  double max_tension_reading = 200.0;  ///< N: a tension reading above (or below -5 N) is rejected
  double max_object_distance = 0.5;    ///< m: an object farther from the palm is rejected
  double joint_limit_stiffness = 0.5;  ///< N m/rad: push back near a joint limit

  TendonForceEstimatorConfig estimator;
  SlipReflexConfig slip;
  ContactTrackerConfig contact;

  /// \throws std::invalid_argument naming the key, its value and the allowed range.
  void validate(const HandModel& hand) const;
};

}  // namespace dexhand
