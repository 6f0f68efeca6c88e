// Bindings of cpp/include/dexhand/multi_object (seed 002: several objects under rolling
// contacts): the grasp, I_M, I_I/I_IO and Conditions 1-3 as methods, and table 1.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dexhand/multi_object/acceleration_condition.hpp"
#include "dexhand/multi_object/grasp_conditions.hpp"
#include "dexhand/multi_object/multi_object_grasp.hpp"
#include "dexhand/multi_object/rolling_controller.hpp"
#include "dexhand/multi_object/table1_grasps.hpp"
#include "named_enum.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {

using Space = NamedEnum<GraspSpace>;

}  // namespace

void bind_multi_object(py::module_& m) {
  bind_named_enum<GraspSpace>(m, "GraspSpace", "grasp space",
                              "Planar (3 coordinates per object, 2 rows per contact) or spatial (6, 4).",
                              {{"PLANAR", GraspSpace::kPlanar, {"planar"}},
                               {"SPATIAL", GraspSpace::kSpatial, {"spatial"}}});
  py::class_<GraspObject>(m, "GraspObject", "An object: centre (m), mass (kg), inertia (kg m^2).")
      .def(py::init([](const Eigen::Vector3d& c, double mass, const Eigen::Matrix3d& I) {
             return GraspObject{c, mass, I};
           }),
           py::arg("center"), py::arg("mass") = 1.0,
           py::arg("inertia") = Eigen::Matrix3d::Identity())
      .def_readonly("center", &GraspObject::center)
      .def_readonly("mass", &GraspObject::mass)
      .def_readonly("inertia", &GraspObject::inertia);
  py::class_<FingerObjectContact>(m, "FingerObjectContact")
      .def(py::init([](int object, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double mu,
                       double mu_t) { return FingerObjectContact{object, p, n, mu, mu_t}; }),
           py::arg("object"), py::arg("point"), py::arg("normal"), py::arg("mu") = 0.5,
           py::arg("mu_torsion") = 0.0)
      .def_readonly("object", &FingerObjectContact::object)
      .def_readonly("point", &FingerObjectContact::point)
      .def_readonly("normal", &FingerObjectContact::normal)
      .def_readonly("mu", &FingerObjectContact::mu)
      .def_readonly("mu_torsion", &FingerObjectContact::mu_torsion);
  py::class_<ObjectObjectContact>(m, "ObjectObjectContact",
                                  "Contact where object_l pushes object_i (object_i < object_l).")
      .def(py::init([](int i, int l, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double mu,
                       double mu_t) { return ObjectObjectContact{i, l, p, n, mu, mu_t}; }),
           py::arg("object_i"), py::arg("object_l"), py::arg("point"), py::arg("normal"),
           py::arg("mu") = 0.5, py::arg("mu_torsion") = 0.0)
      .def_readonly("object_i", &ObjectObjectContact::object_i)
      .def_readonly("object_l", &ObjectObjectContact::object_l)
      .def_readonly("point", &ObjectObjectContact::point)
      .def_readonly("normal", &ObjectObjectContact::normal)
      .def_readonly("mu", &ObjectObjectContact::mu)
      .def_readonly("mu_torsion", &ObjectObjectContact::mu_torsion);
  py::class_<Condition3Result>(m, "Condition3Result")
      .def_readonly("evaluated", &Condition3Result::evaluated)
      .def_readonly("holds", &Condition3Result::holds)
      .def_readonly("reason", &Condition3Result::reason)
      .def_readonly("direction_feasible", &Condition3Result::direction_feasible)
      .def_readonly("pair_margin", &Condition3Result::pair_margin)
      .def_readonly("v1_columns", &Condition3Result::v1_columns)
      .def("__bool__", [](const Condition3Result& r) { return r.holds; });

  py::class_<MultiObjectGrasp>(m, "MultiObjectGrasp", R"pbdoc(
    Seed 002: m objects, n finger contacts, r object-object contacts, rolling everywhere.
    space: 'planar' (3 coordinates per object, 2 rows per contact) or 'spatial' (6, 4).
  )pbdoc")
      .def(py::init([](Space space, std::vector<GraspObject> o,
                       std::vector<FingerObjectContact> f, std::vector<ObjectObjectContact> c) {
             return MultiObjectGrasp(space, std::move(o), std::move(f),
                                     std::move(c));
           }),
           py::arg("space"), py::arg("objects"), py::arg("finger_contacts"),
           py::arg("object_contacts") = std::vector<ObjectObjectContact>{})
      .def_property_readonly("space", &MultiObjectGrasp::space)
      .def_property_readonly("num_objects", &MultiObjectGrasp::num_objects)
      .def_property_readonly("num_fingers", &MultiObjectGrasp::num_fingers)
      .def_property_readonly("num_object_contacts", &MultiObjectGrasp::num_object_contacts)
      .def("D_L", &MultiObjectGrasp::D_L)
      .def("D_LB", &MultiObjectGrasp::D_LB)
      .def("D_O", &MultiObjectGrasp::D_O)
      .def("D_B", &MultiObjectGrasp::D_B)
      .def("mass_matrix", &MultiObjectGrasp::mass_matrix)
      .def("motion_dimension",
           [](const MultiObjectGrasp& g, double tol) { return motion_dimension(g, tol); },
           py::arg("tol") = kMultiObjectRankTolerance, "I_M (Def. 1, eq. 4).")
      .def("internal_force_dimensions",
           [](const MultiObjectGrasp& g, double tol) {
             const InternalForceDimensions d = internal_force_dimensions(g, tol);
             return py::make_tuple(d.total, d.among_objects);
           },
           py::arg("tol") = kMultiObjectRankTolerance, "(I_I, I_IO) (Def. 2, eq. 14-15).")
      .def("object_motion_basis",
           [](const MultiObjectGrasp& g, double tol) { return object_motion_basis(g, tol); },
           py::arg("tol") = kMultiObjectRankTolerance, "B: orthonormal basis of Ker D_O.")
      .def("dependency_matrix", [](const MultiObjectGrasp& g) { return dependency_matrix(g); },
           "A of eq. 10.")
      .def("object_contact_forces",
           [](const MultiObjectGrasp& g, const Eigen::VectorXd& f,
              const std::optional<Eigen::VectorXd>& b) {
             return object_contact_forces(g, f, b ? *b : Eigen::VectorXd::Zero(g.D_O().rows()));
           },
           py::arg("f_CB"), py::arg("b") = py::none(), "f_CO of eq. 11 (b = 0: at rest).")
      .def("condition_1",
           [](const MultiObjectGrasp& g, double tol) { return condition_1(g, tol); },
           py::arg("tol") = kMultiObjectRankTolerance, "Condition 1 (eq. 7): Ker L = 0.")
      .def("condition_2",
           [](const MultiObjectGrasp& g, double tol) { return condition_2(g, tol); },
           py::arg("tol") = kMultiObjectRankTolerance, "Condition 2 (eq. 12): rank D_O = cr.")
      .def("condition_3",
           [](const MultiObjectGrasp& g, int sides, double tol) {
             return condition_3(g, sides, tol).holds;
           },
           py::arg("sides") = 4, py::arg("tol") = kMultiObjectRankTolerance,
           "Condition 3 (eq. 16-19) by exact LPs; False also when not evaluable.")
      .def("condition_3_details",
           [](const MultiObjectGrasp& g, int sides, double tol) {
             return condition_3(g, sides, tol);
           },
           py::arg("sides") = 4, py::arg("tol") = kMultiObjectRankTolerance);
  py::class_<RollingController>(m, "RollingController", R"pbdoc(
    Seed 002 eq. 22-24: object-motion control of several objects under rolling
    contacts, zeta the coordinates of the motions Ker D_O allows (motion_basis).
  )pbdoc")
      .def(py::init<const MultiObjectGrasp&, const Eigen::MatrixXd&, const Eigen::MatrixXd&>(),
           py::arg("grasp"), py::arg("finger_jacobian"), py::arg("finger_inertia"))
      .def_property_readonly("motion_dimension", &RollingController::motion_dimension)
      .def_property_readonly("internal_dimension", &RollingController::internal_dimension)
      .def_property_readonly("motion_basis", &RollingController::motion_basis)
      .def_property_readonly("finger_motion_map", &RollingController::finger_motion_map)
      .def_property_readonly("inertia", &RollingController::inertia)
      .def_property_readonly("internal_basis", &RollingController::internal_basis)
      .def("torque", &RollingController::torque, py::arg("e"), py::arg("e_dot"),
           py::arg("zeta_dd_d"), py::arg("kp"), py::arg("kv"), py::arg("k"), py::arg("h"),
           "Eq. 22-23: joint torques.")
      .def("torque_into", &RollingController::torque_into, py::arg("e"), py::arg("e_dot"),
           py::arg("zeta_dd_d"), py::arg("kp"), py::arg("kv"), py::arg("k"), py::arg("h"),
           py::arg("tau").noconvert(),
           "Eq. 22-23 into tau (a float64 numpy vector of s entries, written in place, no "
           "allocation in C++); False and tau zeroed on a bad size or non-finite input.")
      .def_property_readonly("rejected_calls", &RollingController::rejected_calls)
      .def("contact_forces", &RollingController::contact_forces, py::arg("e"), py::arg("e_dot"),
           py::arg("zeta_dd_d"), py::arg("kp"), py::arg("kv"), py::arg("k"), py::arg("h"))
      .def("joint_velocity", &RollingController::joint_velocity, py::arg("zeta_d_minus_zeta"),
           py::arg("gain"), "Eq. 24: joint velocities.");
  m.def("table1_grasp", &table1_grasp, py::arg("which"),
        "Seed 002 fig. 3 / table 1: grasp 'a', 'b', 'c' or 'd'.");
}

}  // namespace dexhand::python
