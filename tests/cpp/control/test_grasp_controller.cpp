// GraspController on a rigid hand-object model (rigid_grasp_plant.hpp, integrated here,
// no simulator): the computed-torque law of seed 003 gives the designed error dynamics,
// second order for the object pose (K_u, K_v) and first order for the internal force
// (K_s); faults end in the safe command and are counted; step() allocates nothing.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dexhand/control/grasp_controller.hpp"
#include "rigid_grasp_plant.hpp"

namespace dexhand {
namespace {

const HandModel& hand() {
  static const HandModel m = HandModel::from_urdf(HandModel::default_urdf_path());
  return m;
}

// A three-finger grasp (thumb, index, middle) of a sphere that touches all three
// fingertips: its centre is the circumcentre of the tip centres, found at a posture
// with well-conditioned finger Jacobians (sigma_min(Jv) ~ 0.034 m/rad).
struct Scenario {
  JointVector q0;
  ObjectModel sphere;
  Eigen::Isometry3d pose0 = Eigen::Isometry3d::Identity();
  std::vector<int> fingers{0, 1, 2};

  Scenario() {
    q0 << -0.224, 0.104, 1.104, 1.254, 0.023, 0.183, 1.342, 0.926, -0.121, 0.09, 1.541, 0.942,
        0.0, 0.5, 0.5, 0.5;
    sphere = testing::sphere_through_fingertips(hand(), q0, fingers, pose0);
  }

  // Tensions that squeeze with 1.5 N along each inward normal and hold gravity.
  TendonVector squeeze_tensions() const {
    return testing::squeeze_tensions(hand(), sphere, pose0, q0, fingers, 1.5);
  }
};

ControllerConfig test_config() {
  ControllerConfig c;
  c.grasp_fingers = 0x7;
  c.joint_limit_stiffness = 0.0;  // the posture is inside the limits; keep the law pure
  c.slip.threshold = 4.0;         // and the grip constant (the slip reflex has its own tests)
  c.max_tension_rate = 1e6;       // and the command unlimited (the limits have their own tests)
  c.ki_position = c.ki_rotation = 0.0;  // seed 003's law as designed: no integral action
  c.grasp_stiffness = c.grasp_damping = 0.0;  // and no fingertip stiffness
  c.object_rotation_stiffness = c.object_rotation_damping = 0.0;  // nor object stiffness
  // No wall-clock bound on a solve: a stall of this shared machine (10-140 ms) cut one
  // short and failed ObjectPoseErrorDecays... in a fresh-clone CI run.
  c.qp_time_limit_us = 0.0;
  return c;
}

// Closed loop: plant + controller, measurements ideal (tension sensors read what the
// tendons carry, T_actual = T_command + bias).
struct Loop {
  Scenario sc;
  ControllerConfig cfg;
  GraspController ctrl;
  testing::RigidGraspPlant plant;
  TendonVector tension;
  TendonVector bias = TendonVector::Zero();
  double t = 0.0;
  std::int64_t seq = 0;
  Eigen::VectorXd last_force;

  explicit Loop(const ControllerConfig& c)
      : cfg(c), ctrl(hand(), sc.sphere, cfg), plant(hand(), sc.sphere, sc.fingers, sc.q0, sc.pose0) {
    tension = sc.squeeze_tensions();
  }
  void tick() {
    const HandCommand& cmd = ctrl.step(plant.hand_state(t, seq++, tension), plant.object_state(t), t);
    tension = cmd.tension + bias;
    last_force = plant.step(hand().tendon_matrix() * tension, cfg.dt);
    t += cfg.dt;
  }
};

TEST(GraspController, ObjectPoseErrorDecaysWithTheDesignedSecondOrderResponse) {
  Loop loop(test_config());
  loop.ctrl.set_mode(Mode::kManipulate);
  loop.tick();
  ASSERT_EQ(loop.ctrl.status().num_contacts, 3) << "faults " << loop.ctrl.status().faults;
  // Reference 3 mm and 0.03 rad away from where the object is: e(0) = -delta, e'(0) = 0.
  Eigen::Isometry3d ref = loop.plant.pose();
  const Eigen::Vector3d delta(0.002, -0.001, 0.002);
  const Eigen::Vector3d rot(0.0, 0.02, -0.02);
  ref.translation() += delta;
  ref.linear() = Eigen::AngleAxisd(rot.norm(), rot.normalized()).toRotationMatrix() * ref.linear();
  ASSERT_TRUE(loop.ctrl.set_object_reference(ref, Eigen::Matrix<double, 6, 1>::Zero(),
                                             Eigen::Matrix<double, 6, 1>::Zero()));
  const Eigen::Vector3d p0 = loop.plant.pose().translation();
  // K_u = 100, K_v = 20: critically damped, w_n = 10 rad/s:
  // e(t) = e(0) (1 + w_n t) exp(-w_n t).
  const double wn = 10.0;
  double worst_p = 0.0, worst_r = 0.0;
  for (int k = 1; k <= 800; ++k) {
    loop.tick();
    const double t = k * 1e-3;
    const double model = (1.0 + wn * t) * std::exp(-wn * t);
    const Eigen::Vector3d e = loop.plant.pose().translation() - ref.translation();
    worst_p = std::max(worst_p, (e - (-delta) * model).norm() / delta.norm());
    const Eigen::Vector3d er =
        Eigen::AngleAxisd(loop.plant.pose().linear() * ref.linear().transpose()).angle() *
        Eigen::AngleAxisd(loop.plant.pose().linear() * ref.linear().transpose()).axis();
    worst_r = std::max(worst_r, (er - (-rot) * model).norm() / rot.norm());
    ASSERT_EQ(loop.ctrl.status().faults, 0u) << "tick " << k << " OSQP status " << loop.ctrl.status().qp_status;
  }
  // Tolerance 5 % of the initial error: the one-tick delay (w_n dt = 1 %), the damped
  // pseudo-inverses (lambda^2 / sigma^2 ~ 2 %) and the estimate-driven internal force
  // correction are the known departures from the ideal continuous law.
  EXPECT_LT(worst_p, 0.05) << "object moved from " << p0.transpose();
  EXPECT_LT(worst_r, 0.05);
  EXPECT_LT((loop.plant.pose().translation() - ref.translation()).norm(), 0.05 * delta.norm());
}

TEST(GraspController, InternalForceErrorDecaysWithTheDesignedFirstOrderResponse) {
  ControllerConfig cfg = test_config();
  cfg.estimator.filter_hz = 0.0;  // the estimate is e_h itself, not a filtered copy
  cfg.ks_internal = 20.0;
  Loop loop(cfg);
  loop.ctrl.set_mode(Mode::kHold);
  for (int k = 0; k < 300; ++k) loop.tick();
  ASSERT_EQ(loop.ctrl.status().num_contacts, 3);
  ASSERT_LT(loop.ctrl.status().internal_force_error_norm, 1e-3);
  // An unmodelled actuator bias that squeezes harder: tendon offsets b with
  // R b = J^T h, h an internal force (G h = 0) of about 0.5 N per contact.
  const ControllerStatus& st = loop.ctrl.status();
  HandData d(hand());
  fingertip_jacobians(hand(), d, loop.plant.q());
  Eigen::Matrix<double, 6, 9> G = Eigen::Matrix<double, 6, 9>::Zero();
  Eigen::Matrix<double, 9, 1> h;
  for (int i = 0; i < 3; ++i) {
    G.block<3, 3>(0, 3 * i).setIdentity();
    const Eigen::Vector3d r = st.contacts[i].point - loop.plant.pose().translation();
    Eigen::Matrix3d S;
    S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    G.block<3, 3>(3, 3 * i) = S;
    h.segment<3>(3 * i) = 0.5 * st.contacts[i].normal;
  }
  h -= G.transpose() * (G * G.transpose()).ldlt().solve(G * h);  // project onto N(G)
  JointVector tau_b = JointVector::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d r = hand().fingertip_radius(i) * st.contacts[i].normal;
    Eigen::Matrix3d S;
    S << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    const Eigen::Matrix<double, 3, 4> Jc =
        d.tip_jacobian[i].topRows<3>() - S * d.tip_jacobian[i].bottomRows<3>();
    tau_b.segment<4>(4 * i) = Jc.transpose() * h.segment<3>(3 * i);
  }
  TendonVector Tb;
  const TendonAllocator alloc(hand(), 2.0);
  alloc.allocate(tau_b, Tb);
  loop.bias = Tb - alloc.pretension_command();  // R * pretension = 0
  // Designed: e_h + K_s integral(e_h) = 0 -> e_h(t) = h exp(-K_s t); in discrete time
  // with the one-tick measurement delay, e_k = h (1 - K_s dt)^(k-1).
  loop.tick();  // the bias acts; the controller sees it at the next tick
  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {
    loop.tick();
    const double model = std::pow(1.0 - cfg.ks_internal * cfg.dt, k - 1);
    const double e = loop.ctrl.status().internal_force_error_norm / h.norm();
    worst = std::max(worst, std::abs(e - model));
  }
  // 5 %: the bias also reaches the estimate through the damped inverse and the posture
  // task's null space, which the ideal law does not have.
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(loop.ctrl.status().internal_force_error_norm, 0.05 * h.norm());
}

TEST(GraspController, EveryFaultSendsThePretensionCountsAndRecovers) {
  Loop loop(test_config());
  loop.ctrl.set_mode(Mode::kHold);
  for (int k = 0; k < 50; ++k) loop.tick();
  const TendonVector safe = TendonVector::Constant(loop.cfg.pretension);
  struct Case {
    const char* name;
    std::uint32_t fault;
    std::function<void(HandState&, ObjectState&, double&)> spoil;
  };
  const std::vector<Case> cases = {
      {"NaN joint angle", kFaultNonFiniteState, [](HandState& s, ObjectState&, double&) { s.q[3] = NAN; }},
      {"infinite tension", kFaultNonFiniteState, [](HandState& s, ObjectState&, double&) { s.tension[9] = INFINITY; }},
      {"joint far outside its limits", kFaultStateOutOfRange, [](HandState& s, ObjectState&, double&) { s.q[5] = 4.0; }},
      {"negative tension reading", kFaultStateOutOfRange, [](HandState& s, ObjectState&, double&) { s.tension[0] = -50.0; }},
      {"stale state", kFaultStaleState, [](HandState&, ObjectState&, double& t) { t += 0.5; }},
      {"object lost", kFaultObjectInvalid, [](HandState&, ObjectState& o, double&) { o.valid = false; }},
      {"object NaN", kFaultObjectInvalid, [](HandState&, ObjectState& o, double&) { o.position[1] = NAN; }},
  };
  for (const Case& c : cases) {
    HandState s = loop.plant.hand_state(loop.t, loop.seq++, loop.tension);
    ObjectState o = loop.plant.object_state(loop.t);
    double t = loop.t;
    c.spoil(s, o, t);
    const std::int64_t rejected = loop.ctrl.status().rejected_inputs;
    const HandCommand& cmd = loop.ctrl.step(s, o, t);
    EXPECT_EQ(cmd.tension, safe) << c.name;
    EXPECT_TRUE(loop.ctrl.status().faults & c.fault) << c.name;
    EXPECT_EQ(loop.ctrl.status().rejected_inputs, rejected + 1) << c.name;
    EXPECT_EQ(loop.ctrl.mode(), Mode::kHold) << c.name;  // a fault is not a mode change
    // Good input again: the controller computes a command again.
    loop.tension = cmd.tension;
    for (int k = 0; k < 30; ++k) loop.tick();
    EXPECT_EQ(loop.ctrl.status().faults, 0u) << c.name;
    EXPECT_NE(loop.ctrl.command().tension, safe) << c.name;
  }
}

TEST(GraspController, EstopHoldsSafeUntilReset) {
  Loop loop(test_config());
  loop.ctrl.set_mode(Mode::kHold);
  for (int k = 0; k < 20; ++k) loop.tick();
  loop.ctrl.estop();
  for (int k = 0; k < 20; ++k) loop.tick();
  EXPECT_EQ(loop.ctrl.mode(), Mode::kSafe);
  EXPECT_EQ(loop.ctrl.command().tension, TendonVector::Constant(2.0));
  loop.ctrl.set_mode(Mode::kHold);  // refused: only reset() leaves SAFE
  loop.tick();
  EXPECT_EQ(loop.ctrl.mode(), Mode::kSafe);
  loop.ctrl.reset();
  EXPECT_EQ(loop.ctrl.mode(), Mode::kIdle);
}

TEST(GraspController, StepAllocatesNothingOver10000Ticks) {
  Loop loop(test_config());
  loop.ctrl.set_mode(Mode::kManipulate);
  for (int k = 0; k < 10; ++k) loop.tick();  // warm-up: first solves, first captures
  long allocations = 0;
  for (int k = 0; k < 10000; ++k) {
    const HandState s = loop.plant.hand_state(loop.t, loop.seq++, loop.tension);
    const ObjectState o = loop.plant.object_state(loop.t);
    {
      testing::AllocationCounter counter;
      loop.ctrl.step(s, o, loop.t);
      allocations += counter.count();
    }
    loop.tension = loop.ctrl.command().tension;
    loop.plant.step(hand().tendon_matrix() * loop.tension, 1e-3);
    loop.t += 1e-3;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(loop.ctrl.status().num_contacts, 3);
  EXPECT_TRUE(loop.ctrl.status().qp_solved && loop.ctrl.status().qp_feasible);
}

// Every mode's tick path allocates nothing: IDLE, CLOSE, HOLD, MANIPULATE, HYBRID (with
// a finger of each role kind), SAFE (entered by command) and ESTOP.
TEST(GraspController, StepAllocatesNothingInAnyMode) {
  enum class Entry { kIdle, kClose, kHold, kManipulate, kHybrid, kSafe, kEstop };
  for (Entry e : {Entry::kIdle, Entry::kClose, Entry::kHold, Entry::kManipulate, Entry::kHybrid,
                  Entry::kSafe, Entry::kEstop}) {
    Loop loop(test_config());
    switch (e) {
      case Entry::kIdle: break;
      case Entry::kClose: loop.ctrl.set_mode(Mode::kClose); break;
      case Entry::kHold: loop.ctrl.set_mode(Mode::kHold); break;
      case Entry::kManipulate: loop.ctrl.set_mode(Mode::kManipulate); break;
      case Entry::kHybrid:
        loop.ctrl.set_mode(Mode::kHybrid);
        for (int f = 0; f < 3; ++f) {
          const FingerRole role = f == 0 ? FingerRole::kFulcrum : f == 1 ? FingerRole::kMover : FingerRole::kFollower;
          ASSERT_TRUE(loop.ctrl.set_finger_task(f, role, role_selection(role), Eigen::Vector3d::Zero(),
                                                Eigen::Vector3d(1.0, 0.0, 0.0)));
        }
        break;
      case Entry::kSafe: loop.ctrl.set_mode(Mode::kSafe); break;
      case Entry::kEstop: loop.ctrl.estop(); break;
    }
    for (int k = 0; k < 10; ++k) loop.tick();  // warm-up: first solves, first captures
    long allocations = 0;
    for (int k = 0; k < 2000; ++k) {
      const HandState s = loop.plant.hand_state(loop.t, loop.seq++, loop.tension);
      const ObjectState o = loop.plant.object_state(loop.t);
      {
        testing::AllocationCounter counter;
        loop.ctrl.step(s, o, loop.t);
        allocations += counter.count();
      }
      loop.tension = loop.ctrl.command().tension;
      loop.plant.step(hand().tendon_matrix() * loop.tension, 1e-3);
      loop.t += 1e-3;
    }
    EXPECT_EQ(allocations, 0) << "entry " << static_cast<int>(e);
    const Mode expect[] = {Mode::kIdle, Mode::kClose, Mode::kHold, Mode::kManipulate,
                           Mode::kHybrid, Mode::kSafe, Mode::kSafe};
    EXPECT_EQ(loop.ctrl.mode(), expect[static_cast<int>(e)]);
    // HOLD and MANIPULATE ran the QP on every tick; SAFE and ESTOP sent the safe command.
    if (e == Entry::kHold || e == Entry::kManipulate) {
      EXPECT_TRUE(loop.ctrl.status().qp_solved);
    }
    if (e == Entry::kSafe || e == Entry::kEstop) {
      EXPECT_GE(loop.ctrl.status().safe_ticks, 2010);
    }
    if (e == Entry::kEstop) {
      EXPECT_EQ(loop.ctrl.status().faults, static_cast<std::uint32_t>(kFaultEstop));
    }
  }
}

// A changed slip threshold (as every TASK_COMMAND carries one) keeps the reflex's
// state: a raised grip and a firing finger stay raised and firing.
TEST(GraspController, ChangingTheSlipThresholdKeepsTheReflexState) {
  ControllerConfig cfg = test_config();
  cfg.slip.threshold = 0.35;
  Loop loop(cfg);
  loop.ctrl.set_mode(Mode::kHold);
  for (int k = 0; k < 10; ++k) loop.tick();
  // A threshold of 1e-3 makes every contact with any tangential force "slip": the reflex fires.
  int k = 0;
  loop.ctrl.set_slip_threshold(1e-3);
  for (; k < 200 && !loop.ctrl.slip_reflex().any_firing(); ++k) loop.tick();
  ASSERT_TRUE(loop.ctrl.slip_reflex().any_firing());
  for (int j = 0; j < 20; ++j) loop.tick();
  const double grip = loop.ctrl.slip_reflex().grip();
  ASSERT_GT(grip, cfg.grip);
  const std::int64_t firings = loop.ctrl.slip_reflex().total_firings();
  loop.ctrl.set_slip_threshold(2e-3);  // changed again (the release level is now 1.6e-3)
  EXPECT_TRUE(loop.ctrl.slip_reflex().any_firing());
  EXPECT_EQ(loop.ctrl.slip_reflex().grip(), grip);
  EXPECT_EQ(loop.ctrl.slip_reflex().total_firings(), firings);
  EXPECT_EQ(loop.ctrl.slip_reflex().config().threshold, 2e-3);
  EXPECT_EQ(loop.ctrl.config().slip.threshold, 2e-3);
}

TEST(GraspController, BadConfigIsRefusedNamingTheKey) {
  ControllerConfig c;
  c.kv_position = -1.0;
  try {
    GraspController ctrl(hand(), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kv_position"), std::string::npos) << e.what();
  }
  c = ControllerConfig();
  c.object = "anvil";
  EXPECT_THROW(GraspController(hand(), c), std::runtime_error);
}

}  // namespace
}  // namespace dexhand

namespace dexhand {
namespace {

// HYBRID (seed 004 eq. 1): the position-controlled axes are stiffness control, F = K dx
// (seed 004 sec. 6).
TEST(GraspController, HybridStiffnessMovesAFreeFingertipToItsTarget) {
  // No object contact (the object is far away): S = diag(1, 1, 1), F = K dx with
  // K = 300 N/m and damping 3 N s/m on a fingertip of a few grams converges to the target.
  Scenario sc;
  ControllerConfig cfg = test_config();
  Eigen::Isometry3d far = sc.pose0;
  far.translation() += Eigen::Vector3d(0.0, 0.0, 0.3);
  GraspController ctrl(hand(), sc.sphere, cfg);
  testing::RigidGraspPlant plant(hand(), sc.sphere, {}, sc.q0, far);
  HandData d(hand());
  forward_kinematics(hand(), d, sc.q0);
  const Eigen::Vector3d target = d.tip_pose[1].block<3, 1>(0, 3) + Eigen::Vector3d(0.0, 0.008, -0.005);
  ctrl.set_mode(Mode::kHybrid);
  ASSERT_TRUE(ctrl.set_finger_task(1, FingerRole::kPFinger, role_selection(FingerRole::kPFinger),
                                   target, Eigen::Vector3d::Zero()));
  TendonVector tension = TendonVector::Constant(2.0);
  double t = 0.0;
  const ObjectState far_object = plant.object_state(0.0);  // the plant's free object would fall
  for (int k = 0; k < 2000; ++k) {
    ObjectState o = far_object;
    o.time = t;
    tension = ctrl.step(plant.hand_state(t, k, tension), o, t).tension;
    plant.step(hand().tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  forward_kinematics(hand(), d, plant.q());
  // Gravity is compensated, so the residual is what the posture task pulls (< 1 mm).
  EXPECT_LT((d.tip_pose[1].block<3, 1>(0, 3) - target).norm(), 1e-3);
}

}  // namespace
}  // namespace dexhand

namespace dexhand {
namespace {

TEST(GraspController, Issue14TendonRowsKeepTheCommandUnderTmaxLessTheMargin) {
  // The rows' ceiling is T_max - tendon_margin (urdf/README.md: T_max 50 N). First the
  // peak tensions this hold commands without the rows at a 2 N and a 4 N grip; then, at
  // 4 N with the margin set so that the ceiling lies half-way between the two (a grip the
  // tendons can carry in part), the rows must keep every commanded tension under the ceiling
  // (to the one-tick lag of the internal-force correction they carry, < 0.5 N), with the
  // QP feasible (rows never dropped), the status' slack >= 0, and the object still held.
  auto run = [](int rows, double margin, double grip, double& t_peak, double& slack_min, std::int64_t& dropped,
                double& pos_err) {
    ControllerConfig cfg = test_config();
    cfg.tendon_rows = rows;
    cfg.tendon_margin = margin;
    Loop loop(cfg);
    loop.ctrl.set_mode(Mode::kHold);
    loop.ctrl.set_grip(grip);
    t_peak = 0.0;
    slack_min = std::numeric_limits<double>::infinity();
    pos_err = 0.0;
    for (int k = 0; k < 600; ++k) {
      loop.tick();
      ASSERT_EQ(loop.ctrl.status().faults, 0u) << "tick " << k << " rows " << rows;
      if (k < 50) continue;
      ASSERT_EQ(loop.ctrl.status().num_contacts, 3);
      t_peak = std::max(t_peak, loop.ctrl.command().tension.maxCoeff());
      slack_min = std::min(slack_min, loop.ctrl.status().tendon_slack);
      pos_err = std::max(pos_err, loop.ctrl.status().position_error.norm());
    }
    dropped = loop.ctrl.status().tendon_rows_dropped_ticks;
  };
  double off_peak = 0.0, on_peak = 0.0, off_slack = 0.0, on_slack = 0.0, off_err = 0.0, on_err = 0.0;
  std::int64_t off_dropped = 0, on_dropped = 0;
  double base_peak = 0.0, base_slack = 0.0, base_err = 0.0;
  std::int64_t base_dropped = 0;
  run(0, 1.0, 2.0, base_peak, base_slack, base_dropped, base_err);  // the default 2 N grip
  run(0, 1.0, 4.0, off_peak, off_slack, off_dropped, off_err);      // a 4 N grip
  ASSERT_GT(off_peak, base_peak + 2.0) << "the grip must load some tendon";
  const double ceiling = 0.5 * (base_peak + off_peak);  // between what 2 N and 4 N need
  run(1, 50.0 - ceiling, 4.0, on_peak, on_slack, on_dropped, on_err);
  EXPECT_LT(on_peak, ceiling + 0.5) << "without the rows: " << off_peak << " N";
  EXPECT_EQ(on_dropped, 0);
  EXPECT_GE(on_slack, -1e-6);
  EXPECT_TRUE(std::isinf(off_slack));  // no rows: +inf by definition
  EXPECT_LT(on_err, 1e-3);             // the sphere is still held where it was (m)
}

}  // namespace
}  // namespace dexhand

namespace dexhand {
namespace {

// DISABLED: unfinished (issue 14, soft tendon rows). Measured (this test, 400 ticks):
// tendon_rows = 2 gives 30 QP failures (not verified within the soft workspaces' budget, so
// the fallback forces) and a commanded peak of 40.0 N against 34.6 N with the hard rows
// dropped; the expectations below are the goal, not met yet.
TEST(GraspController, DISABLED_Issue14SoftTendonRowsExceedTheCeilingLeastInOneSolve) {
  // A ceiling no distribution can keep (T_max - margin 0.5 N above the pretension, below
  // what holding the sphere takes): hard rows (tendon_rows = 1) make the QP infeasible,
  // and the forces are solved again without them, so the tendons get what the 4 N grip
  // asks for. Soft rows (2): every tick one feasible solve, no rows dropped, the largest
  // exceedance reported (tendon_violation, on every tick here), and the commanded peak
  // tension lower than with the rows dropped and within what was reported (+ the one-tick
  // lag of the internal-force correction, 0.5 N as in the test above).
  auto run = [](int rows, double& t_peak, std::int64_t& dropped, std::int64_t& violated, std::int64_t& failures,
                double& violation_max) {
    ControllerConfig cfg = test_config();
    cfg.tendon_rows = rows;
    cfg.pretension = 4.5;
    cfg.tendon_margin = 45.0;  // the ceiling: 5 N, 0.5 N above the pretension
    Loop loop(cfg);
    loop.ctrl.set_mode(Mode::kHold);
    loop.ctrl.set_grip(4.0);
    t_peak = violation_max = 0.0;
    for (int k = 0; k < 400; ++k) {
      loop.tick();
      ASSERT_EQ(loop.ctrl.status().faults, 0u) << "tick " << k << " rows " << rows;
      if (k < 50) continue;
      t_peak = std::max(t_peak, loop.ctrl.command().tension.maxCoeff());
      violation_max = std::max(violation_max, loop.ctrl.status().tendon_violation);
    }
    dropped = loop.ctrl.status().tendon_rows_dropped_ticks;
    violated = loop.ctrl.status().tendon_violation_ticks;
    failures = loop.ctrl.status().qp_failures;
  };
  double hard_peak = 0.0, soft_peak = 0.0, hard_v = 0.0, soft_v = 0.0;
  std::int64_t hard_dropped = 0, soft_dropped = 0, hard_violated = 0, soft_violated = 0, hard_fail = 0, soft_fail = 0;
  run(1, hard_peak, hard_dropped, hard_violated, hard_fail, hard_v);
  run(2, soft_peak, soft_dropped, soft_violated, soft_fail, soft_v);
  const double ceiling = 5.0;
  EXPECT_GT(hard_dropped, 300) << "the ceiling must be out of reach";
  EXPECT_EQ(soft_dropped, 0);
  EXPECT_EQ(soft_fail, 0);
  EXPECT_GT(soft_violated, 300);
  EXPECT_GT(soft_v, 0.0);
  EXPECT_LT(soft_peak, hard_peak - 1.0) << "soft " << soft_peak << " N, rows dropped " << hard_peak << " N";
  EXPECT_LT(soft_peak, ceiling + soft_v + 0.5);
}

}  // namespace
}  // namespace dexhand

// Issue 17: seed 001's enveloping path through step(): HYBRID with fingers on joint tasks
// (P- and T-fingers, joint_task_law) and contacts on inner links, estimated every tick
// from the tensions (LinkContactForceEstimator inside the controller).
namespace dexhand {
namespace {

ControllerConfig envelop_config() {
  ControllerConfig c = test_config();
  c.joint_hold_kp = 0.3;
  c.joint_hold_kd = 0.001;
  c.joint_torque_damping = 0.002;
  return c;
}

// Index and ring as T-fingers (abduction held, flexion torque-controlled), thumb and
// middle as P-fingers, every joint's target the posture q.
void set_envelop_tasks(GraspController& ctrl, const JointVector& q, const FingerVector& tau_t) {
  for (int f = 0; f < kNumFingers; ++f) {
    JointTask t;
    t.position = q.segment<kJointsPerFinger>(f * kJointsPerFinger);
    if (f == 1 || f == 3) {
      t.selection << 1.0, 0.0, 0.0, 0.0;
      t.torque = tau_t;
    }
    ASSERT_TRUE(ctrl.set_finger_joint_task(f, t));
  }
}

std::vector<LinkContactSpec> envelop_contacts() {
  // A middle-link and a distal-link contact on each T-finger (points and normals in the
  // link frame; the normals roughly along the links' palmar side).
  return {{"index_middle", {0.02, 0.0, -0.006}, {0.0, 0.0, -1.0}},
          {"index_distal", {0.015, 0.0, -0.006}, Eigen::Vector3d(0.3, 0.0, -1.0).normalized()},
          {"ring_middle", {0.02, 0.0, -0.006}, {0.0, 0.0, -1.0}},
          {"ring_distal", {0.015, 0.0, -0.006}, Eigen::Vector3d(0.3, 0.0, -1.0).normalized()}};
}

// The joint-task law in closed form: at rest (qd = 0), R T of the command is g + tau* on a
// T-finger's flexion joints and g + kp (q* - q) on held joints (C qd = 0; the joint-limit
// push is off in test_config, nothing clips at these torques).
TEST(GraspController, Issue17JointTasksCommandTheSeed001TorquesAndHolds) {
  Scenario sc;
  const ControllerConfig cfg = envelop_config();
  GraspController ctrl(hand(), sc.sphere, cfg);
  ctrl.set_mode(Mode::kHybrid);
  JointVector target = sc.q0;
  target[4 * 2 + 1] += 0.1;  // the middle finger's mcp held 0.1 rad away
  const FingerVector tau_t(0.0, 0.03, 0.02, 0.01);
  set_envelop_tasks(ctrl, target, tau_t);
  HandState s;
  s.q = sc.q0;
  s.tension = TendonVector::Constant(2.0);
  ObjectState o;
  o.valid = true;
  o.position = sc.pose0.translation();
  const HandCommand& cmd = ctrl.step(s, o, 0.0);
  ASSERT_EQ(ctrl.status().faults, 0u);
  HandData d(hand());
  compute_all_terms(hand(), d, sc.q0, JointVector::Zero());
  JointVector expect = d.gravity;
  for (int f : {1, 3}) expect.segment<3>(4 * f + 1) += tau_t.tail<3>();
  expect[4 * 2 + 1] += cfg.joint_hold_kp * 0.1;
  EXPECT_LT((cmd.joint_torque - expect).cwiseAbs().maxCoeff(), 1e-9);
  // set_finger_task takes a finger back to the Cartesian law: its torque changes.
  ASSERT_TRUE(ctrl.set_finger_task(2, FingerRole::kFree, Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  s.seq = 1;
  s.time = o.time = 1e-3;
  ctrl.step(s, o, 1e-3);
  EXPECT_GT(std::abs(ctrl.command().joint_torque[4 * 2 + 1] - expect[4 * 2 + 1]), 0.02);
  // Bad joint tasks are refused.
  JointTask bad;
  bad.selection[0] = 1.5;
  EXPECT_FALSE(ctrl.set_finger_joint_task(1, bad));
  bad = JointTask{};
  bad.torque[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ctrl.set_finger_joint_task(1, bad));
  EXPECT_FALSE(ctrl.set_finger_joint_task(4, JointTask{}));
}

// The link forces in the status are seed 001 eq. 2 solved for the f_i: tensions built so
// that R T - g = sum_i J_i^T f_i for known forces (one contact per T-finger: 3 unknowns,
// 4 torques, a unique least-squares solution) come back as those forces.
TEST(GraspController, Issue17LinkContactForcesInTheStatusMatchTheForcesBuiltIntoTheTensions) {
  Scenario sc;
  GraspController ctrl(hand(), sc.sphere, envelop_config());
  const std::vector<LinkContactSpec> contacts = {envelop_contacts()[0], envelop_contacts()[3]};
  // The estimator's regularisation made negligible (its defaults, 1e-6 m^2 on the friction,
  // bias these tangential forces by ~2.5 mN, measured): the least-squares solution of a
  // full-rank 4 x 3 system is then the force itself.
  LinkContactForceEstimatorConfig weights;
  weights.friction_weight = 1e-12;
  weights.normal_weight = 1e-16;
  ctrl.configure_link_contacts(contacts, weights);
  ASSERT_NE(ctrl.link_estimator(), nullptr);
  const std::array<Eigen::Vector3d, 2> f_true = {Eigen::Vector3d(0.2, -0.1, 0.8),
                                                 Eigen::Vector3d(-0.1, 0.15, 0.6)};
  HandData d(hand());
  compute_all_terms(hand(), d, sc.q0, JointVector::Zero());
  JointVector tau = d.gravity;
  for (int i = 0; i < 2; ++i) {
    const LinkPointJacobian J = link_point_jacobian(hand(), sc.q0, contacts[i].link, contacts[i].point_in_link);
    tau.segment<kJointsPerFinger>(kJointsPerFinger * J.finger) += J.jacobian.transpose() * f_true[i];
  }
  TendonAllocator alloc(hand(), 2.0);
  HandState s;
  s.q = sc.q0;
  ASSERT_TRUE(alloc.allocate(tau, s.tension));
  ObjectState o;
  o.valid = true;
  o.position = sc.pose0.translation();
  ctrl.set_mode(Mode::kHybrid);
  ctrl.step(s, o, 0.0);
  const ControllerStatus& st = ctrl.status();
  ASSERT_EQ(st.num_link_contacts, 2);
  EXPECT_EQ(st.link_contacts[0].finger, 1);
  EXPECT_EQ(st.link_contacts[1].finger, 3);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT((st.link_contacts[i].force - f_true[i]).norm(), 1e-5) << "contact " << i;
  }
  EXPECT_LT(st.link_torque_residual[1], 1e-8);
  EXPECT_LT(st.link_torque_residual[3], 1e-8);
  // Removing them empties the status.
  ctrl.configure_link_contacts({});
  ctrl.step(s, o, 1e-3);
  EXPECT_EQ(ctrl.status().num_link_contacts, 0);
  EXPECT_THROW(ctrl.configure_link_contacts({{"no_such_link", {0, 0, 0}, {0, 0, 1}}}),
               std::invalid_argument);
}

// The tick of the enveloping path allocates nothing: joint tasks on every finger, four link
// contacts estimated, one of them moved on its link every tick. The plant's fingers touch
// nothing (the object far away, its state fixed), so the joint law holds them where they are.
TEST(GraspController, Issue17EnvelopTicksAllocateNothing) {
  Scenario sc;
  GraspController ctrl(hand(), sc.sphere, envelop_config());
  ctrl.configure_link_contacts(envelop_contacts());
  ctrl.set_mode(Mode::kHybrid);
  set_envelop_tasks(ctrl, sc.q0, FingerVector::Zero());
  Eigen::Isometry3d far = sc.pose0;
  far.translation() += Eigen::Vector3d(0.0, 0.0, 0.3);
  testing::RigidGraspPlant plant(hand(), sc.sphere, {}, sc.q0, far);
  ObjectState o = plant.object_state(0.0);
  TendonVector tension = TendonVector::Constant(2.0);
  double t = 0.0;
  long allocations = 0;
  for (int k = 0; k < 2010; ++k) {
    const HandState s = plant.hand_state(t, k, tension);
    o.time = t;
    {
      testing::AllocationCounter counter;
      ctrl.step(s, o, t);
      ASSERT_TRUE(ctrl.set_link_contact(1, {0.016, 0.0, -0.006}, {0.0, 0.0, -1.0}));
      if (k >= 10) allocations += counter.count();  // after a warm-up of 10 ticks
    }
    tension = ctrl.command().tension;
    plant.step(hand().tendon_matrix() * tension, 1e-3);
    t += 1e-3;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(ctrl.status().num_link_contacts, 4);
  EXPECT_EQ(ctrl.status().faults, 0u);
  EXPECT_EQ(ctrl.status().safe_ticks, 0);
  // Held: every joint within 0.05 rad of its target after 2 s.
  EXPECT_LT((plant.q() - sc.q0).cwiseAbs().maxCoeff(), 0.05);
}

// Issue 19, the daemon's warm step (daemon.warm_step): a second controller of the same
// config, sharing the HandModel, steps on the last state before each real step. The real
// controller's commands must not change by one bit: the expected values are the same
// loop's without the shadow (both with no wall-clock bound on the QP, so that nothing but
// the inputs decides).
TEST(GraspController, Issue19AShadowControllerOnTheSameHandModelChangesNoCommand) {
  ControllerConfig cfg;
  cfg.grasp_fingers = 0x7;
  cfg.qp_time_limit_us = 0.0;
  Loop alone(cfg), warmed(cfg);
  GraspController shadow(hand(), warmed.sc.sphere, cfg);
  HandState last_state;
  ObjectState last_object;
  double last_time = 0.0;
  bool have_last = false;
  const Mode modes[] = {Mode::kClose, Mode::kHold, Mode::kManipulate};
  int warm_steps = 0;
  for (int k = 0; k < 600; ++k) {
    if (k % 200 == 0) {
      alone.ctrl.set_mode(modes[k / 200]);
      warmed.ctrl.set_mode(modes[k / 200]);
    }
    if (k == 450) {  // MANIPULATE towards a reference 2 mm away
      Eigen::Isometry3d ref = alone.plant.pose();
      ref.translation() += Eigen::Vector3d(0.002, 0.0, 0.001);
      ASSERT_TRUE(alone.ctrl.set_object_reference(ref, Eigen::Matrix<double, 6, 1>::Zero(), Eigen::Matrix<double, 6, 1>::Zero()));
      ASSERT_TRUE(warmed.ctrl.set_object_reference(ref, Eigen::Matrix<double, 6, 1>::Zero(), Eigen::Matrix<double, 6, 1>::Zero()));
    }
    if (have_last) {  // as Daemon::warm_step: the real one's mode, its last inputs
      shadow.set_mode(warmed.ctrl.mode());
      (void)shadow.step(last_state, last_object, last_time);
      shadow.clear_slip_events();
      ++warm_steps;
    }
    const HandState s = warmed.plant.hand_state(warmed.t, warmed.seq, warmed.tension);
    const ObjectState o = warmed.plant.object_state(warmed.t);
    last_state = s;
    last_object = o;
    last_time = warmed.t;
    have_last = true;
    alone.tick();
    warmed.tick();
    ASSERT_EQ(alone.ctrl.command().tension, warmed.ctrl.command().tension) << "tick " << k;
    ASSERT_EQ(alone.ctrl.command().joint_torque, warmed.ctrl.command().joint_torque) << "tick " << k;
    ASSERT_EQ(alone.plant.pose().matrix(), warmed.plant.pose().matrix()) << "tick " << k;
  }
  EXPECT_EQ(warm_steps, 599);
  EXPECT_EQ(shadow.mode(), Mode::kManipulate);
  EXPECT_EQ(alone.ctrl.status().num_contacts, 3);  // the grasp held through all three modes
  EXPECT_EQ(alone.ctrl.status().faults, 0u);
}

}  // namespace
}  // namespace dexhand
