// dexhand._core: the simulator (cpp/include/dexhand/sim, target dexhand_sim): the plant
// models, the physics backend on pybullet's plugin client, for python/dexhand/sim.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dexhand/sim/grasp_sequence.hpp"
#include "dexhand/sim/lcm_hand_host.hpp"
#include "dexhand/sim/lock_step_loop.hpp"
#include "dexhand/sim/object_trajectory.hpp"
#include "dexhand/sim/physics_tick.hpp"
#include "dexhand/sim/pybullet_physics.hpp"
#include "dexhand/sim/sim_parameters.hpp"
#include "dexhand/sim/simulated_hand.hpp"
#include "dexhand/sim/wrench_profile.hpp"
#include "named_enum.hpp"
#include "python_controller.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {
using sim::ContactPoint;
using sim::PybulletPhysics;
using sim::SimulatedHand;

constexpr int kMaxContacts = 256;

// One row per contact point: pybullet getContactPoints' fields flattened in its order
// (flag, bodyA, bodyB, linkA, linkB, positionOnA[3], positionOnB[3], normalOnB[3],
// distance, normalForce, friction1, dir1[3], friction2, dir2[3]).
constexpr int kContactColumns = 24;

int read_contact_rows(const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& rows,
                      std::array<ContactPoint, kMaxContacts>& out) {
  if (rows.rows() > 0 && rows.cols() != kContactColumns) {
    throw py::value_error("SimulatedHand.sense: contacts need " + std::to_string(kContactColumns) +
                          " columns (getContactPoints' fields flattened), got " + std::to_string(rows.cols()));
  }
  const int n = static_cast<int>(std::min<Eigen::Index>(rows.rows(), kMaxContacts));
  for (int i = 0; i < n; ++i) {
    const double* r = rows.row(i).data();
    ContactPoint& p = out[static_cast<std::size_t>(i)];
    p.flags = static_cast<int>(r[0]);
    p.body_a = static_cast<int>(r[1]);
    p.body_b = static_cast<int>(r[2]);
    p.link = static_cast<int>(r[3]);
    p.link_b = static_cast<int>(r[4]);
    p.position_on_a = Eigen::Vector3d(r[5], r[6], r[7]);
    p.position_on_b = Eigen::Vector3d(r[8], r[9], r[10]);
    p.normal_on_b = Eigen::Vector3d(r[11], r[12], r[13]);
    p.distance = r[14];
    p.normal_force = r[15];
    p.friction1 = r[16];
    p.dir1 = Eigen::Vector3d(r[17], r[18], r[19]);
    p.friction2 = r[20];
    p.dir2 = Eigen::Vector3d(r[21], r[22], r[23]);
  }
  return n;
}

std::optional<Eigen::Vector3d> optional_vector(const py::handle& obj, const char* what) {
  if (obj.is_none()) return std::nullopt;
  try {
    return obj.cast<Eigen::Vector3d>();
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(what) + ": expected 3 numbers");
  }
}

py::list as_list(const JointVector& v) {
  py::list out(kNumJoints);
  for (int i = 0; i < kNumJoints; ++i) {
    PyList_SET_ITEM(out.ptr(), i, PyFloat_FromDouble(v[i]));
  }
  return out;
}

template <typename Array>
py::array_t<double> numbers(const Array& a) {
  py::array_t<double> out(static_cast<py::ssize_t>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) out.mutable_at(static_cast<py::ssize_t>(i)) = a[i];
  return out;
}

// Every field from the dict, named and range-checked by the struct's parameter table
// (cpp/include/dexhand/sim/sim_parameters.hpp); a missing key or one that is not a field
// (a typo) is an error.
template <typename Params>
void read_fields(const py::dict& d, const char* what, const char* struct_name,
                 const std::vector<sim::SimParameter<Params>>& rows, Params& out) {
  for (const auto& row : rows) {
    if (!d.contains(row.member)) throw py::key_error(std::string(what) + ": missing '" + row.member + "'");
    const double v = d[row.member].template cast<double>();
    row.check(v, struct_name);
    out.*row.field = v;
  }
  for (const auto& item : d) {
    const std::string key = py::str(item.first).cast<std::string>();
    if (std::none_of(rows.begin(), rows.end(), [&](const auto& r) { return key == r.member; })) {
      throw py::key_error("SimulatedHand: unknown parameter " + std::string(what) + "." + key);
    }
  }
}

// One dict per row (member, lo, hi, hi_closed, unit, doc, range).
template <typename Params>
py::list parameter_dicts(const std::vector<sim::SimParameter<Params>>& rows) {
  py::list out;
  for (const auto& row : rows) {
    py::dict d;
    d["name"] = row.member;
    d["lo"] = row.lo;
    d["hi"] = row.hi;
    d["hi_closed"] = row.hi_closed;
    d["unit"] = row.unit;
    d["doc"] = row.doc;
    d["range"] = row.range_text();
    out.append(d);
  }
  return out;
}

py::array_t<double> rows_of(const std::array<Eigen::Vector3d, sim::kNumContactGroups>& a) {
  py::array_t<double> out({sim::kNumContactGroups, 3});
  for (int g = 0; g < sim::kNumContactGroups; ++g) {
    for (int k = 0; k < 3; ++k) out.mutable_at(g, k) = a[static_cast<std::size_t>(g)][k];
  }
  return out;
}
py::array_t<double> rows_of(const std::vector<Eigen::Vector3d>& a) {
  py::array_t<double> out({static_cast<py::ssize_t>(a.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.mutable_at(static_cast<py::ssize_t>(i), k) = a[i][k];
  }
  return out;
}

// A LinkContacts as a dict of arrays (one row per link of body A, the base first).
py::dict link_contacts_dict(const sim::LinkContacts& lc, const char* prefix) {
  const std::string p(prefix);
  py::dict d;
  d[py::str(p + "force")] = rows_of(lc.force);
  d[py::str(p + "normal_force")] = numbers(lc.normal_force);
  d[py::str(p + "count")] = numbers(lc.count);
  d[py::str(p + "point")] = rows_of(lc.point);
  d[py::str(p + "normal")] = rows_of(lc.normal);
  return d;
}
// A trajectory's profile (u, du, ddu) at s.
template <typename Trajectory>
py::tuple profile_tuple(const Trajectory& tr, double s) {
  double u, du, ddu;
  tr.profile(s, u, du, ddu);
  return py::make_tuple(u, du, ddu);
}
}  // namespace

void bind_sim(py::module_& m) {
  py::class_<PybulletPhysics>(m, "PybulletPhysics", R"pbdoc(
    The simulator's physics backend: pybullet's C client API on the physics client that
    pybullet handed to the simulator's plugin (loadPlugin), for the lock-step loop's
    queries and torque commands without the Python API's per-call tuples
    (cpp/include/dexhand/sim/pybullet_physics.hpp). dexhand.sim.pybullet_plugin opens it;
    the constructor raises RuntimeError naming what is missing or does not match.
  )pbdoc")
      .def(py::init<const std::string&, const std::string&, int, int>(), py::arg("pybullet_module"),
           py::arg("plugin_path"), py::arg("slot"), py::arg("token"))
      .def_static("header_api_version", &PybulletPhysics::header_api_version,
                  "SHARED_MEMORY_MAGIC_NUMBER of the pybullet headers dexhand was built against")
      .def_static("header_pybullet_version", &PybulletPhysics::header_pybullet_version,
                  "The pinned pybullet version whose sdist gave those headers")
      .def_static("plugin_api_version", &PybulletPhysics::plugin_api_version, py::arg("plugin_path"),
                  "The magic number the plugin file returns to pybullet (loads the file)")
      .def_static("next_token", &PybulletPhysics::next_token, "A fresh token for executePluginCommand")
      .def_property_readonly("connected", &PybulletPhysics::connected,
                             "The plugin still holds the physics client")
      .def_property("direct_queries", &PybulletPhysics::direct_queries, &PybulletPhysics::set_direct_queries,
                    "State and contact queries straight to the server's command processor (the "
                    "plugin's), read in place (default where pybullet hands one), or through the "
                    "client (30 kB copied per query); the same numbers")
      .def("set_bodies", &PybulletPhysics::set_bodies, py::arg("hand"), py::arg("q_index"), py::arg("u_index"),
           py::arg("object"))
      .def("set_extra_objects", &PybulletPhysics::set_extra_objects, py::arg("bodies"),
           "The objects beside the loop object whose truth the loop reads too "
           "(SimulatedHand.set_extra_objects), in the plant's order")
      .def_property_readonly("extra_objects", &PybulletPhysics::extra_objects)
      .def("joint_states",
           [](const PybulletPhysics& pb) {
             JointVector q, qd;
             pb.joint_states(q, qd);
             return py::make_tuple(q, qd);
           },
           "(q, qd) of the hand's joints, model order")
      .def("joint_state",
           [](const PybulletPhysics& pb, int body, int q_index, int u_index) {
             double q = 0.0, qd = 0.0;
             pb.joint_state(body, q_index, u_index, q, qd);
             return py::make_tuple(q, qd);
           },
           py::arg("body"), py::arg("q_index"), py::arg("u_index"),
           "(q, qd) of one joint of any body (pybullet's q and u indices)")
      .def("base_state",
           [](const PybulletPhysics& pb, int body) {
             Eigen::Vector3d pos, v, w;
             Eigen::Vector4d orn;
             pb.base_state(body, pos, orn, v, w);
             return py::make_tuple(pos, orn, v, w);
           },
           py::arg("body"), "(position, orientation x y z w, linear, angular velocity) of a base, world")
      .def("contact_points",
           [](const PybulletPhysics& pb, int a, int b) {
             std::array<ContactPoint, kMaxContacts> cps;
             const int n = std::min(pb.contact_points(a == -2 ? pb.hand() : a, b == -2 ? pb.object() : b,
                                                      cps.data(), kMaxContacts),
                                    kMaxContacts);
             py::list out;
             for (int i = 0; i < n; ++i) {
               const ContactPoint& c = cps[static_cast<std::size_t>(i)];
               out.append(py::make_tuple(c.flags, c.body_a, c.body_b, c.link, c.link_b, c.position_on_a,
                                         c.position_on_b, c.normal_on_b, c.distance, c.normal_force,
                                         c.friction1, c.dir1, c.friction2, c.dir2));
             }
             return out;
           },
           py::arg("a") = -2, py::arg("b") = -2,
           "getContactPoints(a, b)'s tuples; a, b = -2: the loop's "
           "hand and object, -1: any body")
      .def("reset_base", &PybulletPhysics::reset_base, py::arg("body"), py::arg("position"),
           py::arg("orientation_xyzw"),
           "Put a body's base at position, orientation (x, y, z, w), world, with zero velocity")
      .def("torques_and_step", &PybulletPhysics::torques_and_step, py::arg("tau"), py::arg("substeps"),
           "TORQUE_CONTROL torques on the hand's joints (model order), then stepSimulation; "
           "`substeps` times");

  py::class_<sim::CommandCounters>(m, "TendonCommandCounters",
                                   "How many tendon-command entries were not applied as sent.")
      .def_readonly("nonfinite", &sim::CommandCounters::nonfinite)
      .def_readonly("negative", &sim::CommandCounters::negative)
      .def_readonly("above_max", &sim::CommandCounters::above_max)
      .def_readonly("commands", &sim::CommandCounters::commands)
      .def_readonly("rejected_commands", &sim::CommandCounters::rejected_commands)
      .def_property_readonly("per_tendon", [](const sim::CommandCounters& c) { return c.per_tendon; })
      .def_property_readonly("total", &sim::CommandCounters::total);

  m.def(
      "summarise_link_contacts",
      [](const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& rows,
         int num_links, int body_b) {
        if (num_links < 0) throw py::value_error("summarise_link_contacts: num_links must be >= 0");
        if (rows.rows() > kMaxContacts) {
          throw py::value_error("summarise_link_contacts: at most " + std::to_string(kMaxContacts) + " points");
        }
        std::array<ContactPoint, kMaxContacts> cps;
        const int n = read_contact_rows(rows, cps);
        sim::LinkContacts lc;
        lc.resize(num_links);
        sim::summarise_link_contacts(cps.data(), n, lc, body_b);
        return link_contacts_dict(lc, "");
      },
      py::arg("contacts"), py::arg("num_links"), py::arg("body_b") = -1,
      "The simulator's contact summary per link of body A (rows: base, then link 0..n-1) of "
      "getContactPoints rows (n, 24; contact_rows()) whose body B is body_b (-1: any), world "
      "frame: force on B, normal_force, count, point (on A), normal (into B).");
  m.def("object_pair_index", [](int i, int j, int num_objects) {
        if (!(0 <= i && i < j && j < num_objects)) {
          throw py::value_error("object_pair_index: need 0 <= i < j < num_objects, got i = " + std::to_string(i) +
                                ", j = " + std::to_string(j) + ", num_objects = " + std::to_string(num_objects));
        }
        return sim::object_pair_index(i, j, num_objects);
      }, py::arg("i"), py::arg("j"), py::arg("num_objects"),
      "Row of object pair (i, j) in the object_contact_* channels: (0, 1), (0, 2), .., (1, 2), ...");
  m.def("actuator_parameters", [] { return parameter_dicts(sim::actuator_parameters()); },
        "The parameter table of the simulator's ActuatorParams: one dict per field (name, lo, hi, "
        "hi_closed, unit, doc, range), the ranges SimulatedHand and ActuatorParams.check() apply.");
  m.def("sensor_parameters", [] { return parameter_dicts(sim::sensor_parameters()); },
        "The parameter table of the simulator's SensorParams: one dict per field (name, lo, hi, "
        "hi_closed, unit, doc, range), the ranges SimulatedHand and SensorParams.check() apply.");

  py::class_<SimulatedHand>(m, "SimulatedHand", R"pbdoc(
    The simulated hand's per-tick plant models (actuators, tendon friction, sensors, the
    recording) for dexhand.sim.Simulation, which owns the pybullet world. See
    cpp/include/dexhand/sim/simulated_hand.hpp.
  )pbdoc")
      .def(py::init([](const PyHandModel& hand, double dt, bool has_object, bool record_contacts,
                       const py::dict& actuators, bool explicit_friction, const py::dict& sensors,
                       const JointVector& joint_bias, const TendonVector& tension_bias) {
             sim::SimulatedHandOptions o;
             o.dt = dt;
             o.has_object = has_object;
             o.record_contacts = record_contacts;
             o.explicit_friction = explicit_friction;
             o.joint_bias = joint_bias;
             o.tension_bias = tension_bias;
             read_fields(actuators, "actuators", "ActuatorParams", sim::actuator_parameters(), o.actuators);
             read_fields(sensors, "sensors", "SensorParams", sim::sensor_parameters(), o.sensors);
             return SimulatedHand(*hand.model, o);
           }),
           py::arg("hand"), py::arg("dt"), py::arg("has_object"), py::arg("record_contacts"),
           py::arg("actuators"), py::arg("explicit_friction"), py::arg("sensors"),
           py::arg("joint_bias"), py::arg("tension_bias"),
           py::keep_alive<1, 2>())  // the plant refers to the hand's model
      .def("set_wrist", &SimulatedHand::set_wrist, py::arg("position"), py::arg("quaternion_xyzw"),
           py::arg("rotation"))
      .def("set_wrist_twist", &SimulatedHand::set_wrist_twist, py::arg("linear"), py::arg("angular"),
           "The palm's twist in the world (m/s of its origin, rad/s): the objects' twists are "
           "then relative to the moving palm.")
      .def("set_contact_groups", &SimulatedHand::set_contact_groups, py::arg("group_of_link"),
           "Contact group of each hand link (0-3 fingers, 4 palm); sizes the per-link contact truth")
      .def("set_noise", &SimulatedHand::set_noise, py::arg("joint"), py::arg("tension"), py::arg("mocap"),
           "Standard normal draws for the next ticks: (n, joint draws), (n, tension draws), "
           "(n, mocap draws).")
      .def_property_readonly("noise_ticks_left", &SimulatedHand::noise_ticks_left)
      .def_property_readonly(
          "noise_draws",
          [](const SimulatedHand& h) {
            const sim::SensorParams& s = h.sensor_params();
            return py::make_tuple(s.joint_draws(), s.tension_draws(), s.mocap_draws());
          },
          "Standard normal draws per tick of the (joint, tension, mocap) sensors: set_noise's columns.")
      .def("sense",
           [](SimulatedHand& h, std::int64_t tick, double t, const JointVector& q, const JointVector& qd,
              const Eigen::Vector3d& object_position, const Eigen::Vector4d& object_quaternion_xyzw,
              const Eigen::Vector3d& object_linear_velocity, const Eigen::Vector3d& object_angular_velocity,
              const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>&
                  contacts) {
             std::array<ContactPoint, kMaxContacts> cps;
             const int n = read_contact_rows(contacts, cps);
             h.sense(tick, t, q, qd, object_position, object_quaternion_xyzw, object_linear_velocity,
                     object_angular_velocity, cps.data(), n);
           },
           py::arg("tick"), py::arg("t"), py::arg("q"), py::arg("qd"), py::arg("object_position"),
           py::arg("object_quaternion_xyzw"), py::arg("object_linear_velocity"),
           py::arg("object_angular_velocity"), py::arg("contacts"),
           "Read tick `tick` at time t (the true joint states in model order, the object's base "
           "pose and twist, world; contacts: (n, 24), getContactPoints(hand, object)'s fields "
           "flattened in order) and run the sensor models.")
      .def("sense_capi",
           [](SimulatedHand& h, const PybulletPhysics& pb, std::int64_t tick, double t, bool contacts) {
             JointVector q, qd;
             pb.joint_states(q, qd);
             Eigen::Vector3d pos = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(),
                             w = Eigen::Vector3d::Zero();
             Eigen::Vector4d orn(0.0, 0.0, 0.0, 1.0);
             std::array<ContactPoint, kMaxContacts> cps;
             int n = 0;
             if (pb.object() >= 0) {
               pb.base_state(pb.object(), pos, orn, v, w);
               if (contacts) n = std::min(pb.contact_points(cps.data(), kMaxContacts), kMaxContacts);
             }
             h.sense(tick, t, q, qd, pos, orn, v, w, cps.data(), n);
             if (h.num_extra_objects() > 0) {
               std::vector<ContactPoint> buffer;  // the extra objects' truth: off the C++ loops' path
               sim::sense_extra_objects(pb, h, contacts, buffer);
             }
             return py::make_tuple(h.hand_state(), h.object_state());
           },
           py::arg("pybullet"), py::arg("tick"), py::arg("t"), py::arg("contacts"),
           "As sense, the same queries made through pybullet's C API (PybulletPhysics); "
           "returns (hand_state, object_state), copies.")
      // Copies, as a fresh HandState per tick was before: a caller may keep them.
      .def_property_readonly("hand_state", [](const SimulatedHand& h) { return h.hand_state(); },
                             "the measured HandState of the last sense (a copy)")
      .def_property_readonly("object_state", [](const SimulatedHand& h) { return h.object_state(); },
                             "the measured ObjectState of the last sense (a copy)")
      .def("truth",
           [](const SimulatedHand& h) {
             const sim::PlantTruth& t = h.truth();
             py::dict d;
             d["q"] = t.q;
             d["qd"] = t.qd;
             d["tension"] = t.tension;
             d["object_position"] = t.object_position;
             d["object_quaternion"] = t.object_quaternion;
             d["object_linear_velocity"] = t.object_linear_velocity;
             d["object_angular_velocity"] = t.object_angular_velocity;
             d["contact_force"] = rows_of(t.contacts.force);
             d["contact_normal_force"] = numbers(t.contacts.normal_force);
             d["contact_count"] = numbers(t.contacts.count);
             d["contact_point"] = rows_of(t.contacts.point);
             for (const auto& item : link_contacts_dict(t.link_contacts, "contact_link_")) d[item.first] = item.second;
             if (!t.extra_objects.empty()) {
               py::list extra, pairs;
               for (const auto& e : t.extra_objects) {
                 py::dict x = link_contacts_dict(e.link_contacts, "contact_link_");
                 x["position"] = e.position;
                 x["quaternion"] = e.quaternion;
                 x["linear_velocity"] = e.linear_velocity;
                 x["angular_velocity"] = e.angular_velocity;
                 extra.append(x);
               }
               for (const auto& c : t.object_contacts) pairs.append(link_contacts_dict(c, ""));
               d["extra_objects"] = extra;
               d["object_contacts"] = pairs;
             }
             return d;
           },
           "The truth of the last sense(), palm frame, as numpy arrays.")
      .def("set_extra_objects", &SimulatedHand::set_extra_objects, py::arg("count"),
           "Record this many objects beside the loop object (object 0): their truth per tick "
           "(extra_object_*, extra_contact_link_*, object_contact_* channels); before the first tick.")
      .def_property_readonly("num_extra_objects", &SimulatedHand::num_extra_objects)
      .def("sense_extra_object",
           [](SimulatedHand& h, int k, const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw,
              const Eigen::Vector3d& linear_velocity, const Eigen::Vector3d& angular_velocity,
              const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& contacts) {
             std::array<ContactPoint, kMaxContacts> cps;
             const int n = read_contact_rows(contacts, cps);
             h.sense_extra_object(k, position, quaternion_xyzw, linear_velocity, angular_velocity, cps.data(), n);
           },
           py::arg("k"), py::arg("position"), py::arg("quaternion_xyzw"), py::arg("linear_velocity"),
           py::arg("angular_velocity"), py::arg("contacts"),
           "After sense: extra object k's base pose and twist (world) and getContactPoints(hand, "
           "object k)'s rows (n, 24), as sense takes them.")
      .def("sense_object_pair",
           [](SimulatedHand& h, int pair,
              const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& contacts) {
             std::array<ContactPoint, kMaxContacts> cps;
             const int n = read_contact_rows(contacts, cps);
             h.sense_object_pair(pair, cps.data(), n);
           },
           py::arg("pair"), py::arg("contacts"),
           "After sense: getContactPoints(object i, object j)'s rows for pair (i, j) "
           "(object_pair_index; object 0 the loop object).")
      .def("record_status", &SimulatedHand::record_status, py::arg("status"))
      .def("actuate_command",
           [](SimulatedHand& h, const HandCommand& c, const py::handle& force, const py::handle& torque) {
             const auto f = optional_vector(force, "force");
             const auto m = optional_vector(torque, "torque");
             return as_list(h.actuate(c, f.value_or(Eigen::Vector3d::Zero()), m.value_or(Eigen::Vector3d::Zero())));
           },
           py::arg("command"), py::arg("force") = py::none(), py::arg("torque") = py::none(),
           "Apply a HandCommand, record the tick, advance the actuators; the joint torques "
           "(list of 16, N m) for the next physics step. force / torque: the disturbance "
           "on the object this tick (world, or None).")
      .def("actuate",
           [](SimulatedHand& h, std::optional<TendonVector> tension, int mode, std::int64_t state_seq,
              const py::handle& force, const py::handle& torque) {
             const auto f = optional_vector(force, "force");
             const auto m = optional_vector(torque, "torque");
             return as_list(h.actuate(tension ? &*tension : nullptr, mode, state_seq,
                                      f.value_or(Eigen::Vector3d::Zero()), m.value_or(Eigen::Vector3d::Zero())));
           },
           py::arg("tension"), py::arg("mode") = -1, py::arg("state_seq") = -1,
           py::arg("force") = py::none(), py::arg("torque") = py::none(),
           "As actuate_command, for a 32-vector of tensions (None: keep the last command).")
      .def("inverse_inertia", &SimulatedHand::inverse_inertia,
           "diag(M^-1(q)) at the true posture of the last sense (16, 1/(kg m^2))")
      .def("reserve", [](SimulatedHand& h, std::size_t ticks) { h.reserve(ticks); }, py::arg("ticks"),
           "Reserve the recording's memory for this many more ticks.")
      .def_property_readonly("joint_friction", &SimulatedHand::joint_friction)
      .def("preload", &SimulatedHand::preload)
      .def("set_preload_first_command", &SimulatedHand::set_preload_first_command, py::arg("on"))
      .def_property_readonly("tension", [](const SimulatedHand& h) { return h.actuators().tension(); })
      .def_property_readonly("commanded", [](const SimulatedHand& h) { return h.actuators().commanded(); })
      .def_property_readonly("counters", [](const SimulatedHand& h) { return h.actuators().counters(); })
      .def_property_readonly("stale_commands", &SimulatedHand::stale_commands)
      .def_property_readonly("ticks_recorded", &SimulatedHand::ticks_recorded)
      .def("clear_recording", &SimulatedHand::clear_recording,
           "Forget the rows recorded so far, keeping their memory (long runs drain in chunks).")
      .def("stream_recording", &SimulatedHand::stream_recording, py::arg("path"), py::arg("meta_json"),
           "Write every tick to path from now on (Recording.load reads it); keep only the current "
           "tick in memory.")
      .def("close_recording_stream", &SimulatedHand::close_recording_stream)
      .def_property_readonly("streamed_ticks", &SimulatedHand::streamed_ticks)
      .def("recording",
           [](const SimulatedHand& h) {
             // Copies: the recorder keeps growing.
             py::dict out;
             const auto rows = static_cast<std::size_t>(h.ticks_recorded());
             for (const auto& c : h.recorder().channels()) {
               std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
               for (int n : c.shape) shape.push_back(n);
               py::array_t<double> a(shape);
               double* dst = a.mutable_data();
               const std::size_t have = std::min(c.rows(), rows) * static_cast<std::size_t>(c.width);
               std::copy(c.data.begin(), c.data.begin() + static_cast<std::ptrdiff_t>(have), dst);
               std::fill(dst + have, dst + rows * static_cast<std::size_t>(c.width),
                         std::numeric_limits<double>::quiet_NaN());
               out[py::str(c.name)] = a;
             }
             return out;
           },
           "Every channel so far as numpy arrays (ticks first); status rows without a status are NaN.");

  using WrenchKind = sim::WrenchProfile::Kind;
  bind_named_enum<WrenchKind>(m, "WrenchKind", "wrench profile kind",
                              "A disturbance's profile in time; also named 'step', 'ramp', 'pulse', 'piecewise'.",
                              {{"STEP", WrenchKind::kStep, {"step"}},
                               {"RAMP", WrenchKind::kRamp, {"ramp"}},
                               {"PULSE", WrenchKind::kPulse, {"pulse"}},
                               {"PIECEWISE", WrenchKind::kPiecewise, {"piecewise"}}});
  py::class_<sim::WrenchProfile>(m, "WrenchProfile", R"pbdoc(
    A force (at the object's COM) and torque scaled by a profile in time, for the C++
    lock-step loop: the twin of dexhand.sim.Disturbance (step, ramp, pulse, piecewise).
  )pbdoc")
      .def(py::init([](NamedEnum<WrenchKind> kind, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                       double start, double duration, const std::string& frame, std::vector<double> times,
                       std::vector<double> values) {
             sim::WrenchProfile w;
             w.kind = kind;
             if (frame != "world" && frame != "palm") {
               throw py::value_error("WrenchProfile: frame must be world or palm, got " + frame);
             }
             w.force = force;
             w.torque = torque;
             w.start = start;
             w.duration = duration;
             w.palm_frame = frame == "palm";
             w.times = std::move(times);
             w.values = std::move(values);
             w.check();
             return w;
           }),
           py::arg("kind"), py::arg("force"), py::arg("torque"), py::arg("start") = 0.0,
           py::arg("duration") = 0.0, py::arg("frame") = "world", py::arg("times") = std::vector<double>{},
           py::arg("values") = std::vector<double>{})
      .def("scale", &sim::WrenchProfile::scale, py::arg("t"), "The profile at time t (s)")
      .def_property_readonly("kind", [](const sim::WrenchProfile& w) { return w.kind; });

  py::class_<sim::ObjectTrajectory, std::shared_ptr<sim::ObjectTrajectory>>(
      m, "ObjectTrajectory", "A MANIPULATE reference relative to the pose the manipulation starts from.")
      .def("sample",
           [](const sim::ObjectTrajectory& tr, double s, const Eigen::Matrix4d& base) {
             Eigen::Isometry3d b, pose;
             b.matrix() = base;
             sim::Vector6d twist, accel;
             tr.sample(s, b, pose, twist, accel);
             return py::make_tuple(Eigen::Matrix4d(pose.matrix()), twist, accel);
           },
           py::arg("s"), py::arg("base"), "(pose 4x4, twist [v; w], its derivative) at s seconds, palm frame");
  py::class_<sim::MinJerkThereAndBack, sim::ObjectTrajectory, std::shared_ptr<sim::MinJerkThereAndBack>>(
      m, "MinJerkThereAndBack", "Pinch: depth m along direction and back, minimum jerk (tasks.manipulate.there_and_back).")
      .def(py::init<const Eigen::Vector3d&, double, double, int, double>(), py::arg("direction"), py::arg("depth"),
           py::arg("period"), py::arg("cycles"), py::arg("dwell") = 0.0)
      .def("profile", &profile_tuple<sim::MinJerkThereAndBack>, py::arg("s"), "(u, du/ds, d2u/ds2) of the profile at s");
  py::class_<sim::TurnBackAndForth, sim::ObjectTrajectory, std::shared_ptr<sim::TurnBackAndForth>>(
      m, "TurnBackAndForth", "Twiddle: +amp, back, -amp, back about axis through pivot (tasks.twiddle.back_and_forth).")
      .def(py::init<const Eigen::Vector3d&, double, const Eigen::Vector3d&, double, int>(), py::arg("axis"),
           py::arg("amplitude"), py::arg("pivot"), py::arg("period"), py::arg("cycles"))
      .def("profile", &profile_tuple<sim::TurnBackAndForth>, py::arg("s"), "(u, du/ds, d2u/ds2) of the profile at s");
  py::class_<sim::SteppedLevels, sim::ObjectTrajectory, std::shared_ptr<sim::SteppedLevels>>(
      m, "SteppedLevels", "Stepped pinch: through levels (m) along direction, minimum jerk, then dwell (tasks.pinch).")
      .def(py::init([](const Eigen::Vector3d& direction, const std::vector<double>& levels, double step_time,
                       double dwell) {
             return sim::SteppedLevels(direction, levels.data(), static_cast<int>(levels.size()), step_time, dwell);
           }),
           py::arg("direction"), py::arg("levels"), py::arg("step_time"), py::arg("dwell"))
      .def("profile", &profile_tuple<sim::SteppedLevels>, py::arg("s"), "(x m, dx/ds, d2x/ds2) of the profile at s");

  m.def(
      "manipulation_base",
      [](const ControllerStatus& status, const ObjectState& object) {
        return Eigen::Matrix4d(sim::manipulation_base(status, object).matrix());
      },
      py::arg("status"), py::arg("object_state"),
      "The 4x4 pose HOLD was regulating to (measured pose corrected by the status's errors): "
      "where MANIPULATE's trajectory starts, in GraspSequence and ObjectTrajectoryTask alike");

  py::class_<sim::GraspSequence>(m, "GraspSequence", R"pbdoc(
    CLOSE -> HOLD (-> MANIPULATE along a trajectory) on a GraspController: the C++ twin of
    dexhand.tasks.GraspTask / ObjectTrajectoryTask for the C++ lock-step loop.
  )pbdoc")
      .def(py::init([](PyController& c, double close_timeout, double hold_before_then, double dt,
                       std::optional<std::shared_ptr<sim::ObjectTrajectory>> trajectory) {
             sim::GraspSequenceOptions o;
             o.close_timeout = close_timeout;
             o.hold_before_then = hold_before_then;
             o.dt = dt;
             return std::make_unique<sim::GraspSequence>(*c.ctrl, o, trajectory.value_or(nullptr));
           }),
           py::arg("controller"), py::arg("close_timeout") = 1.0, py::arg("hold_before_then") = 0.5,
           py::arg("dt") = 1e-3, py::arg("trajectory") = py::none(), py::keep_alive<1, 2>())
      .def("after_step", &sim::GraspSequence::after_step, py::arg("t"), py::arg("object_state"),
           "The decisions of one tick, after the controller's step at t (for a loop in Python)")
      .def_property_readonly("phase", [](const sim::GraspSequence& s) { return static_cast<int>(s.phase()); },
                             "0 closing, 1 holding, 2 manipulating")
      .def_property_readonly("t_start", &sim::GraspSequence::t_start)
      .def_property_readonly("t_hold", &sim::GraspSequence::t_hold)
      .def_property_readonly("t_manipulate", &sim::GraspSequence::t_manipulate)
      .def_property_readonly("base", [](const sim::GraspSequence& s) { return Eigen::Matrix4d(s.base().matrix()); })
      .def_property_readonly("reference",
                             [](const sim::GraspSequence& s) { return Eigen::Matrix4d(s.reference().matrix()); })
      .def_property_readonly("t_reference", &sim::GraspSequence::t_reference);

  py::class_<sim::LockStepLoop>(m, "LockStepLoop", R"pbdoc(
    Physics, plant, controller and the sequence's reference for N ticks per call, no Python
    per tick (cpp/include/dexhand/sim/lock_step_loop.hpp). dexhand.sim.Simulation.run_sequence
    drives it.
  )pbdoc")
      .def(py::init([](const PybulletPhysics& physics, SimulatedHand& plant, PyController& c,
                       sim::GraspSequence& sequence, double dt, int substeps, bool contacts) {
             return std::make_unique<sim::LockStepLoop>(physics, plant, *c.ctrl, &sequence, dt, substeps, contacts);
           }),
           py::arg("physics"), py::arg("plant"), py::arg("controller"), py::arg("sequence"), py::arg("dt"),
           py::arg("substeps"), py::arg("contacts"), py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           py::keep_alive<1, 4>(), py::keep_alive<1, 5>())
      .def("set_disturbances", &sim::LockStepLoop::set_disturbances, py::arg("disturbances"))
      .def("set_wrist_rotation", &sim::LockStepLoop::set_wrist_rotation, py::arg("rotation"))
      .def("set_timed", &sim::LockStepLoop::set_timed, py::arg("on"))
      .def("run",
           [](sim::LockStepLoop& loop, std::int64_t tick, int n) {
             const int done = loop.run(tick, n);
             return py::make_tuple(done, tick);
           },
           py::arg("tick"), py::arg("n"),
           "Run up to n ticks from tick number `tick`: (ticks run, next tick); fewer when the "
           "plant's noise runs out (refill and call again).")
      .def("slip_events",
           [](const sim::LockStepLoop& loop) {
             py::list out;
             for (const SlipEvent& e : loop.slip_events()) out.append(slip_event_dict(e));
             return out;
           })
      .def("clear_slip_events", &sim::LockStepLoop::clear_slip_events)
      .def_property_readonly("timing",
                             [](const sim::LockStepLoop& loop) {
                               const sim::LoopTiming& t = loop.timing();
                               py::dict d;
                               d["ticks"] = t.ticks;
                               d["total_s"] = t.total_s;
                               d["physics_s"] = t.physics_s;
                               d["controller_s"] = t.controller_s;
                               d["sense_s"] = t.sense_s;
                               d["queries_s"] = t.queries_s;
                               d["sensors_s"] = t.sensors_s;
                               d["status_s"] = t.status_s;
                               d["reference_s"] = t.reference_s;
                               d["actuate_s"] = t.actuate_s;
                               d["clock_read_s"] = t.clock_read_s;
                               return d;
                             })
      .def("reset_timing", &sim::LockStepLoop::reset_timing);

  py::class_<sim::LcmHandHost>(m, "LcmHandHost", R"pbdoc(
    The simulated hand as a hardware stand-in on LCM udpm with no Python per tick
    (cpp/include/dexhand/sim/lcm_hand_host.hpp): HAND_STATE and OBJECT_STATE out, HAND_COMMAND
    in through the bounded UdpmReceiver, paced to the wall clock (absolute deadlines), with
    the command watchdog. dexhand.bus.sim_lcm (dexhand sim --lcm) drives it. The sockets open
    here (RuntimeError naming the group and port if not); ValueError names a bad option.
  )pbdoc")
      .def(py::init([](const PybulletPhysics& physics, SimulatedHand& plant, const std::string& group, int port,
                       double dt, int substeps, bool contacts, double command_timeout,
                       const TendonVector& fallback_tension, bool pin_object, std::int64_t utime0,
                       std::uint64_t seed, std::vector<sim::WrenchProfile> disturbances,
                       const Eigen::Matrix3d& wrist_rotation, int realtime_priority, bool lock_memory, int cpu,
                       bool handle_signals, int max_datagrams_per_tick, int drain_every,
                       int placer_constraint) {
             sim::LcmHandHostOptions o;
             o.group = group;
             o.port = port;
             o.dt = dt;
             o.substeps = substeps;
             o.contacts = contacts;
             o.command_timeout_s = command_timeout;
             o.fallback_tension = fallback_tension;
             o.pin_object = pin_object;
             o.utime0 = utime0;
             o.seed = seed;
             o.disturbances = std::move(disturbances);
             o.wrist_rotation = wrist_rotation;
             o.realtime_priority = realtime_priority;
             o.lock_memory = lock_memory;
             o.cpu = cpu;
             o.handle_signals = handle_signals;
             o.max_datagrams_per_tick = max_datagrams_per_tick;
             o.drain_every = drain_every;
             o.placer_constraint = placer_constraint;
             return std::make_unique<sim::LcmHandHost>(physics, plant, o);
           }),
           py::arg("physics"), py::arg("plant"), py::kw_only(), py::arg("group"), py::arg("port"),
           py::arg("dt") = 1e-3, py::arg("substeps") = 1, py::arg("contacts") = true,
           py::arg("command_timeout") = 0.25, py::arg("fallback_tension"), py::arg("pin_object") = true,
           py::arg("utime0") = 0, py::arg("seed") = 0,
           py::arg("disturbances") = std::vector<sim::WrenchProfile>{},
           py::arg("wrist_rotation") = Eigen::Matrix3d::Identity(), py::arg("realtime_priority") = 0,
           py::arg("lock_memory") = false, py::arg("cpu") = -2, py::arg("handle_signals") = true,
           py::arg("max_datagrams_per_tick") = 128, py::arg("drain_every") = 100,
           py::arg("placer_constraint") = -1, py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>())
      .def("run",
           [](sim::LcmHandHost& host, std::int64_t tick, std::int64_t end_tick) {
             std::int64_t done = 0;
             {
               py::gil_scoped_release release;
               done = host.run(tick, end_tick);
             }
             return py::make_tuple(done, tick);
           },
           py::arg("tick"), py::arg("end_tick") = -1,
           "Serve ticks from `tick` until end_tick (< 0: none), stop() or SIGINT / SIGTERM, "
           "without the GIL: (ticks run, next tick).")
      .def("stop", &sim::LcmHandHost::stop, "Ask run() to return after its current tick (any thread)")
      .def("acquire_realtime", &sim::LcmHandHost::acquire_realtime,
           "Ask for the real-time levers (SCHED_FIFO, mlockall, CPU pin as given) for this thread, "
           "the one that calls run(): what could not be had, and why ('' if all)")
      .def("release_realtime", &sim::LcmHandHost::release_realtime, "Undo acquire_realtime()")
      .def_property_readonly("stopped_by_signal", &sim::LcmHandHost::stopped_by_signal,
                             "The signal that ended the last run() (0: none)")
      .def_property_readonly("realtime_missing", &sim::LcmHandHost::realtime_missing,
                             "RealtimeMissing bits of what acquire_realtime() did not get")
      .def_property_readonly("realtime_missing_text", &sim::LcmHandHost::realtime_missing_text,
                             "What acquire_realtime() did not get, and why ('' if all)")
      .def_property_readonly(
          "counters",
          [](const sim::LcmHandHost& h) {
            const sim::LcmHandHostCounters& c = h.counters();
            py::dict d;
            d["tick"] = c.tick.load();
            d["sent"] = c.sent.load();
            d["send_errors"] = c.send_errors.load();
            d["received"] = c.received.load();
            d["malformed"] = c.malformed.load();
            d["overruns"] = c.overruns.load();
            d["late_ticks"] = c.late_ticks.load();
            d["fallbacks"] = c.fallbacks.load();
            d["in_fallback"] = c.in_fallback.load();
            d["clamped"] = c.clamped.load();
            d["bookkeeping_max_s"] = static_cast<double>(c.bookkeeping_max_ns.load()) * 1e-9;
            d["placer_released_tick"] = c.placer_released_tick.load();
            d["datagrams"] = h.datagrams();
            d["datagrams_refused"] = h.datagrams_refused();
            d["datagrams_unsubscribed"] = h.datagrams_unsubscribed();
            d["own_filtered"] = h.own_filtered();
            return d;
          },
          "What run() did so far (readable while it runs, from another thread)")
      .def_property_readonly(
          "timing",
          [](const sim::LcmHandHost& h) {
            py::dict d;
            for (const auto& [name, hist] : {std::pair<const char*, const LatencyHistogram*>{"wakeup", &h.wakeup_latency()},
                                             {"compute", &h.tick_compute()}}) {
              d[(std::string(name) + "_p50_us").c_str()] = hist->percentile(0.5);
              d[(std::string(name) + "_p99_us").c_str()] = hist->percentile(0.99);
              d[(std::string(name) + "_max_us").c_str()] = hist->max();
            }
            d["ticks"] = h.tick_compute().count();
            return d;
          },
          "Wake-up lateness and each tick's work (us) of the runs so far (read after run())");
}

}  // namespace dexhand::python
