#include "dexhand/control/grasp_controller.hpp"

#include "dexhand/control/command_shaper.hpp"
#include "dexhand/control/line_roll_law.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dexhand {

namespace {

using Clock = std::chrono::steady_clock;
using Vec6 = Eigen::Matrix<double, 6, 1>;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

int popcount(unsigned m) {
  int n = 0;
  for (; m; m &= m - 1) ++n;
  return n;
}

ForceDistributionBankSettings bank_settings(const ControllerConfig& c) {
  ForceDistributionBankSettings s;
  s.grasp_fingers = c.grasp_fingers;
  s.mu = c.mu;
  s.cone_sides = c.cone_sides;
  s.time_limit_us = c.qp_time_limit_us;
  s.f_min = c.f_min;
  s.f_max = c.f_max;
  s.finger_rows = c.tendon_rows != 0;
  s.soft_rows = c.tendon_rows == 2;
  s.line_contact_thickness = c.line_contact_thickness;
  return s;
}

const ControllerConfig& validated(const ControllerConfig& c, const HandModel& hand) {
  c.validate(hand);
  return c;
}

ObjectModel load_object(const std::string& name) {
  const bool is_path = name.find('/') != std::string::npos ||
                       (name.size() > 5 && name.compare(name.size() - 5, 5, ".urdf") == 0);
  return is_path ? ObjectModel::from_urdf(name) : ObjectModel::bundled(name);
}

}  // namespace

GraspController::GraspController(const HandModel& hand, const ObjectModel& object,
                                 const ControllerConfig& config)
    : hand_(hand),
      object_(object),
      config_(validated(config, hand)),
      allocator_(hand, config.pretension),
      estimator_(config.estimator),
      tracker_(config.contact),
      slip_(config.slip),
      bank_(bank_settings(config_)),
      data_(hand) {
  dexhand::set_gravity(hand, data_.model, config_.gravity);
  if (!(object_.mass > 0.0)) throw std::invalid_argument("GraspController: object mass must be > 0");
  data_.tick.dt = config_.dt;
  data_.grip_nominal = config_.grip;
  data_.close_threshold = config_.close_threshold;
  data_.shaper.tension_prev = allocator_.pretension_command();
  command_.tension = data_.shaper.tension_prev;
  command_.mode = Mode::kIdle;
  slip_.reset(data_.grip_nominal);
  status_.grip = data_.grip_nominal;
}

GraspController::GraspController(const HandModel& hand, const ControllerConfig& config)
    : GraspController(hand, load_object(config.object), config) {}

GraspController::~GraspController() = default;

// ---------------------------------------------------------------- commands

void GraspController::set_mode(Mode mode) noexcept {
  if (data_.mode == Mode::kSafe && mode != Mode::kSafe) return;  // only reset() leaves SAFE
  if (mode == data_.mode) return;
  data_.mode = mode;
  data_.internal_force.reset();
  data_.object_law.reset();
  data_.grasp_fingers.reset();
  data_.grasp_established = false;
  // The reference and the posture are captured from the next tick's measurements.
  data_.capture_pending = true;
  if (mode == Mode::kClose) data_.grasp_reflex.reset();
}

void GraspController::estop() noexcept {
  data_.estopped = true;
  data_.mode = Mode::kSafe;
}

void GraspController::reset() noexcept {
  data_.estopped = false;
  if (data_.mode == Mode::kSafe) data_.mode = Mode::kIdle;
  data_.internal_force.reset();
  data_.fallback_mask = 0;
  estimator_.reset();
  if (link_estimator_) link_estimator_->reset();
  tracker_.reset();
  slip_.reset(data_.grip_nominal);
}

void GraspController::set_grip(double grip) noexcept {
  if (!std::isfinite(grip)) return;
  data_.grip_nominal = std::clamp(grip, config_.f_min, config_.slip.max_grip);
}

void GraspController::set_slip_threshold(double threshold) noexcept {
  if (std::isfinite(threshold) && threshold > 0.0) {
    config_.slip.threshold = threshold;
    slip_.set_threshold(threshold);  // the reflex keeps its firing state and grip
  }
}

void GraspController::set_close_threshold(double threshold) noexcept {
  if (std::isfinite(threshold) && threshold > 0.0) data_.close_threshold = threshold;
}

bool GraspController::set_gravity(const Eigen::Vector3d& gravity_palm) noexcept {
  if (!gravity_palm.allFinite() || !(gravity_palm.norm() < 100.0)) return false;
  config_.gravity = gravity_palm;
  data_.model.gravity_vector = gravity_palm;
  return true;
}

bool GraspController::set_object_reference(const Eigen::Isometry3d& pose, const Vec6& twist,
                                           const Vec6& acceleration) noexcept {
  if (!pose.matrix().allFinite() || !twist.allFinite() || !acceleration.allFinite()) return false;
  data_.reference.pose = pose;
  data_.reference.twist = twist;
  data_.reference.acceleration = acceleration;
  if (data_.capture_pending) {
    data_.posture = data_.tick.q;
    data_.capture_pending = false;  // an explicit reference wins over the captured pose
  }
  return true;
}

bool GraspController::set_finger_task(int finger, FingerRole role, const Eigen::Vector3d& selection,
                                      const Eigen::Vector3d& position,
                                      const Eigen::Vector3d& force) noexcept {
  if (finger < 0 || finger >= kNumFingers || !selection.allFinite() || !position.allFinite() ||
      !force.allFinite() || (selection.array() < 0.0).any() || (selection.array() > 1.0).any()) {
    return false;
  }
  HybridTasks& t = data_.hybrid;
  t.role[finger] = role;
  t.selection[finger] = selection;
  t.position[finger] = position;
  t.force[finger] = force;
  t.on_joints[finger] = false;
  return true;
}

bool GraspController::set_finger_joint_task(int finger, const JointTask& task) noexcept {
  if (finger < 0 || finger >= kNumFingers || !task.selection.allFinite() ||
      !task.position.allFinite() || !task.torque.allFinite() ||
      (task.selection.array() < 0.0).any() || (task.selection.array() > 1.0).any()) {
    return false;
  }
  data_.hybrid.joint[finger] = task;
  data_.hybrid.on_joints[finger] = true;
  return true;
}

void GraspController::configure_link_contacts(const std::vector<LinkContactSpec>& contacts,
                                              const LinkContactForceEstimatorConfig& config) {
  if (contacts.empty()) {
    link_estimator_.reset();
  } else {
    LinkContactForceEstimatorConfig c = config;
    c.dt = config_.dt;
    link_estimator_ = std::make_unique<LinkContactForceEstimator>(hand_, contacts, c);
  }
  status_.num_link_contacts = 0;
}

bool GraspController::set_link_contact(int i, const Eigen::Vector3d& point_in_link,
                                       const Eigen::Vector3d& normal_in_link) noexcept {
  return link_estimator_ && link_estimator_->set_contact(i, point_in_link, normal_in_link);
}

// ---------------------------------------------------------------- the safe command

void GraspController::enter_safe(std::uint32_t faults) noexcept {
  status_.faults |= faults;
  ++status_.safe_ticks;
  safe_command(allocator_, data_.shaper, command_);
  data_.internal_force.reset();
  data_.tick.have_prev_jacobian = false;
  data_.law.tau_model.setZero();
}

// ---------------------------------------------------------------- model and contacts

void GraspController::measure(const HandState& s, const ObjectState& o, double time) noexcept {
  TickContext& ctx = data_.tick;
  ctx.time = time;
  ctx.q = s.q;
  ctx.qd = s.qd;
  compute_all_terms(hand_, data_.model, ctx.q, ctx.qd);
  ctx.update_finger_mass_inverses();
  const HandData& d = data_.model;
  if (o.valid && o.quaternion.allFinite() && o.position.allFinite()) {
    const Eigen::Quaterniond quat(o.quaternion[0], o.quaternion[1], o.quaternion[2], o.quaternion[3]);
    ctx.object_pose.linear() = quat.normalized().toRotationMatrix();
    ctx.object_pose.translation() = o.position;
    ctx.object_twist << o.linear_velocity, o.angular_velocity;
  }
  // Contact points and their Jacobians (grasp/fingertip_contact.hpp); the estimator
  // reads the linear rows at the point that touches.
  std::array<FingerJacobian, kNumFingers> J = d.tip_jacobian;
  for (int f = 0; f < kNumFingers; ++f) {
    ctx.tip[f] = d.tip_pose[f].block<3, 1>(0, 3);
    const double radius = hand_.fingertip_radius(f);
    ctx.contact[f] = fingertip_contact(object_, ctx.object_pose, ctx.tip[f], radius);
    ctx.Jc_prev[f] = ctx.Jc[f];
    ctx.Jc[f] = contact_point_jacobian(d.tip_jacobian[f], ctx.contact[f].normal, radius);
    J[f].topRows<3>() = ctx.Jc[f];
  }
  // Seed 004 sec. 6: fingertip force from the tendon tensions, less the torques of the
  // fingers' own dynamics that the last command asked for (gravity alone after a gap).
  if (!ctx.have_prev_jacobian) data_.law.tau_model = d.gravity + d.coriolis;
  estimator_.update_from_inverse(hand_.tendon_matrix(), s.tension, data_.law.tau_model, J,
                                 ctx.finger_mass_inverse);
  for (int f = 0; f < kNumFingers; ++f) {
    ctx.force[f] = estimator_.force(f);
    ctx.near_singular[f] = estimator_.near_singular(f);
  }
  // Seed 001 eq. 2 on any link: the external torque R T - (g + C qd) at this tick's q.
  if (link_estimator_) link_estimator_->update(ctx.q, s.tension, d.gravity + d.coriolis);
  tracker_.update(ctx.contact, ctx.force);
  for (int f = 0; f < kNumFingers; ++f) {
    ctx.in_contact[f] = tracker_.in_contact(f);
    ctx.normal_force[f] = tracker_.normal_force(f);
  }
}

// ---------------------------------------------------------------- HOLD and MANIPULATE

std::uint32_t GraspController::grasp_law(bool manipulate, double& qp_us) noexcept {
  const TickContext& ctx = data_.tick;
  LawOutput& out = data_.law;
  unsigned active = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    if ((config_.grasp_fingers & (1u << f)) && ctx.in_contact[f]) active |= 1u << f;
  }
  status_.num_contacts = popcount(active);
  if (active != data_.active_mask_prev) data_.internal_force.reset();
  data_.active_mask_prev = active;
  if (popcount(active) < 2) {
    // Lost the grasp (or never had it): close again toward the object.
    data_.grasp_reflex.reopen();
    grasp_reflex(ctx, config_, data_.close_threshold, data_.posture, data_.grasp_reflex, out);
    return 0;
  }
  // --- Object: seed 003 computed torque on the object trajectory.
  ObjectLawOutput object;
  object_law(ctx, config_, object_, data_.reference, manipulate, data_.object_law, object);
  status_.position_error = -object.position_error;
  status_.rotation_error = -object.rotation_error;

  // --- The thin plate's tilt about the finger line, on the tips' rolling (line_roll_law.hpp).
  line_roll_forces(ctx, config_, active, object, data_.reference.twist.tail<3>(),
                   data_.grasp_fingers.centre_force);

  // --- The forces that produce the object's wrench, within the tendons' limits.
  const bool rows = config_.tendon_rows != 0;
  data_.bias_mask = 0;
  if (rows) fill_tendon_rows(active, object);
  const BankSolve r = bank_.distribute(active, ctx.contact, ctx.object_pose, ctx.grip,
                                       object.wrench, out.force_command,
                                       rows ? &data_.tendon_rows : nullptr);
  qp_us = r.call_time_us;
  status_.tendon_slack = r.row_slack;
  status_.tendon_rows_dropped = r.rows_dropped;
  if (r.rows_dropped) ++status_.tendon_rows_dropped_ticks;
  status_.tendon_violation = r.row_violation;
  if (r.row_violation > 0.0) ++status_.tendon_violation_ticks;
  if (r.solved) {
    status_.qp_solved = true;
    status_.qp_feasible = r.feasible;
    status_.qp_status = r.osqp_status;
    status_.qp_iterations = r.iterations;
    status_.qp_solve_time_us = r.solve_time_us;
    status_.qp_margin = r.margin;
  }
  if (r.feasible) {
    data_.grasp_established = true;
    for (int f = 0; f < kNumFingers; ++f) {
      if (active & (1u << f)) data_.fallback_force[f] = out.force_command[f];
    }
    data_.fallback_mask = active;
  } else {
    ++status_.qp_failures;
    if (data_.fallback_mask == active) {
      // Keep the last feasible forces; the slip reflex raises the grip.
      status_.used_fallback_forces = true;
      out.force_command = data_.fallback_force;
    } else if (!data_.grasp_established) {
      // Still acquiring (e.g. a contact set that cannot hold the object yet): keep closing.
      data_.grasp_reflex.reopen();
      grasp_reflex(ctx, config_, data_.close_threshold, data_.posture, data_.grasp_reflex, out);
      return 0;
    } else {
      return kFaultNoFeasibleForces;
    }
  }
  // --- Internal force (seed 003, K_s).
  InternalForceOutput internal;
  internal_force_law(ctx, config_, active, out.force_command, status_.allocation_saturated,
                     data_.internal_force, internal);
  status_.internal_force_error = internal.error;
  status_.internal_force_error_norm = internal.error.norm();
  // --- Hand: seed 003 computed torque, finger by finger (M is block diagonal).
  for (int f = 0; f < kNumFingers; ++f) {
    if (active & (1u << f)) {
      if (data_.bias_mask & (1u << f)) {
        grasp_finger_law(ctx, f, data_.finger_bias[f], internal.correction, out);
      } else {
        grasp_finger_law(ctx, config_, f, data_.reference, object, internal.correction,
                         data_.posture, data_.grasp_fingers, out);
      }
      continue;
    }
    // A grasp finger out of contact closes toward the object while the others hold.
    if (config_.grasp_fingers & (1u << f)) out.force_command[f].setZero();
    free_finger_law(ctx, config_, f, data_.posture, out);
  }
  return 0;
}

void GraspController::fill_tendon_rows(unsigned active, const ObjectLawOutput& object) noexcept {
  // Per joint j of finger f: d_j = T_flexor - T_extensor = (A_f^-1 tau_f)_j with
  // tau_f = b_f + Jc^T F (finger_law.hpp: F the distributed force; b_f the model torque,
  // the posture, the joint-limit push and Jc^T of the stiffness force less last tick's
  // internal-force correction). The allocator puts the smaller tension of the pair at the
  // pretension, so -(T_max,e - p - margin) <= d_j <= T_max,f - p - margin keeps both.
  constexpr int J = kJointsPerFinger;
  const TickContext& ctx = data_.tick;
  const JointVector push = joint_limit_torque(hand_, config_, ctx.q);
  const auto& Ainv = allocator_.difference_map();
  const double margin = config_.tendon_margin;
  for (int f = 0; f < kNumFingers; ++f) {
    if (!(active & (1u << f))) continue;
    GraspFingerBias& b = data_.finger_bias[f];
    grasp_finger_bias(ctx, config_, f, data_.reference, object, data_.posture, data_.grasp_fingers, b);
    data_.bias_mask |= 1u << f;
    const int o = f * J;
    const Eigen::Matrix<double, J, J> Af = Ainv.block<J, J>(o, o);
    const Eigen::Vector3d corr = config_.ks_internal * data_.internal_force.integral.segment<3>(3 * f);
    const FingerVector tau_b = b.model + b.posture + push.segment<J>(o) +
                               ctx.Jc[f].transpose() * (b.stiffness_force - corr);
    FingerForceRows& rows = data_.tendon_rows[f];
    rows.map.noalias() = Af * ctx.Jc[f].transpose();
    const FingerVector d0 = Af * tau_b;
    for (int j = 0; j < J; ++j) {
      const int joint = o + j;
      rows.hi[j] = std::max(0.0, allocator_.headroom(2 * joint) - margin) - d0[j];
      rows.lo[j] = -std::max(0.0, allocator_.headroom(2 * joint + 1) - margin) - d0[j];
    }
  }
}

// ---------------------------------------------------------------- the tick

void GraspController::report() noexcept {
  status_.closing_done = data_.grasp_reflex.done;
  for (int f = 0; f < kNumFingers; ++f) {
    ContactStatus& c = status_.contacts[f];
    c.in_contact = tracker_.in_contact(f);
    c.point = tracker_.contact(f).point;
    c.normal = tracker_.contact(f).normal;
    c.gap = tracker_.contact(f).gap;
    c.force = estimator_.force(f);
    c.force_command = data_.law.force_command[f];
    c.slip_ratio = SlipReflex::slip_ratio(c.force, c.normal);
    c.near_singular = estimator_.near_singular(f);
  }
  if (!link_estimator_) return;
  const LinkContactForceEstimator& e = *link_estimator_;
  status_.num_link_contacts = e.num_contacts();
  for (int i = 0; i < e.num_contacts(); ++i) {
    LinkContactStatus& c = status_.link_contacts[i];
    c.finger = e.finger(i);
    c.point = e.point(i);
    c.normal = e.normal(i);
    c.force = e.force(i);
  }
  for (int f = 0; f < kNumFingers; ++f) status_.link_torque_residual[f] = e.torque_residual(f);
}

const HandCommand& GraspController::step(const HandState& state, const ObjectState& object,
                                         double time) noexcept {
  const auto t0 = Clock::now();
  status_.faults = 0;
  status_.qp_solved = false;
  status_.used_fallback_forces = false;
  status_.tendon_rows_dropped = false;
  status_.tendon_violation = 0.0;
  status_.tendon_slack = std::numeric_limits<double>::infinity();
  status_.stage_us.fill(0.0);
  ++status_.ticks;
  command_.time = time;
  command_.seq = status_.ticks;
  command_.state_seq = state.seq;
  if (data_.estopped) data_.mode = Mode::kSafe;
  const Mode mode = data_.mode;
  command_.mode = mode;
  status_.mode = mode;
  status_.time = time;

  if (mode == Mode::kSafe) {
    enter_safe(data_.estopped ? static_cast<std::uint32_t>(kFaultEstop) : 0u);
    return command_;
  }
  const std::uint32_t input_faults = check_input(hand_, config_, mode_needs_object(mode), state,
                                                 object, time, data_.last_state_time);
  if (input_faults) {
    ++status_.rejected_inputs;
    enter_safe(input_faults);
    return command_;
  }
  data_.last_state_time = state.time;
  data_.last_state_seq = state.seq;

  measure(state, object, time);
  TickContext& ctx = data_.tick;
  if (data_.capture_pending) {
    data_.reference.pose = ctx.object_pose;
    data_.reference.twist.setZero();
    data_.reference.acceleration.setZero();
    data_.posture = ctx.q;
    data_.capture_pending = false;
  }
  const auto t1 = Clock::now();
  status_.stage_us[0] = std::chrono::duration<double, std::micro>(t1 - t0).count();

  // Slip reflex (seed 004 sec. 6.1) on the estimated forces of the grasp fingers in contact.
  std::array<Eigen::Vector3d, kNumFingers> normal;
  std::array<bool, kNumFingers> judged;
  const bool reflex_on = mode == Mode::kHold || mode == Mode::kManipulate;
  for (int f = 0; f < kNumFingers; ++f) {
    normal[f] = ctx.contact[f].normal;
    judged[f] = ctx.in_contact[f] && reflex_on && (config_.grasp_fingers & (1u << f));
  }
  const std::int64_t firings_before = slip_.total_firings();
  status_.grip = slip_.update(ctx.force, normal, judged, data_.grip_nominal, config_.dt, time);
  ctx.grip = status_.grip;
  status_.slip_firings += slip_.total_firings() - firings_before;
  const auto t2 = Clock::now();
  status_.stage_us[1] = std::chrono::duration<double, std::micro>(t2 - t1).count();

  LawOutput& out = data_.law;
  out.tau.setZero();
  std::uint32_t law_faults = 0;
  double qp_us = 0.0;
  switch (mode) {
    case Mode::kIdle: out.tau_model = data_.model.gravity; break;
    case Mode::kClose:
      grasp_reflex(ctx, config_, data_.close_threshold, data_.posture, data_.grasp_reflex, out);
      break;
    case Mode::kHold: law_faults = grasp_law(false, qp_us); break;
    case Mode::kManipulate: law_faults = grasp_law(true, qp_us); break;
    case Mode::kHybrid: hybrid_law(ctx, config_, data_.posture, data_.hybrid, out, &allocator_); break;
    case Mode::kSafe: break;
  }
  status_.stage_us[2] = qp_us;
  const auto t3 = Clock::now();
  status_.stage_us[3] = std::chrono::duration<double, std::micro>(t3 - t2).count() - qp_us;
  if (law_faults) {
    enter_safe(law_faults);
  } else if (mode == Mode::kIdle) {
    safe_command(allocator_, data_.shaper, command_);  // pretension, nothing controlled
  } else {
    const std::uint32_t f = shape_command(hand_, config_, allocator_, ctx.q, out.tau, data_.shaper,
                                          command_, status_.allocation_saturated);
    if (f) {
      enter_safe(f);
    } else {
      ctx.have_prev_jacobian = true;
    }
  }
  report();
  status_.stage_us[4] = us_since(t3);
  return command_;
}

}  // namespace dexhand
