// dexhand._core: the simulated hand's per-tick plant models (cpp/include/dexhand/sim), for
// python/dexhand/sim/simulation.py. The pybullet query results (tuples) are unpacked here
// with the CPython API: that is what keeps the lock-step loop's glue in microseconds.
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

#include "dexhand/sim/pybullet_physics.hpp"
#include "dexhand/sim/simulated_hand.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {
using sim::ContactPoint;
using sim::PybulletPhysics;
using sim::SimulatedHand;

constexpr int kMaxContacts = 256;

double item(PyObject* seq, Py_ssize_t i) {
  const double v = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
  if (v == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  return v;
}

// A 3- or 4-sequence of numbers into v.
template <int N>
void read_vector(PyObject* obj, Eigen::Matrix<double, N, 1>& v, const char* what) {
  py::object seq = py::reinterpret_steal<py::object>(PySequence_Fast(obj, what));
  if (!seq) throw py::error_already_set();
  if (PySequence_Fast_GET_SIZE(seq.ptr()) != N) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(N) + " numbers");
  }
  for (int i = 0; i < N; ++i) v[i] = item(seq.ptr(), i);
}

// A (first, second) pair of vectors (pybullet's (position, orientation), (linear, angular)).
template <int N1, int N2>
void read_pair(const py::handle& pair, Eigen::Matrix<double, N1, 1>& a, Eigen::Matrix<double, N2, 1>& b,
               const char* what) {
  py::object seq = py::reinterpret_steal<py::object>(PySequence_Fast(pair.ptr(), what));
  if (!seq || PySequence_Fast_GET_SIZE(seq.ptr()) != 2) {
    throw py::value_error(std::string(what) + ": expected a pair");
  }
  read_vector<N1>(PySequence_Fast_GET_ITEM(seq.ptr(), 0), a, what);
  read_vector<N2>(PySequence_Fast_GET_ITEM(seq.ptr(), 1), b, what);
}

std::optional<Eigen::Vector3d> optional_vector(const py::handle& obj, const char* what) {
  if (obj.is_none()) return std::nullopt;
  Eigen::Vector3d v;
  read_vector<3>(obj.ptr(), v, what);
  return v;
}

// pybullet getJointStates (model order): one (q, qd, reaction, applied torque) per joint.
void read_joint_states(const py::handle& joint_states, JointVector& q, JointVector& qd) {
  py::object js = py::reinterpret_steal<py::object>(PySequence_Fast(joint_states.ptr(), "joint_states"));
  if (!js) throw py::error_already_set();
  if (PySequence_Fast_GET_SIZE(js.ptr()) != kNumJoints) {
    throw py::value_error("sense_pybullet: joint_states needs 16 joints");
  }
  for (int i = 0; i < kNumJoints; ++i) {
    PyObject* s = PySequence_Fast_GET_ITEM(js.ptr(), i);
    if (!PyTuple_Check(s) || PyTuple_GET_SIZE(s) < 2) {
      throw py::value_error("sense_pybullet: a joint state is not a pybullet tuple");
    }
    q[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(s, 0));
    qd[i] = PyFloat_AsDouble(PyTuple_GET_ITEM(s, 1));
  }
  if (PyErr_Occurred()) throw py::error_already_set();
}

// pybullet getContactPoints(hand, object): (flag, idA, idB, linkA, linkB, posA, posB,
// normalOnB, distance, normalForce, friction1, dir1, friction2, dir2) per point. At most
// kMaxContacts are read: far more than the hand's links can make (4 per link pair).
int read_contacts(const py::handle& contact_points, std::array<ContactPoint, kMaxContacts>& out) {
  py::object cs = py::reinterpret_steal<py::object>(PySequence_Fast(contact_points.ptr(), "contact_points"));
  if (!cs) throw py::error_already_set();
  const Py_ssize_t count = PySequence_Fast_GET_SIZE(cs.ptr());
  int n = 0;
  for (Py_ssize_t i = 0; i < count && n < kMaxContacts; ++i) {
    PyObject* c = PySequence_Fast_GET_ITEM(cs.ptr(), i);
    if (!PyTuple_Check(c) || PyTuple_GET_SIZE(c) < 14) {
      throw py::value_error("sense_pybullet: a contact point is not a pybullet tuple");
    }
    ContactPoint& p = out[static_cast<std::size_t>(n++)];
    p.flags = static_cast<int>(PyLong_AsLong(PyTuple_GET_ITEM(c, 0)));
    p.body_a = static_cast<int>(PyLong_AsLong(PyTuple_GET_ITEM(c, 1)));
    p.body_b = static_cast<int>(PyLong_AsLong(PyTuple_GET_ITEM(c, 2)));
    p.link = static_cast<int>(PyLong_AsLong(PyTuple_GET_ITEM(c, 3)));
    p.link_b = static_cast<int>(PyLong_AsLong(PyTuple_GET_ITEM(c, 4)));
    read_vector<3>(PyTuple_GET_ITEM(c, 5), p.position_on_a, "contact position");
    read_vector<3>(PyTuple_GET_ITEM(c, 6), p.position_on_b, "contact position");
    read_vector<3>(PyTuple_GET_ITEM(c, 7), p.normal_on_b, "contact normal");
    p.distance = PyFloat_AsDouble(PyTuple_GET_ITEM(c, 8));
    p.normal_force = PyFloat_AsDouble(PyTuple_GET_ITEM(c, 9));
    p.friction1 = PyFloat_AsDouble(PyTuple_GET_ITEM(c, 10));
    read_vector<3>(PyTuple_GET_ITEM(c, 11), p.dir1, "contact friction direction");
    p.friction2 = PyFloat_AsDouble(PyTuple_GET_ITEM(c, 12));
    read_vector<3>(PyTuple_GET_ITEM(c, 13), p.dir2, "contact friction direction");
  }
  if (PyErr_Occurred()) throw py::error_already_set();
  return n;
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

// The parameter fields a Python dict must carry, by name.
const std::pair<const char*, double sim::ActuatorParams::*> kActuatorFields[] = {
    {"time_constant", &sim::ActuatorParams::time_constant},
    {"max_rate", &sim::ActuatorParams::max_rate},
    {"friction_offset", &sim::ActuatorParams::friction_offset},
    {"friction_coefficient", &sim::ActuatorParams::friction_coefficient},
    {"joint_damping", &sim::ActuatorParams::joint_damping}};
const std::pair<const char*, double sim::SensorParams::*> kSensorFields[] = {
    {"joint_noise_std", &sim::SensorParams::joint_noise_std},
    {"joint_bias_std", &sim::SensorParams::joint_bias_std},
    {"joint_quantum", &sim::SensorParams::joint_quantum},
    {"velocity_cutoff_hz", &sim::SensorParams::velocity_cutoff_hz},
    {"tension_noise_std", &sim::SensorParams::tension_noise_std},
    {"tension_bias_std", &sim::SensorParams::tension_bias_std},
    {"tension_hysteresis", &sim::SensorParams::tension_hysteresis},
    {"object_position_noise_std", &sim::SensorParams::object_position_noise_std},
    {"object_orientation_noise_std", &sim::SensorParams::object_orientation_noise_std},
    {"object_velocity_noise_std", &sim::SensorParams::object_velocity_noise_std}};

// Every field from the dict; a missing key or one that is not a field (a typo) is an error.
template <typename Params, std::size_t N>
void read_fields(const py::dict& d, const char* what,
                 const std::pair<const char*, double Params::*> (&fields)[N], Params& out) {
  for (const auto& [key, member] : fields) {
    if (!d.contains(key)) throw py::key_error(std::string(what) + ": missing '" + key + "'");
    out.*member = d[key].template cast<double>();
  }
  for (const auto& item : d) {
    const std::string key = py::str(item.first).cast<std::string>();
    if (std::none_of(std::begin(fields), std::end(fields), [&](const auto& f) { return key == f.first; })) {
      throw py::key_error("SimulatedHand: unknown parameter " + std::string(what) + "." + key);
    }
  }
}

py::array_t<double> rows_of(const std::array<Eigen::Vector3d, sim::kNumContactGroups>& a) {
  py::array_t<double> out({sim::kNumContactGroups, 3});
  for (int g = 0; g < sim::kNumContactGroups; ++g) {
    for (int k = 0; k < 3; ++k) out.mutable_at(g, k) = a[static_cast<std::size_t>(g)][k];
  }
  return out;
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
      .def("set_bodies", &PybulletPhysics::set_bodies, py::arg("hand"), py::arg("q_index"), py::arg("u_index"),
           py::arg("object"))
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
             read_fields(actuators, "actuators", kActuatorFields, o.actuators);
             read_fields(sensors, "sensors", kSensorFields, o.sensors);
             return SimulatedHand(*hand.model, o);
           }),
           py::arg("hand"), py::arg("dt"), py::arg("has_object"), py::arg("record_contacts"),
           py::arg("actuators"), py::arg("explicit_friction"), py::arg("sensors"),
           py::arg("joint_bias"), py::arg("tension_bias"),
           py::keep_alive<1, 2>())  // the plant refers to the hand's model
      .def("set_wrist", &SimulatedHand::set_wrist, py::arg("position"), py::arg("quaternion_xyzw"),
           py::arg("rotation"))
      .def("set_contact_groups", &SimulatedHand::set_contact_groups, py::arg("group_of_link"))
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
      .def("sense_pybullet",
           [](SimulatedHand& h, std::int64_t tick, double t, const py::handle& joint_states,
              const py::handle& object_pose, const py::handle& object_velocity,
              const py::handle& contact_points) {
             JointVector q, qd;
             read_joint_states(joint_states, q, qd);
             Eigen::Vector3d pos = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(),
                             w = Eigen::Vector3d::Zero();
             Eigen::Vector4d orn(0.0, 0.0, 0.0, 1.0);
             if (!object_pose.is_none()) read_pair<3, 4>(object_pose, pos, orn, "object_pose");
             if (!object_velocity.is_none()) read_pair<3, 3>(object_velocity, v, w, "object_velocity");
             std::array<ContactPoint, kMaxContacts> cps;
             const int n = contact_points.is_none() ? 0 : read_contacts(contact_points, cps);
             h.sense(tick, t, q, qd, pos, orn, v, w, cps.data(), n);
           },
           py::arg("tick"), py::arg("t"), py::arg("joint_states"), py::arg("object_pose"),
           py::arg("object_velocity"), py::arg("contact_points"),
           "Read tick `tick` at time t from pybullet's query results (getJointStates in model "
           "order, (getBasePositionAndOrientation), (getBaseVelocity), getContactPoints(hand, "
           "object); None where there is no object) and run the sensor models.")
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
             return py::make_tuple(h.hand_state(), h.object_state());
           },
           py::arg("pybullet"), py::arg("tick"), py::arg("t"), py::arg("contacts"),
           "As sense_pybullet, the same queries made through pybullet's C API (PybulletPhysics); "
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
             return d;
           },
           "The truth of the last sense(), palm frame, as numpy arrays.")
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
}

}  // namespace dexhand::python
