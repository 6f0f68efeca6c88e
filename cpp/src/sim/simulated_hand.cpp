#include "dexhand/sim/simulated_hand.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dexhand::sim {

namespace {
// The body's orientation in the palm frame: conj(wrist) * body, both pybullet (x, y, z, w),
// as a unit (w, x, y, z).
Eigen::Vector4d palm_quaternion(const Eigen::Vector4d& wrist, const Eigen::Vector4d& body) {
  const double x1 = -wrist[0], y1 = -wrist[1], z1 = -wrist[2], w1 = wrist[3];
  const double x2 = body[0], y2 = body[1], z2 = body[2], w2 = body[3];
  const double w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2;
  const double x = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2;
  const double y = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2;
  const double z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2;
  const double n = std::pow(w * w + x * x + y * y + z * z, 0.5);
  return {w / n, x / n, y / n, z / n};
}

void put(double* row, const double* v, int n) {
  for (int i = 0; i < n; ++i) row[i] = v[i];
}
}  // namespace

SimulatedHand::SimulatedHand(const HandModel& hand, const SimulatedHandOptions& options)
    : options_(options),
      hand_(hand),
      data_(hand),
      q_lower_(hand.lower_limits().array() + 1e-4),  // "at the limit": within 0.1 mrad of it
      q_upper_(hand.upper_limits().array() - 1e-4),
      actuators_(hand.tendon_matrix(), hand.tension_min(), hand.tension_max(), options.actuators),
      friction_(JointVector::Ones(), options.dt),  // gains set from M(q) at tick 0
      joint_sensors_(options.sensors, options.joint_bias, options.dt),
      tension_sensors_(options.sensors, options.tension_bias),
      mocap_(options.sensors) {
  if (!(options.dt > 0.0) || !std::isfinite(options.dt)) {
    throw std::invalid_argument("SimulatedHand: dt must be a positive number of seconds");
  }
  if (options.friction_gain_period < 1) {
    throw std::invalid_argument("SimulatedHand: friction_gain_period must be >= 1 tick");
  }
  // The actuators start at the tendon minimum; the friction bound of that tension is what
  // the first physics step sees (the torque itself comes from the first actuate()).
  if (options_.actuators.has_friction()) {
    JointVector torque;
    actuators_.torque_and_friction(torque, joint_friction_);
  }
  add_channels();
}

void SimulatedHand::add_channels() {
  Recorder& r = recorder_;
  ch_.t = r.add("t", {});
  ch_.q = r.add("q", {kNumJoints});
  ch_.qd = r.add("qd", {kNumJoints});
  ch_.q_true = r.add("q_true", {kNumJoints});
  ch_.qd_true = r.add("qd_true", {kNumJoints});
  ch_.tension = r.add("tendon_tension", {kNumTendons});
  ch_.tension_true = r.add("tendon_tension_true", {kNumTendons});
  ch_.torque_true = r.add("joint_torque_true", {kNumJoints});
  ch_.torque_applied = r.add("joint_torque_applied", {kNumJoints});
  ch_.command = r.add("tension_command", {kNumTendons});
  ch_.applied = r.add("tension_applied", {kNumTendons});
  ch_.friction = r.add("joint_friction", {kNumJoints});
  ch_.mode = r.add("mode", {});
  ch_.rejected = r.add("command_rejected", {});
  if (!options_.has_object) return;
  ch_.object_position = r.add("object_position", {3});
  ch_.object_quaternion = r.add("object_quaternion", {4});
  ch_.object_position_true = r.add("object_position_true", {3});
  ch_.object_quaternion_true = r.add("object_quaternion_true", {4});
  ch_.object_linear_velocity_true = r.add("object_linear_velocity_true", {3});
  ch_.object_angular_velocity_true = r.add("object_angular_velocity_true", {3});
  ch_.disturbance_force = r.add("disturbance_force", {3});
  ch_.disturbance_torque = r.add("disturbance_torque", {3});
  if (!options_.record_contacts) return;
  ch_.contact_force = r.add("contact_force_true", {kNumContactGroups, 3});
  ch_.contact_normal_force = r.add("contact_normal_force_true", {kNumContactGroups});
  ch_.contact_count = r.add("contact_count", {kNumContactGroups});
  ch_.contact_point = r.add("contact_point_true", {kNumContactGroups, 3});
}

void SimulatedHand::set_contact_groups(std::vector<int> group_of_link) {
  const int links = static_cast<int>(group_of_link.size());
  if (ch_.link_force >= 0 && links + 1 != truth_.link_contacts.rows()) {
    throw std::logic_error("SimulatedHand.set_contact_groups: the hand's link count cannot change");
  }
  group_of_link_ = std::move(group_of_link);
  truth_.link_contacts.resize(links);
  if (!options_.has_object || !options_.record_contacts || ch_.link_force >= 0) return;
  Recorder& r = recorder_;
  ch_.link_force = r.add("contact_link_force_true", {links + 1, 3});
  ch_.link_normal_force = r.add("contact_link_normal_force_true", {links + 1});
  ch_.link_count = r.add("contact_link_count", {links + 1});
  for (int id : {ch_.link_force, ch_.link_normal_force, ch_.link_count}) r.pad(id, static_cast<std::size_t>(rows_));
}

void SimulatedHand::set_extra_objects(int count) {
  if (!options_.has_object) throw std::logic_error("SimulatedHand.set_extra_objects: no loop object");
  if (rows_ > 0) throw std::logic_error("SimulatedHand.set_extra_objects: call it before the first tick");
  if (ch_.extra_position >= 0) throw std::logic_error("SimulatedHand.set_extra_objects: already set");
  if (count < 1) throw std::invalid_argument("SimulatedHand.set_extra_objects: count must be >= 1");
  const int links = static_cast<int>(group_of_link_.size());
  truth_.extra_objects.resize(static_cast<std::size_t>(count));
  for (auto& e : truth_.extra_objects) e.link_contacts.resize(links);
  const int pairs = num_object_pairs(count + 1);
  truth_.object_contacts.resize(static_cast<std::size_t>(pairs));
  for (auto& c : truth_.object_contacts) c.resize(0);  // an object's base: one row
  Recorder& r = recorder_;
  ch_.extra_position = r.add("extra_object_position_true", {count, 3});
  ch_.extra_quaternion = r.add("extra_object_quaternion_true", {count, 4});
  ch_.extra_linear_velocity = r.add("extra_object_linear_velocity_true", {count, 3});
  ch_.extra_angular_velocity = r.add("extra_object_angular_velocity_true", {count, 3});
  if (!options_.record_contacts) return;
  ch_.extra_link_force = r.add("extra_contact_link_force_true", {count, links + 1, 3});
  ch_.extra_link_normal_force = r.add("extra_contact_link_normal_force_true", {count, links + 1});
  ch_.extra_link_count = r.add("extra_contact_link_count", {count, links + 1});
  ch_.pair_force = r.add("object_contact_force_true", {pairs, 3});
  ch_.pair_point = r.add("object_contact_point_true", {pairs, 3});
  ch_.pair_normal = r.add("object_contact_normal_true", {pairs, 3});
  ch_.pair_normal_force = r.add("object_contact_normal_force_true", {pairs});
  ch_.pair_count = r.add("object_contact_count", {pairs});
}

void SimulatedHand::sense_extra_object(int k, const Eigen::Vector3d& position,
                                       const Eigen::Vector4d& quaternion_xyzw,
                                       const Eigen::Vector3d& linear_velocity,
                                       const Eigen::Vector3d& angular_velocity,
                                       const ContactPoint* contacts, int num_contacts) {
  if (k < 0 || k >= num_extra_objects()) {
    throw std::out_of_range("SimulatedHand.sense_extra_object: no extra object " + std::to_string(k));
  }
  PlantTruth::ExtraObject& e = truth_.extra_objects[static_cast<std::size_t>(k)];
  const Eigen::Matrix3d Rt = wrist_rotation_.transpose();
  e.position = Rt * (position - wrist_position_);
  e.quaternion = palm_quaternion(wrist_xyzw_, quaternion_xyzw);
  if (wrist_moves_) {
    e.linear_velocity = Rt * (linear_velocity - wrist_linear_ - wrist_angular_.cross(position - wrist_position_));
    e.angular_velocity = Rt * (angular_velocity - wrist_angular_);
  } else {
    e.linear_velocity = Rt * linear_velocity;
    e.angular_velocity = Rt * angular_velocity;
  }
  if (!options_.record_contacts) return;
  summarise_link_contacts(contacts, num_contacts, e.link_contacts);
  for (auto& f : e.link_contacts.force) f = (Rt * f).eval();
  for (auto& x : e.link_contacts.point) x = (Rt * (x - wrist_position_)).eval();
  for (auto& n : e.link_contacts.normal) n = (Rt * n).eval();
}

void SimulatedHand::sense_object_pair(int pair, const ContactPoint* contacts, int num_contacts) {
  if (pair < 0 || pair >= static_cast<int>(truth_.object_contacts.size())) {
    throw std::out_of_range("SimulatedHand.sense_object_pair: no object pair " + std::to_string(pair));
  }
  if (!options_.record_contacts) return;
  LinkContacts& c = truth_.object_contacts[static_cast<std::size_t>(pair)];
  summarise_link_contacts(contacts, num_contacts, c);  // every point on the base row
  const Eigen::Matrix3d Rt = wrist_rotation_.transpose();
  c.force[0] = Rt * c.force[0];
  c.point[0] = Rt * (c.point[0] - wrist_position_);
  c.normal[0] = Rt * c.normal[0];
}

void SimulatedHand::set_wrist(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
                              const Eigen::Matrix3d& rotation) {
  wrist_position_ = position;
  wrist_xyzw_ = quaternion_xyzw;
  wrist_rotation_ = rotation;
}

void SimulatedHand::set_wrist_twist(const Eigen::Vector3d& linear, const Eigen::Vector3d& angular) {
  wrist_moves_ = true;
  wrist_linear_ = linear;
  wrist_angular_ = angular;
}

void SimulatedHand::set_noise(const Eigen::Ref<const Eigen::MatrixXd>& joint,
                              const Eigen::Ref<const Eigen::MatrixXd>& tension,
                              const Eigen::Ref<const Eigen::MatrixXd>& mocap) {
  const SensorParams& s = options_.sensors;
  const Eigen::Index n = joint.rows();
  auto check = [n](const Eigen::Ref<const Eigen::MatrixXd>& m, int cols, const char* what) {
    if (m.rows() != n || m.cols() != cols) {
      throw std::invalid_argument(std::string("SimulatedHand.set_noise: ") + what + " needs " +
                                  std::to_string(n) + " x " + std::to_string(cols) + " draws, got " +
                                  std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
    }
  };
  check(joint, s.joint_draws(), "joint");
  check(tension, s.tension_draws(), "tension");
  check(mocap, s.mocap_draws(), "mocap");
  // Stored transposed: one tick's draws are one contiguous column.
  noise_joint_ = joint.transpose();
  noise_tension_ = tension.transpose();
  noise_mocap_ = mocap.transpose();
  noise_rows_ = static_cast<int>(n);
  noise_next_ = 0;
}

void SimulatedHand::sense(std::int64_t tick, double t, const JointVector& q, const JointVector& qd,
                          const Eigen::Vector3d& object_position, const Eigen::Vector4d& object_quaternion_xyzw,
                          const Eigen::Vector3d& object_linear_velocity,
                          const Eigen::Vector3d& object_angular_velocity, const ContactPoint* contacts,
                          int num_contacts) {
  if (noise_next_ >= noise_rows_) {
    throw std::logic_error("SimulatedHand.sense: no noise draws left (call set_noise first)");
  }
  const Eigen::Index k = noise_next_++;
  tick_ = tick;
  time_ = t;
  PlantTruth& tr = truth_;
  tr.q = q;
  tr.qd = qd;
  tr.tension = actuators_.tension();
  if (options_.has_object) {
    tr.object_quaternion = palm_quaternion(wrist_xyzw_, object_quaternion_xyzw);
    if (options_.record_contacts) {
      tr.contacts = summarise_contacts(contacts, num_contacts, group_of_link_);
      summarise_link_contacts(contacts, num_contacts, tr.link_contacts);
    }
    const Eigen::Matrix3d Rt = wrist_rotation_.transpose();
    tr.object_position = Rt * (object_position - wrist_position_);
    if (wrist_moves_) {
      tr.object_linear_velocity = Rt * (object_linear_velocity - wrist_linear_ -
                                        wrist_angular_.cross(object_position - wrist_position_));
      tr.object_angular_velocity = Rt * (object_angular_velocity - wrist_angular_);
    } else {
      tr.object_linear_velocity = Rt * object_linear_velocity;
      tr.object_angular_velocity = Rt * object_angular_velocity;
    }
    if (options_.record_contacts) {
      for (int g = 0; g < kNumContactGroups; ++g) {
        tr.contacts.force[g] = Rt * tr.contacts.force[g];
        tr.contacts.point[g] = Rt * (tr.contacts.point[g] - wrist_position_);
      }
      for (auto& f : tr.link_contacts.force) f = (Rt * f).eval();
      for (auto& x : tr.link_contacts.point) x = (Rt * (x - wrist_position_)).eval();
      for (auto& n : tr.link_contacts.normal) n = (Rt * n).eval();
    }
  }
  hand_state_.time = t;
  hand_state_.seq = tick;
  joint_sensors_.read(tr.q, noise_joint_.col(k).data(), hand_state_.q, hand_state_.qd);
  tension_sensors_.read(tr.tension, noise_tension_.col(k).data(), hand_state_.tension);
  object_state_ = ObjectState{};
  object_state_.time = t;
  if (options_.has_object) {
    mocap_.read(tr.object_position, tr.object_quaternion, tr.object_linear_velocity,
                tr.object_angular_velocity, noise_mocap_.col(k).data(), object_state_);
    object_state_.valid = true;
  }
}

void SimulatedHand::add_status_channels() {
  Recorder& r = recorder_;
  if (status_channels_.empty()) {
    const std::pair<const char*, std::vector<int>> fields[] = {
        {"status_time", {}}, {"status_mode", {}}, {"status_closing_done", {}}, {"status_faults", {}},
        {"status_num_contacts", {}}, {"status_grip", {}}, {"status_position_error", {3}},
        {"status_rotation_error", {3}}, {"status_internal_force_error", {3 * kNumFingers}},
        {"status_internal_force_error_norm", {}}, {"status_qp_solved", {}}, {"status_qp_feasible", {}},
        {"status_qp_status", {}}, {"status_qp_iterations", {}}, {"status_qp_solve_time_us", {}},
        {"status_qp_margin", {}}, {"status_used_fallback_forces", {}},
        {"status_allocation_saturated", {}}, {"status_ticks", {}}, {"status_rejected_inputs", {}},
        {"status_safe_ticks", {}}, {"status_qp_failures", {}}, {"status_slip_firings", {}},
        {"status_stage_us", {5}}, {"status_compute_us", {}}, {"status_in_contact", {kNumFingers}},
        {"status_contact_point", {kNumFingers, 3}}, {"status_contact_normal", {kNumFingers, 3}},
        {"status_force", {kNumFingers, 3}}, {"status_force_command", {kNumFingers, 3}},
        {"status_slip_ratio", {kNumFingers}}, {"status_gap", {kNumFingers}},
        {"status_near_singular", {kNumFingers}},
        // issue 14: the tendon-aware distribution's slack and fallback
        {"status_tendon_slack", {}}, {"status_tendon_rows_dropped", {}},
        {"status_tendon_rows_dropped_ticks", {}},
        // issue 14 (soft rows): the largest exceedance of a tendon limit
        {"status_tendon_violation", {}}, {"status_tendon_violation_ticks", {}},
        // issue 17: contacts on any link (configure_link_contacts); NaN past num_link_contacts
        {"status_num_link_contacts", {}}, {"status_link_contact_force", {kMaxLinkContacts, 3}},
        {"status_link_contact_point", {kMaxLinkContacts, 3}},
        {"status_link_contact_normal", {kMaxLinkContacts, 3}},
        {"status_link_contact_finger", {kMaxLinkContacts}},
        {"status_link_torque_residual", {kNumFingers}}};
    for (const auto& [name, shape] : fields) status_channels_.push_back(r.add(name, shape));
  }
}

void SimulatedHand::record_status(const ControllerStatus& s) {
  Recorder& r = recorder_;
  const auto rows = static_cast<std::size_t>(rows_);
  add_status_channels();
  // Rows of ticks without a status are NaN; a second status in one tick replaces the first.
  std::size_t c = 0;
  auto row = [&]() {
    const int id = status_channels_[c++];
    if (r.channel(id).rows() > rows) return r.row(id, rows);
    r.pad(id, rows);
    return r.append(id);
  };
  auto scalar = [&](double v) { *row() = v; };
  scalar(s.time);
  scalar(static_cast<double>(static_cast<int>(s.mode)));
  scalar(s.closing_done ? 1.0 : 0.0);
  scalar(static_cast<double>(s.faults));
  scalar(s.num_contacts);
  scalar(s.grip);
  put(row(), s.position_error.data(), 3);
  put(row(), s.rotation_error.data(), 3);
  put(row(), s.internal_force_error.data(), 3 * kNumFingers);
  scalar(s.internal_force_error_norm);
  scalar(s.qp_solved ? 1.0 : 0.0);
  scalar(s.qp_feasible ? 1.0 : 0.0);
  scalar(s.qp_status);
  scalar(s.qp_iterations);
  scalar(s.qp_solve_time_us);
  scalar(s.qp_margin);
  scalar(s.used_fallback_forces ? 1.0 : 0.0);
  scalar(s.allocation_saturated ? 1.0 : 0.0);
  scalar(static_cast<double>(s.ticks));
  scalar(static_cast<double>(s.rejected_inputs));
  scalar(static_cast<double>(s.safe_ticks));
  scalar(static_cast<double>(s.qp_failures));
  scalar(static_cast<double>(s.slip_firings));
  put(row(), s.stage_us.data(), 5);
  double compute = 0.0;
  for (double x : s.stage_us) compute += x;
  scalar(compute);
  double* in_contact = row();
  double* point = row();
  double* normal = row();
  double* force = row();
  double* force_command = row();
  double* slip = row();
  double* gap = row();
  double* singular = row();
  for (int f = 0; f < kNumFingers; ++f) {
    const ContactStatus& cs = s.contacts[static_cast<std::size_t>(f)];
    in_contact[f] = cs.in_contact ? 1.0 : 0.0;
    put(point + 3 * f, cs.point.data(), 3);
    put(normal + 3 * f, cs.normal.data(), 3);
    put(force + 3 * f, cs.force.data(), 3);
    put(force_command + 3 * f, cs.force_command.data(), 3);
    slip[f] = cs.slip_ratio;
    gap[f] = cs.gap;
    singular[f] = cs.near_singular ? 1.0 : 0.0;
  }
  scalar(s.tendon_slack);
  scalar(s.tendon_rows_dropped ? 1.0 : 0.0);
  scalar(static_cast<double>(s.tendon_rows_dropped_ticks));
  scalar(s.tendon_violation);
  scalar(static_cast<double>(s.tendon_violation_ticks));
  scalar(s.num_link_contacts);
  double* link_force = row();
  double* link_point = row();
  double* link_normal = row();
  double* link_finger = row();
  const double nan = std::nan("");
  for (int i = 0; i < kMaxLinkContacts; ++i) {
    const LinkContactStatus& lc = s.link_contacts[static_cast<std::size_t>(i)];
    const bool used = i < s.num_link_contacts;
    for (int k = 0; k < 3; ++k) {
      link_force[3 * i + k] = used ? lc.force[k] : nan;
      link_point[3 * i + k] = used ? lc.point[k] : nan;
      link_normal[3 * i + k] = used ? lc.normal[k] : nan;
    }
    link_finger[i] = used ? lc.finger : nan;
  }
  put(row(), s.link_torque_residual.data(), kNumFingers);
}

void SimulatedHand::record(const TendonVector& sent, int mode, const Eigen::Vector3d& force_world,
                           const Eigen::Vector3d& torque_world) {
  Recorder& r = recorder_;
  if (r.streaming()) clear_recording();  // only this tick in memory; it goes to the stream
  const PlantTruth& tr = truth_;
  *r.append(ch_.t) = time_;
  put(r.append(ch_.q), hand_state_.q.data(), kNumJoints);
  put(r.append(ch_.qd), hand_state_.qd.data(), kNumJoints);
  put(r.append(ch_.q_true), tr.q.data(), kNumJoints);
  put(r.append(ch_.qd_true), tr.qd.data(), kNumJoints);
  put(r.append(ch_.tension), hand_state_.tension.data(), kNumTendons);
  put(r.append(ch_.tension_true), tr.tension.data(), kNumTendons);
  const JointVector torque = actuators_.R() * tr.tension;
  put(r.append(ch_.torque_true), torque.data(), kNumJoints);
  r.append(ch_.torque_applied);  // filled by actuate() once the actuators have advanced
  put(r.append(ch_.command), sent.data(), kNumTendons);
  put(r.append(ch_.applied), actuators_.commanded().data(), kNumTendons);
  put(r.append(ch_.friction), joint_friction_.data(), kNumJoints);
  *r.append(ch_.mode) = mode;
  *r.append(ch_.rejected) = static_cast<double>(actuators_.counters().total());
  if (options_.has_object) {
    put(r.append(ch_.object_position), object_state_.position.data(), 3);
    put(r.append(ch_.object_quaternion), object_state_.quaternion.data(), 4);
    put(r.append(ch_.object_position_true), tr.object_position.data(), 3);
    put(r.append(ch_.object_quaternion_true), tr.object_quaternion.data(), 4);
    put(r.append(ch_.object_linear_velocity_true), tr.object_linear_velocity.data(), 3);
    put(r.append(ch_.object_angular_velocity_true), tr.object_angular_velocity.data(), 3);
    const Eigen::Matrix3d Rt = wrist_rotation_.transpose();
    const Eigen::Vector3d f = Rt * force_world;
    const Eigen::Vector3d m = Rt * torque_world;
    put(r.append(ch_.disturbance_force), f.data(), 3);
    put(r.append(ch_.disturbance_torque), m.data(), 3);
    if (options_.record_contacts) {
      double* force = r.append(ch_.contact_force);
      double* normal = r.append(ch_.contact_normal_force);
      double* count = r.append(ch_.contact_count);
      double* point = r.append(ch_.contact_point);
      for (int g = 0; g < kNumContactGroups; ++g) {
        put(force + 3 * g, tr.contacts.force[g].data(), 3);
        normal[g] = tr.contacts.normal_force[g];
        count[g] = tr.contacts.count[g];
        put(point + 3 * g, tr.contacts.point[g].data(), 3);
      }
      if (ch_.link_force >= 0) {
        const LinkContacts& lc = tr.link_contacts;
        double* lf = r.append(ch_.link_force);
        double* ln = r.append(ch_.link_normal_force);
        double* lk = r.append(ch_.link_count);
        for (int i = 0; i < lc.rows(); ++i) {
          const auto k = static_cast<std::size_t>(i);
          put(lf + 3 * i, lc.force[k].data(), 3);
          ln[i] = lc.normal_force[k];
          lk[i] = lc.count[k];
        }
      }
    }
    if (ch_.extra_position >= 0) record_extra_objects();
  }
}

void SimulatedHand::record_extra_objects() {
  Recorder& r = recorder_;
  const PlantTruth& tr = truth_;
  const int m = num_extra_objects();
  double* pos = r.append(ch_.extra_position);
  double* quat = r.append(ch_.extra_quaternion);
  double* lin = r.append(ch_.extra_linear_velocity);
  double* ang = r.append(ch_.extra_angular_velocity);
  for (int k = 0; k < m; ++k) {
    const PlantTruth::ExtraObject& e = tr.extra_objects[static_cast<std::size_t>(k)];
    put(pos + 3 * k, e.position.data(), 3);
    put(quat + 4 * k, e.quaternion.data(), 4);
    put(lin + 3 * k, e.linear_velocity.data(), 3);
    put(ang + 3 * k, e.angular_velocity.data(), 3);
  }
  if (ch_.extra_link_force < 0) return;
  double* lf = r.append(ch_.extra_link_force);
  double* ln = r.append(ch_.extra_link_normal_force);
  double* lk = r.append(ch_.extra_link_count);
  for (int k = 0; k < m; ++k) {
    const LinkContacts& lc = tr.extra_objects[static_cast<std::size_t>(k)].link_contacts;
    const int rows = lc.rows();
    for (int i = 0; i < rows; ++i) {
      const auto j = static_cast<std::size_t>(i);
      put(lf + 3 * (k * rows + i), lc.force[j].data(), 3);
      ln[k * rows + i] = lc.normal_force[j];
      lk[k * rows + i] = lc.count[j];
    }
  }
  double* pf = r.append(ch_.pair_force);
  double* pp = r.append(ch_.pair_point);
  double* pn = r.append(ch_.pair_normal);
  double* pnf = r.append(ch_.pair_normal_force);
  double* pc = r.append(ch_.pair_count);
  for (std::size_t p = 0; p < tr.object_contacts.size(); ++p) {
    const LinkContacts& c = tr.object_contacts[p];
    const int i = static_cast<int>(p);
    put(pf + 3 * i, c.force[0].data(), 3);
    put(pp + 3 * i, c.point[0].data(), 3);
    put(pn + 3 * i, c.normal[0].data(), 3);
    pnf[i] = c.normal_force[0];
    pc[i] = c.count[0];
  }
}

JointVector SimulatedHand::inverse_inertia() {
  compute_all_terms(hand_, data_, truth_.q, JointVector::Zero());
  JointVector out;
  for (int f = 0; f < kNumFingers; ++f) {
    const int j = f * kJointsPerFinger;
    const Eigen::Matrix4d inv = data_.mass.block<kJointsPerFinger, kJointsPerFinger>(j, j).inverse();
    out.segment<kJointsPerFinger>(j) = inv.diagonal();  // M is block diagonal per finger
  }
  return out;
}

const JointVector& SimulatedHand::actuate(const TendonVector* command, int mode, std::int64_t state_seq,
                                          const Eigen::Vector3d& force_world,
                                          const Eigen::Vector3d& torque_world) {
  if (command != nullptr) {
    actuators_.command(*command);
    if (preload_first_ && tick_ == 0) preload();
    if (state_seq >= 0 && state_seq != hand_state_.seq) ++stale_commands_;
  }
  record(command != nullptr ? *command : actuators_.commanded(), command != nullptr ? mode : -1,
         force_world, torque_world);
  // Advance the actuators, then the torques of the next physics step: R T - b qd + friction.
  actuators_.update(options_.dt);
  if (options_.explicit_friction && tick_ % options_.friction_gain_period == 0) {
    friction_.set_inertia(inverse_inertia());
  }
  JointVector bound;
  actuators_.torque_and_friction(tau_, bound);
  const ActuatorParams& prm = options_.actuators;
  if (prm.joint_damping > 0.0) tau_ -= prm.joint_damping * truth_.qd;
  if (prm.has_friction()) {
    joint_friction_ = bound;
    if (options_.explicit_friction) {
      // Joints resting on a limit get no bristle (ElastoPlasticFriction in actuators.py).
      const JointVector free = ((truth_.q.array() > q_lower_.array()) &&
                                (truth_.q.array() < q_upper_.array())).cast<double>();
      tau_ += friction_.torque(truth_.qd, bound.cwiseProduct(free));
    }
  }
  // This tick's row gets the torque pybullet is given for the step from t to t + dt (the
  // implicit friction, when on, pybullet adds itself within joint_friction); then it is done.
  const auto row = static_cast<std::size_t>(rows_);
  put(recorder_.row(ch_.torque_applied, row), tau_.data(), kNumJoints);
  recorder_.stream_row(row);
  ++rows_;
  return tau_;
}

const JointVector& SimulatedHand::actuate(const HandCommand& command, const Eigen::Vector3d& force_world,
                                          const Eigen::Vector3d& torque_world) {
  return actuate(&command.tension, static_cast<int>(command.mode), command.state_seq, force_world,
                 torque_world);
}

}  // namespace dexhand::sim
