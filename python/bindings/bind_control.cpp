// Bindings of cpp/include/dexhand/control: the tick's inputs and outputs, the tendon
// allocator, and (as they land) the controller.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <optional>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/controller_parameters.hpp"
#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/hybrid_law.hpp"
#include "dexhand/control/link_contact_force_estimator.hpp"
#include "dexhand/control/slip_reflex.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "python_controller.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {

// The estimator keeps a pointer to its HandModel: the Python object keeps the model alive.
struct PyLinkContactForceEstimator {
  std::shared_ptr<const HandModel> model;
  LinkContactForceEstimator estimator;
  PyLinkContactForceEstimator(std::shared_ptr<const HandModel> m, const std::vector<LinkContactSpec>& c,
                              const LinkContactForceEstimatorConfig& config)
      : model(std::move(m)), estimator(*model, c, config) {}
  Eigen::MatrixXd rows(const Eigen::Vector3d& (LinkContactForceEstimator::*get)(int) const) const {
    Eigen::MatrixXd out(estimator.num_contacts(), 3);
    for (int i = 0; i < estimator.num_contacts(); ++i) out.row(i) = (estimator.*get)(i).transpose();
    return out;
  }
};

}  // namespace



namespace {

// One property per row of the parameter table for the fields of \p section.
template <class Struct>
void bind_parameters(py::class_<Struct>& cls, ConfigSection section) {
  using T = ConfigParameter::Type;
  for (const ConfigParameter& row : controller_parameters()) {
    if (row.section != section) continue;
    const ConfigParameter* p = &row;
    const std::string doc = std::string(p->doc) + " (" + p->range_text() + ")";
    auto field = [p](Struct& s) { return p->field(&s); };
    switch (p->type) {
      case T::kDouble:
        cls.def_property(p->member, [field](Struct& s) { return *static_cast<double*>(field(s)); },
                         [p, field](Struct& s, double v) {
                           p->check(v);
                           *static_cast<double*>(field(s)) = v;
                         }, doc.c_str());
        break;
      case T::kInt:
        cls.def_property(p->member, [field](Struct& s) { return *static_cast<int*>(field(s)); },
                         [p, field](Struct& s, long v) {
                           p->check(static_cast<double>(v));
                           *static_cast<int*>(field(s)) = static_cast<int>(v);
                         }, doc.c_str());
        break;
      case T::kUnsigned:
        cls.def_property(p->member, [field](Struct& s) { return *static_cast<unsigned*>(field(s)); },
                         [p, field](Struct& s, long v) {
                           p->check(static_cast<double>(v));
                           *static_cast<unsigned*>(field(s)) = static_cast<unsigned>(v);
                         }, doc.c_str());
        break;
      case T::kString:
        cls.def_property(p->member, [field](Struct& s) { return *static_cast<std::string*>(field(s)); },
                         [p, field](Struct& s, const std::string& v) {
                           if (v.empty()) p->check(std::numeric_limits<double>::quiet_NaN());
                           *static_cast<std::string*>(field(s)) = v;
                         }, doc.c_str());
        break;
      case T::kVector3:
        cls.def_property(p->member, [field](Struct& s) { return *static_cast<Eigen::Vector3d*>(field(s)); },
                         [p, field](Struct& s, const Eigen::Vector3d& v) {
                           for (int i = 0; i < 3; ++i) p->check(v[i]);
                           *static_cast<Eigen::Vector3d*>(field(s)) = v;
                         }, doc.c_str());
        break;
    }
  }
}

}  // namespace

void bind_control(py::module_& m) {
  py::enum_<Mode>(m, "Mode", "Controller modes (numbers as in hand_command_t.MODE_*).")
      .value("IDLE", Mode::kIdle)
      .value("CLOSE", Mode::kClose)
      .value("HOLD", Mode::kHold)
      .value("MANIPULATE", Mode::kManipulate)
      .value("HYBRID", Mode::kHybrid)
      .value("SAFE", Mode::kSafe);

  py::class_<HandState>(m, "HandState", "The hand's measurements (HAND_STATE).")
      .def(py::init<>())
      .def_readwrite("time", &HandState::time, "s")
      .def_readwrite("seq", &HandState::seq)
      .def_readwrite("q", &HandState::q, "joint angles (16, rad)")
      .def_readwrite("qd", &HandState::qd, "joint velocities (16, rad/s)")
      .def_readwrite("tension", &HandState::tension, "tendon tensions (32, N)");

  py::class_<ObjectState>(m, "ObjectState", "The object's measured state, palm frame (OBJECT_STATE).")
      .def(py::init<>())
      .def_readwrite("time", &ObjectState::time)
      .def_readwrite("valid", &ObjectState::valid)
      .def_readwrite("position", &ObjectState::position, "m")
      .def_readwrite("quaternion", &ObjectState::quaternion, "(w, x, y, z)")
      .def_readwrite("linear_velocity", &ObjectState::linear_velocity, "m/s")
      .def_readwrite("angular_velocity", &ObjectState::angular_velocity, "rad/s");

  py::class_<HandCommand>(m, "HandCommand", "Tendon tensions to apply (HAND_COMMAND).")
      .def(py::init<>())
      .def_readwrite("time", &HandCommand::time)
      .def_readwrite("seq", &HandCommand::seq)
      .def_readwrite("state_seq", &HandCommand::state_seq)
      .def_readwrite("tension", &HandCommand::tension, "tendon tensions (32, N)")
      .def_readwrite("joint_torque", &HandCommand::joint_torque, "R T (16, N m)")
      .def_readwrite("mode", &HandCommand::mode);

  py::class_<TendonAllocator>(m, "TendonAllocator", R"pbdoc(
    Joint torques -> tendon tensions with R T = tau, pretension <= T <= T_max,
    minimal total tension (exact for flexor/extensor pairs with mirrored arms).
  )pbdoc")
      .def(py::init([](const PyHandModel& h, double pretension) {
             return TendonAllocator(*h.model, pretension);
           }),
           py::arg("hand"), py::arg("pretension") = 2.0)
      .def("allocate",
           [](const TendonAllocator& a, const Eigen::VectorXd& tau) {
             check_joint_vector(tau, "tau");
             TendonVector T;
             const bool ok = a.allocate(tau, T);
             return py::make_tuple(T, ok);
           },
           py::arg("tau"), "(tensions (32), feasible) for joint torques tau (16, N m).")
      .def_property_readonly("pretension", &TendonAllocator::pretension);
  m.def(
      "hybrid_force_scale",
      [](const TendonAllocator& a, int finger, const Eigen::Vector4d& base, const Eigen::Vector4d& force) {
        if (finger < 0 || finger >= kNumFingers)
          throw std::invalid_argument("hybrid_force_scale: finger must be in [0, 4), got " +
                                      std::to_string(finger));
        return hybrid_force_scale(a, finger, base, force);
      },
      py::arg("allocator"), py::arg("finger"), py::arg("base"), py::arg("force"),
      "The largest s in [0, 1] with finger's tendon tensions for tau_f = base + s * force "
      "(dim 4 each, N m) within the limits: HYBRID's exact bound on the push along the normal "
      "(hybrid_law.hpp).");

  py::class_<LinkContactSpec>(m, "LinkContactSpec",
                              "A contact fixed on a finger link: link name, point and inward normal in its frame.")
      .def(py::init([](std::string link, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
             return LinkContactSpec{std::move(link), point, normal};
           }),
           py::arg("link"), py::arg("point_in_link"), py::arg("normal_in_link"))
      .def_readonly("link", &LinkContactSpec::link)
      .def_readonly("point_in_link", &LinkContactSpec::point_in_link)
      .def_readonly("normal_in_link", &LinkContactSpec::normal_in_link);
  py::class_<PyLinkContactForceEstimator>(m, "LinkContactForceEstimator", R"pbdoc(
    Forces of contacts on any finger link from the measured tendon tensions (seed 001
    eq. 2, tau = sum J_i^T f_i per finger): the least-friction member of the contact
    force set, palm frame, the force of the link on the object.
  )pbdoc")
      .def(py::init([](const PyHandModel& h, const std::vector<LinkContactSpec>& contacts,
                       double friction_weight, double normal_weight, double filter_hz, double dt) {
             LinkContactForceEstimatorConfig c;
             c.friction_weight = friction_weight;
             c.normal_weight = normal_weight;
             c.filter_hz = filter_hz;
             c.dt = dt;
             return std::make_unique<PyLinkContactForceEstimator>(h.model, contacts, c);
           }),
           py::arg("hand"), py::arg("contacts"), py::arg("friction_weight") = 1e-6,
           py::arg("normal_weight") = 1e-14, py::arg("filter_hz") = 0.0, py::arg("dt") = 1e-3)
      .def("update",
           [](PyLinkContactForceEstimator& e, const Eigen::VectorXd& q, const Eigen::VectorXd& tension,
              const Eigen::VectorXd& tau_model) {
             check_joint_vector(q, "q");
             check_joint_vector(tau_model, "tau_model");
             if (tension.size() != kNumTendons || !tension.allFinite()) {
               throw std::invalid_argument("LinkContactForceEstimator.update: tension must be 32 finite values");
             }
             e.estimator.update(q, tension, tau_model);
           },
           py::arg("q"), py::arg("tension"), py::arg("tau_model"),
           "Estimate from joint positions (16), tensions (32, N), model torques (16, N m).")
      .def("set_contact",
           [](PyLinkContactForceEstimator& e, int i, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
             return e.estimator.set_contact(i, p, n);
           },
           py::arg("i"), py::arg("point_in_link"), py::arg("normal_in_link"),
           "Move contact i on its link; False (unchanged) for a bad index, point or normal.")
      .def("reset", [](PyLinkContactForceEstimator& e) { e.estimator.reset(); })
      .def_property_readonly("num_contacts", [](const PyLinkContactForceEstimator& e) { return e.estimator.num_contacts(); })
      .def_property_readonly("forces", [](const PyLinkContactForceEstimator& e) { return e.rows(&LinkContactForceEstimator::force); },
                             "(k, 3) filtered forces on the object, palm frame, N")
      .def_property_readonly("raw_forces", [](const PyLinkContactForceEstimator& e) { return e.rows(&LinkContactForceEstimator::raw_force); })
      .def_property_readonly("points", [](const PyLinkContactForceEstimator& e) { return e.rows(&LinkContactForceEstimator::point); },
                             "(k, 3) contact points, palm frame, m (last update)")
      .def_property_readonly("normals", [](const PyLinkContactForceEstimator& e) { return e.rows(&LinkContactForceEstimator::normal); })
      .def_property_readonly("fingers",
                             [](const PyLinkContactForceEstimator& e) {
                               std::vector<int> f;
                               for (int i = 0; i < e.estimator.num_contacts(); ++i) f.push_back(e.estimator.finger(i));
                               return f;
                             })
      .def_property_readonly("torque_residuals",
                             [](const PyLinkContactForceEstimator& e) {
                               Eigen::Vector4d r;
                               for (int f = 0; f < kNumFingers; ++f) r[f] = e.estimator.torque_residual(f);
                               return r;
                             }, "(4,) |J^T f - tau| per finger, N m")
      .def_property_readonly("observed_components", [](const PyLinkContactForceEstimator& e) {
        std::vector<int> r;
        for (int f = 0; f < kNumFingers; ++f) r.push_back(e.estimator.observed_components(f));
        return r;
      }, "(4,) rank of each finger's contact-force -> torque map");

  // The config structs: every field a property whose range, unit and doc come from the
  // parameter table (controller_parameters.hpp); a value out of range raises ValueError
  // with the message validate() and the daemon's YAML reader give.
  py::class_<TendonForceEstimatorConfig> estimator(m, "EstimatorConfig",
                                                   "Tendon force estimator settings (seed 004 sec. 6).");
  estimator.def(py::init<>());
  bind_parameters(estimator, ConfigSection::kEstimator);
  py::class_<SlipReflexConfig> slip(m, "SlipReflexConfig", "Slip reflex settings (seed 004 sec. 6.1).");
  slip.def(py::init<>());
  bind_parameters(slip, ConfigSection::kSlip);
  py::class_<ContactTrackerConfig> contact(m, "ContactConfig", "Contact detection on the estimated force.");
  contact.def(py::init<>());
  bind_parameters(contact, ConfigSection::kContact);

  using C = ControllerConfig;
  py::class_<C> controller(m, "ControllerConfig", "Gains, thresholds and limits of the GraspController.");
  controller.def(py::init<>());
  bind_parameters(controller, ConfigSection::kController);
  controller.def_readwrite("estimator", &C::estimator)
      .def_readwrite("slip", &C::slip)
      .def_readwrite("contact", &C::contact)
      .def("validate", [](const C& c, const PyHandModel& h) { c.validate(*h.model); }, py::arg("hand"),
           "Raise ValueError naming the first field out of range.");

  m.def("controller_parameters", [] {
    py::list out;
    for (const ConfigParameter& p : controller_parameters()) {
      static const char* types[] = {"float", "int", "unsigned", "str", "vector3"};
      py::dict d;
      d["name"] = p.name();
      d["type"] = types[static_cast<int>(p.type)];
      d["lo"] = p.lo;
      d["hi"] = p.hi;
      d["lo_open"] = p.lo_open;
      d["hi_open"] = p.hi_open;
      d["unit"] = p.unit;
      d["doc"] = p.doc;
      d["range"] = p.range_text();
      d["in_file"] = p.in_file;
      out.append(d);
    }
    return out;
  }, "The parameter table of ControllerConfig: one dict per field (name, type, lo, hi, "
     "lo_open, hi_open, unit, doc, range, in_file), the ranges validate() checks.");

  py::enum_<FingerRole>(m, "FingerRole")
      .value("FREE", FingerRole::kFree)
      .value("MOVER", FingerRole::kMover)
      .value("FOLLOWER", FingerRole::kFollower)
      .value("FULCRUM", FingerRole::kFulcrum)
      .value("P_FINGER", FingerRole::kPFinger)
      .value("T_FINGER", FingerRole::kTFinger);
  m.def("role_selection", &role_selection, py::arg("role"),
        "The preset selection diagonal (1 = position) of a role, in the task frame [n, t, o].");

  py::class_<ControllerStatus>(m, "ControllerStatus", "What the last tick did (arrays over fingers).")
      .def_readonly("time", &ControllerStatus::time)
      .def_readonly("mode", &ControllerStatus::mode)
      .def_readonly("closing_done", &ControllerStatus::closing_done)
      .def_readonly("faults", &ControllerStatus::faults, "Fault bits of the last tick (0 = none)")
      .def_readonly("num_contacts", &ControllerStatus::num_contacts)
      .def_readonly("grip", &ControllerStatus::grip, "N")
      .def_readonly("position_error", &ControllerStatus::position_error, "desired - measured (m)")
      .def_readonly("rotation_error", &ControllerStatus::rotation_error, "rad")
      .def_readonly("internal_force_error", &ControllerStatus::internal_force_error,
                    "e_h, palm frame, 3 per finger (N)")
      .def_readonly("internal_force_error_norm", &ControllerStatus::internal_force_error_norm)
      .def_readonly("qp_solved", &ControllerStatus::qp_solved)
      .def_readonly("qp_feasible", &ControllerStatus::qp_feasible)
      .def_readonly("qp_status", &ControllerStatus::qp_status)
      .def_readonly("qp_iterations", &ControllerStatus::qp_iterations)
      .def_readonly("qp_solve_time_us", &ControllerStatus::qp_solve_time_us)
      .def_readonly("qp_margin", &ControllerStatus::qp_margin)
      .def_readonly("used_fallback_forces", &ControllerStatus::used_fallback_forces)
      .def_readonly("allocation_saturated", &ControllerStatus::allocation_saturated)
      .def_readonly("tendon_slack", &ControllerStatus::tendon_slack,
                    "N: least tension the distributed forces leave below the tendon limits (inf without the rows)")
      .def_readonly("tendon_rows_dropped", &ControllerStatus::tendon_rows_dropped,
                    "the tendon rows made the QP infeasible: distributed without them")
      .def_readonly("tendon_rows_dropped_ticks", &ControllerStatus::tendon_rows_dropped_ticks)
      .def_readonly("tendon_violation", &ControllerStatus::tendon_violation,
                    "N: largest exceedance of a tendon limit by the distributed forces (0 when all are met)")
      .def_readonly("tendon_violation_ticks", &ControllerStatus::tendon_violation_ticks)
      .def_readonly("ticks", &ControllerStatus::ticks)
      .def_readonly("rejected_inputs", &ControllerStatus::rejected_inputs)
      .def_readonly("safe_ticks", &ControllerStatus::safe_ticks)
      .def_readonly("qp_failures", &ControllerStatus::qp_failures)
      .def_readonly("slip_firings", &ControllerStatus::slip_firings)
      .def_property_readonly("stage_us", [](const ControllerStatus& s) {
        return Eigen::Matrix<double, 5, 1>(s.stage_us.data());
      }, "stage times (us): model+contacts+estimate, slip reflex, QP, law, tendons+limits")
      .def_property_readonly("compute_us", [](const ControllerStatus& s) {
        double t = 0;
        for (double x : s.stage_us) t += x;
        return t;
      })
      .def_property_readonly("in_contact", [](const ControllerStatus& s) {
        std::array<bool, kNumFingers> b{};
        for (int f = 0; f < kNumFingers; ++f) b[f] = s.contacts[f].in_contact;
        return b;
      })
      .def_property_readonly("contact_point", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 3> m;
        for (int f = 0; f < kNumFingers; ++f) m.row(f) = s.contacts[f].point;
        return m;
      })
      .def_property_readonly("contact_normal", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 3> m;
        for (int f = 0; f < kNumFingers; ++f) m.row(f) = s.contacts[f].normal;
        return m;
      })
      .def_property_readonly("force", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 3> m;
        for (int f = 0; f < kNumFingers; ++f) m.row(f) = s.contacts[f].force;
        return m;
      }, "estimated fingertip forces, palm frame (4 x 3, N)")
      .def_property_readonly("force_command", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 3> m;
        for (int f = 0; f < kNumFingers; ++f) m.row(f) = s.contacts[f].force_command;
        return m;
      }, "commanded contact forces, palm frame (4 x 3, N)")
      .def_property_readonly("slip_ratio", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 1> v;
        for (int f = 0; f < kNumFingers; ++f) v[f] = s.contacts[f].slip_ratio;
        return v;
      })
      .def_property_readonly("gap", [](const ControllerStatus& s) {
        Eigen::Matrix<double, kNumFingers, 1> v;
        for (int f = 0; f < kNumFingers; ++f) v[f] = s.contacts[f].gap;
        return v;
      })
      .def_property_readonly("near_singular", [](const ControllerStatus& s) {
        std::array<bool, kNumFingers> b{};
        for (int f = 0; f < kNumFingers; ++f) b[f] = s.contacts[f].near_singular;
        return b;
      })
      .def_readonly("num_link_contacts", &ControllerStatus::num_link_contacts,
                    "contacts of GraspController.configure_link_contacts")
      .def_property_readonly("link_contact_force", [](const ControllerStatus& s) {
        Eigen::MatrixXd m(s.num_link_contacts, 3);
        for (int i = 0; i < s.num_link_contacts; ++i) m.row(i) = s.link_contacts[i].force;
        return m;
      }, "link contacts' forces on the object from the measured tensions, palm frame (n x 3, N)")
      .def_property_readonly("link_contact_point", [](const ControllerStatus& s) {
        Eigen::MatrixXd m(s.num_link_contacts, 3);
        for (int i = 0; i < s.num_link_contacts; ++i) m.row(i) = s.link_contacts[i].point;
        return m;
      }, "link contacts' points, palm frame (n x 3, m)")
      .def_property_readonly("link_contact_normal", [](const ControllerStatus& s) {
        Eigen::MatrixXd m(s.num_link_contacts, 3);
        for (int i = 0; i < s.num_link_contacts; ++i) m.row(i) = s.link_contacts[i].normal;
        return m;
      }, "link contacts' normals into the object, palm frame (n x 3)")
      .def_property_readonly("link_contact_finger", [](const ControllerStatus& s) {
        std::vector<int> v(static_cast<std::size_t>(s.num_link_contacts));
        for (int i = 0; i < s.num_link_contacts; ++i) v[static_cast<std::size_t>(i)] = s.link_contacts[i].finger;
        return v;
      }, "link contacts' fingers (model order)")
      .def_property_readonly("link_torque_residual", [](const ControllerStatus& s) {
        return Eigen::Matrix<double, kNumFingers, 1>(s.link_torque_residual.data());
      }, "per finger |sum J_i^T f_i - tau_ext| of the link-contact estimate (N m)");

  // The Python controller keeps its hand alive (shared_ptr) for its lifetime.
  py::class_<PyController>(m, "GraspController", R"pbdoc(
    The 1 kHz grasp controller. step(state, object_state, t) -> HandCommand; status()
    tells what the tick did. Modes change only by set_mode / estop / reset.
  )pbdoc")
      .def(py::init([](const PyHandModel& h, const ControllerConfig& c) {
             return PyController{h.model, std::make_unique<GraspController>(*h.model, c)};
           }),
           py::arg("hand"), py::arg("config") = ControllerConfig())
      .def("step",
           [](PyController& p, const HandState& s, const ObjectState& o, double t) {
             return p.ctrl->step(s, o, t);
           },
           py::arg("state"), py::arg("object_state"), py::arg("t"))
      .def("status", [](const PyController& p) { return p.ctrl->status(); })
      .def("set_mode", [](PyController& p, Mode mode) { p.ctrl->set_mode(mode); }, py::arg("mode"))
      .def_property_readonly("mode", [](const PyController& p) { return p.ctrl->mode(); })
      .def("estop", [](PyController& p) { p.ctrl->estop(); })
      .def("reset", [](PyController& p) { p.ctrl->reset(); })
      .def("set_grip", [](PyController& p, double g) { p.ctrl->set_grip(g); }, py::arg("grip"))
      .def("set_slip_threshold", [](PyController& p, double t) { p.ctrl->set_slip_threshold(t); },
           py::arg("threshold"))
      .def("set_close_threshold", [](PyController& p, double t) { p.ctrl->set_close_threshold(t); },
           py::arg("threshold"))
      .def("set_gravity",
           [](PyController& p, const Eigen::Vector3d& g) { return p.ctrl->set_gravity(g); },
           py::arg("gravity_palm"),
           "Gravity in the palm frame (m/s^2, 3) from the next step on (the wrist turning); "
           "False (ignored) when non-finite or |g| >= 100. Real-time safe.")
      .def("set_object_reference",
           [](PyController& p, const Eigen::Matrix4d& pose, const Eigen::Matrix<double, 6, 1>& twist,
              const Eigen::Matrix<double, 6, 1>& accel) {
             Eigen::Isometry3d iso;
             iso.matrix() = pose;
             if (!p.ctrl->set_object_reference(iso, twist, accel)) {
               throw std::invalid_argument("set_object_reference: non-finite pose, twist or acceleration");
             }
           },
           py::arg("pose"), py::arg("twist") = Eigen::Matrix<double, 6, 1>::Zero(),
           py::arg("acceleration") = Eigen::Matrix<double, 6, 1>::Zero(),
           "MANIPULATE: desired object pose (4 x 4, palm frame), twist [v; w] and its derivative.")
      .def("set_finger_task",
           [](PyController& p, const std::string& finger, FingerRole role,
              std::optional<Eigen::Vector3d> selection, const Eigen::Vector3d& position,
              const Eigen::Vector3d& force) {
             const int f = p.hand->finger_index(finger);
             if (!p.ctrl->set_finger_task(f, role, selection.value_or(role_selection(role)), position, force)) {
               throw std::invalid_argument("set_finger_task: selection must be in [0, 1], all finite");
             }
           },
           py::arg("finger"), py::arg("role"), py::arg("selection") = py::none(),
           py::arg("position") = Eigen::Vector3d::Zero(), py::arg("force") = Eigen::Vector3d::Zero(),
           "HYBRID: role, selection diagonal in [n, t, o] (default: the role's), fingertip target "
           "(palm frame, m) and force target (task frame, N).")
      .def("set_finger_joint_task",
           [](PyController& p, const std::string& finger, const Eigen::Vector4d& selection,
              const Eigen::Vector4d& position, const Eigen::Vector4d& torque) {
             const int f = p.hand->finger_index(finger);
             JointTask t;
             t.selection = selection;
             t.position = position;
             t.torque = torque;
             if (!p.ctrl->set_finger_joint_task(f, t)) {
               throw std::invalid_argument("set_finger_joint_task(" + finger +
                                           "): selection must be in [0, 1], all values finite");
             }
           },
           py::arg("finger"), py::arg("selection") = Eigen::Vector4d::Ones(),
           py::arg("position") = Eigen::Vector4d::Zero(), py::arg("torque") = Eigen::Vector4d::Zero(),
           "HYBRID: command the finger on its joints (seed 001 P/T-fingers) until the next "
           "set_finger_task on it: per joint (abduction, mcp, pip, dip) selection 1 = held at "
           "position (rad), 0 = torque (N m) beyond gravity and C qd.")
      .def("configure_link_contacts",
           [](PyController& p, const std::vector<LinkContactSpec>& contacts, double friction_weight,
              double normal_weight, double filter_hz) {
             LinkContactForceEstimatorConfig c;
             c.friction_weight = friction_weight;
             c.normal_weight = normal_weight;
             c.filter_hz = filter_hz;
             p.ctrl->configure_link_contacts(contacts, c);
           },
           py::arg("contacts"), py::arg("friction_weight") = LinkContactForceEstimatorConfig{}.friction_weight,
           py::arg("normal_weight") = LinkContactForceEstimatorConfig{}.normal_weight,
           py::arg("filter_hz") = 0.0,
           "Contacts on any finger link (LinkContactSpec) whose forces step() estimates from the "
           "measured tensions every tick (status().link_contact_force); [] removes them. Not "
           "real-time (it allocates): call it between ticks.")
      .def("set_link_contact",
           [](PyController& p, int i, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
             if (!p.ctrl->set_link_contact(i, point, normal)) {
               throw std::invalid_argument("set_link_contact: no link contact " + std::to_string(i) +
                                           ", or not a finite point and a unit normal");
             }
           },
           py::arg("i"), py::arg("point_in_link"), py::arg("normal_in_link"),
           "Move link contact i on its link (link frame, m; unit normal).")
      .def("clear_slip_events", [](PyController& p) { p.ctrl->clear_slip_events(); })
      .def_property_readonly("num_slip_events", [](const PyController& p) { return p.ctrl->slip_reflex().num_events(); },
                             "How many slip_events() would return (a cheap check per tick).")
      .def("slip_events", [](const PyController& p) {
        py::list out;
        const SlipReflex& r = p.ctrl->slip_reflex();
        for (int i = 0; i < r.num_events(); ++i) {
          out.append(slip_event_dict(r.event(i)));
        }
        return out;
      }, "Slip reflex events since the last clear_slip_events().")
      .def_property_readonly("config", [](const PyController& p) { return p.ctrl->config(); });

  m.def("slip_ratio", &SlipReflex::slip_ratio, py::arg("force"), py::arg("normal"),
        "|f_t| / f_n of a contact force against its inward unit normal (0 if f_n <= 0).");
}

}  // namespace dexhand::python
