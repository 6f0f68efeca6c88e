// Bindings of cpp/include/dexhand/control: the tick's inputs and outputs, the tendon
// allocator, and (as they land) the controller.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "dexhand/control/controller_config.hpp"
#include "dexhand/control/grasp_controller.hpp"
#include "dexhand/control/hand_io.hpp"
#include "dexhand/control/slip_reflex.hpp"
#include "dexhand/control/tendon_allocator.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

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

  py::class_<TendonForceEstimatorConfig>(m, "EstimatorConfig",
                                         "Tendon force estimator settings (seed 004 sec. 6).")
      .def(py::init<>())
      .def_readwrite("singular_threshold", &TendonForceEstimatorConfig::singular_threshold, "m/rad")
      .def_readwrite("max_damping", &TendonForceEstimatorConfig::max_damping, "m/rad")
      .def_readwrite("filter_hz", &TendonForceEstimatorConfig::filter_hz, "Hz; 0 = off")
      .def_readwrite("dt", &TendonForceEstimatorConfig::dt, "s");
  py::class_<SlipReflexConfig>(m, "SlipReflexConfig", "Slip reflex settings (seed 004 sec. 6.1).")
      .def(py::init<>())
      .def_readwrite("threshold", &SlipReflexConfig::threshold, "|f_t|/f_n (0.35)")
      .def_readwrite("hysteresis", &SlipReflexConfig::hysteresis)
      .def_readwrite("debounce_ticks", &SlipReflexConfig::debounce_ticks)
      .def_readwrite("raise_rate", &SlipReflexConfig::raise_rate, "N/s")
      .def_readwrite("decay_rate", &SlipReflexConfig::decay_rate, "N/s")
      .def_readwrite("max_grip", &SlipReflexConfig::max_grip, "N")
      .def_readwrite("min_normal_force", &SlipReflexConfig::min_normal_force, "N");
  py::class_<ContactTrackerConfig>(m, "ContactConfig", "Contact detection on the estimated force.")
      .def(py::init<>())
      .def_readwrite("force_on", &ContactTrackerConfig::force_on, "N")
      .def_readwrite("force_off", &ContactTrackerConfig::force_off, "N")
      .def_readwrite("max_gap", &ContactTrackerConfig::max_gap, "m");

  using C = ControllerConfig;
  py::class_<C>(m, "ControllerConfig", "Gains, thresholds and limits of the GraspController.")
      .def(py::init<>())
      .def_readwrite("dt", &C::dt)
      .def_readwrite("object", &C::object, "bundled object name or object URDF path")
      .def_readwrite("gravity", &C::gravity, "gravity in the palm frame (3, m/s^2)")
      .def_readwrite("pretension", &C::pretension)
      .def_readwrite("max_tension_rate", &C::max_tension_rate)
      .def_readwrite("grasp_fingers", &C::grasp_fingers, "bit mask: thumb 1, index 2, middle 4, ring 8")
      .def_readwrite("mu", &C::mu)
      .def_readwrite("cone_sides", &C::cone_sides)
      .def_readwrite("f_min", &C::f_min)
      .def_readwrite("f_max", &C::f_max)
      .def_readwrite("grip", &C::grip)
      .def_readwrite("kp_position", &C::kp_position)
      .def_readwrite("kv_position", &C::kv_position)
      .def_readwrite("kp_rotation", &C::kp_rotation)
      .def_readwrite("kv_rotation", &C::kv_rotation)
      .def_readwrite("ks_internal", &C::ks_internal)
      .def_readwrite("ki_position", &C::ki_position)
      .def_readwrite("ki_rotation", &C::ki_rotation)
      .def_readwrite("qp_time_limit_us", &C::qp_time_limit_us)
      .def_readwrite("grasp_stiffness", &C::grasp_stiffness, "N/m per finger (HOLD, MANIPULATE)")
      .def_readwrite("grasp_damping", &C::grasp_damping, "N s/m per finger")
      .def_readwrite("object_rotation_stiffness", &C::object_rotation_stiffness, "N m/rad")
      .def_readwrite("object_rotation_damping", &C::object_rotation_damping, "N m s/rad")
      .def_readwrite("max_internal_correction", &C::max_internal_correction)
      .def_readwrite("max_object_acceleration", &C::max_object_acceleration)
      .def_readwrite("posture_kp", &C::posture_kp)
      .def_readwrite("posture_kd", &C::posture_kd)
      .def_readwrite("damping_lambda", &C::damping_lambda)
      .def_readwrite("finger_kd", &C::finger_kd)
      .def_readwrite("close_speed", &C::close_speed)
      .def_readwrite("close_stiffness", &C::close_stiffness)
      .def_readwrite("close_damping", &C::close_damping)
      .def_readwrite("close_max_force", &C::close_max_force)
      .def_readwrite("close_threshold", &C::close_threshold)
      .def_readwrite("close_debounce_ticks", &C::close_debounce_ticks)
      .def_readwrite("hybrid_stiffness", &C::hybrid_stiffness)
      .def_readwrite("hybrid_damping", &C::hybrid_damping)
      .def_readwrite("hybrid_force_gain", &C::hybrid_force_gain)
      .def_readwrite("stale_after", &C::stale_after)
      .def_readwrite("joint_margin", &C::joint_margin)
      .def_readwrite("max_joint_velocity", &C::max_joint_velocity)
      .def_readwrite("max_tension_reading", &C::max_tension_reading)
      .def_readwrite("max_object_distance", &C::max_object_distance)
      .def_readwrite("joint_limit_stiffness", &C::joint_limit_stiffness)
      .def_readwrite("estimator", &C::estimator)
      .def_readwrite("slip", &C::slip)
      .def_readwrite("contact", &C::contact)
      .def("validate", [](const C& c, const PyHandModel& h) { c.validate(*h.model); }, py::arg("hand"),
           "Raise ValueError naming the first field out of range.");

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
      });

  // The Python controller keeps its hand alive (shared_ptr) for its lifetime.
  struct PyController {
    std::shared_ptr<const HandModel> hand;
    std::unique_ptr<GraspController> ctrl;
  };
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
      .def("clear_slip_events", [](PyController& p) { p.ctrl->clear_slip_events(); })
      .def_property_readonly("num_slip_events", [](const PyController& p) { return p.ctrl->slip_reflex().num_events(); },
                             "How many slip_events() would return (a cheap check per tick).")
      .def("slip_events", [](const PyController& p) {
        py::list out;
        const SlipReflex& r = p.ctrl->slip_reflex();
        for (int i = 0; i < r.num_events(); ++i) {
          const SlipEvent& e = r.event(i);
          py::dict d;
          d["finger"] = e.finger;
          d["ratio"] = e.ratio;
          d["threshold"] = e.threshold;
          d["action"] = e.action == SlipEvent::kRaiseGrip ? "raise_grip" : "release";
          d["grip"] = e.grip_before;
          d["time"] = e.time;
          out.append(d);
        }
        return out;
      }, "Slip reflex events since the last clear_slip_events().")
      .def_property_readonly("config", [](const PyController& p) { return p.ctrl->config(); });

  m.def("slip_ratio", &SlipReflex::slip_ratio, py::arg("force"), py::arg("normal"),
        "|f_t| / f_n of a contact force against its inward unit normal (0 if f_n <= 0).");
}

}  // namespace dexhand::python
