// Bindings of cpp/include/dexhand/envelop (seed 001: enveloping grasps) and the exact
// polyhedra/LPs it rests on; also model/link_point_jacobian (contacts on inner links).
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dexhand/envelop/contact_force_set.hpp"
#include "dexhand/envelop/exact_polyhedron.hpp"
#include "dexhand/envelop/finger_contacts.hpp"
#include "dexhand/envelop/polyhedral_friction_cone.hpp"
#include "dexhand/envelop/positive_manipulation.hpp"
#include "dexhand/envelop/sphere_envelop_example.hpp"
#include "dexhand/envelop/torque_set.hpp"
#include "dexhand/envelop/total_force_set.hpp"
#include "dexhand/model/link_point_jacobian.hpp"
#include "named_enum.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {

using Kind = NamedEnum<PyramidKind>;  // bound in bind_grasp.cpp

}  // namespace

void bind_envelop(py::module_& m) {
  py::class_<PolyhedronGenerators>(m, "PolyhedronGenerators",
                                   "Vertices (n x k) and extreme rays (n x l) of a polyhedron.")
      .def_readonly("vertices", &PolyhedronGenerators::vertices)
      .def_readonly("rays", &PolyhedronGenerators::rays)
      .def_property_readonly("empty", &PolyhedronGenerators::empty)
      .def_property_readonly("bounded", &PolyhedronGenerators::bounded);
  m.def("polyhedron_generators", &polyhedron_generators, py::arg("A_eq"), py::arg("b_eq"),
        py::arg("A_in"), py::arg("b_in"),
        "Exact (cddlib, GMP rational) vertices and rays of {x : A_eq x = b_eq, A_in x <= b_in}.");
  py::enum_<LpStatus>(m, "LpStatus", "The answer of an exact LP.")
      .value("OPTIMAL", LpStatus::kOptimal)
      .value("INFEASIBLE", LpStatus::kInfeasible)
      .value("UNBOUNDED", LpStatus::kUnbounded);
  py::class_<LinearProgramResult>(m, "LinearProgramResult")
      .def_readonly("status", &LinearProgramResult::status)
      .def_readonly("value", &LinearProgramResult::value)
      .def_readonly("value_sign", &LinearProgramResult::value_sign)
      .def_readonly("x", &LinearProgramResult::x);
  m.def("exact_lp_maximize", &exact_lp_maximize, py::arg("c"), py::arg("A_eq"), py::arg("b_eq"),
        py::arg("A_in"), py::arg("b_in"),
        "Exact LP: maximize c^T x s.t. A_eq x = b_eq, A_in x <= b_in; status LpStatus.OPTIMAL, "
        "INFEASIBLE or UNBOUNDED.");

  py::class_<FingerContacts>(m, "FingerContacts", R"pbdoc(
    One finger's contacts on an enveloped object (seed 001 eq. 1-2): contacts (palm
    frame) and the stacked contact Jacobian (3m x s), tau = J^T f.
  )pbdoc")
      .def(py::init([](std::vector<Contact> contacts, const Eigen::MatrixXd& jacobian) {
             FingerContacts f{std::move(contacts), jacobian};
             check_finger_contacts(f, "FingerContacts");
             return f;
           }),
           py::arg("contacts"), py::arg("jacobian"))
      .def_readonly("contacts", &FingerContacts::contacts)
      .def_readonly("jacobian", &FingerContacts::jacobian)
      .def_property_readonly("num_contacts", &FingerContacts::num_contacts)
      .def_property_readonly("num_joints", &FingerContacts::num_joints);
  m.def("revolute_point_jacobian", &revolute_point_jacobian, py::arg("joint_origins"),
        py::arg("joint_axes"), py::arg("link"), py::arg("point"),
        "3 x s Jacobian of a point on link `link` of a chain of revolute joints.");
  m.def(
      "link_point_jacobian",
      [](const PyHandModel& h, const Eigen::VectorXd& q, const std::string& link,
         const Eigen::Vector3d& point) {
        const LinkPointJacobian J =
            link_point_jacobian(*h.model, h.joints(q, "link_point_jacobian q"), link, point);
        return py::make_tuple(J.finger, J.point, Eigen::MatrixXd(J.jacobian));
      },
      py::arg("hand"), py::arg("q"), py::arg("link"), py::arg("point_in_link"),
      "(finger, point in palm frame, 3 x 4 Jacobian) of a point on any finger link.");

  m.def(
      "polyhedral_cone_span",
      [](const Contact& c, int sides, Kind kind) {
        return polyhedral_cone_span(c, sides, kind);
      },
      py::arg("contact"), py::arg("sides") = 4, py::arg("kind") = Kind(PyramidKind::kCircumscribed),
      "Seed 001 eq. 3-4: unit span vectors (3 x L, palm frame) of the L-faced cone.");

  py::class_<ContactForceSet>(m, "ContactForceSet")
      .def_readonly("span", &ContactForceSet::span)
      .def_readonly("lambda_vertices", &ContactForceSet::lambda_vertices)
      .def_readonly("lambda_rays", &ContactForceSet::lambda_rays)
      .def_readonly("force_vertices", &ContactForceSet::force_vertices)
      .def_readonly("force_rays", &ContactForceSet::force_rays)
      .def_property_readonly("empty", &ContactForceSet::empty)
      .def_property_readonly("bounded", &ContactForceSet::bounded);
  m.def(
      "contact_force_set",
      [](const FingerContacts& f, const Eigen::VectorXd& tau, int sides, Kind kind) {
        return contact_force_set(f, tau, sides, kind);
      },
      py::arg("finger"), py::arg("tau"), py::arg("sides") = 4, py::arg("kind") = Kind(PyramidKind::kCircumscribed),
      "Seed 001 eq. 7-9: {V lambda : J^T V lambda = tau, lambda >= 0}, exact vertices and rays.");

  py::class_<TotalForceSet>(m, "TotalForceSet")
      .def_readonly("vertices", &TotalForceSet::vertices)
      .def_readonly("rays", &TotalForceSet::rays)
      .def_property_readonly("empty", &TotalForceSet::empty)
      .def_property_readonly("bounded", &TotalForceSet::bounded);
  m.def("total_wrench_map", &total_wrench_map, py::arg("finger"), py::arg("center"),
        "Seed 001 eq. 10-11: [G_F; G_M] (6 x 3m) about `center`.");
  m.def(
      "total_force_set",
      [](const std::vector<FingerContacts>& f, const std::vector<Eigen::VectorXd>& taus,
         const Eigen::Vector3d& c, int sides, Kind kind) {
        return total_force_set(f, taus, c, sides, kind);
      },
      py::arg("fingers"), py::arg("taus"), py::arg("center"), py::arg("sides") = 4,
      py::arg("kind") = Kind(PyramidKind::kCircumscribed),
      "Seed 001 eq. 12-13: T-total force/moment set, 6 x k vertices [f; m] and rays.");

  py::class_<DesiredRegion>(m, "DesiredRegion",
                            "Desired T-total force/moment region: c_i^T f >= 0, c_j^T m >= 0.")
      .def(py::init([](const Eigen::Matrix3Xd& f, const Eigen::Matrix3Xd& mo) {
             return DesiredRegion{f, mo};
           }),
           py::arg("force_normals"), py::arg("moment_normals") = Eigen::Matrix3Xd(3, 0))
      .def_readonly("force_normals", &DesiredRegion::force_normals)
      .def_readonly("moment_normals", &DesiredRegion::moment_normals);
  py::class_<TorqueSetMembership>(m, "TorqueSetMembership")
      .def_readonly("in_set", &TorqueSetMembership::in_set)
      .def_readonly("within_limits", &TorqueSetMembership::within_limits)
      .def_readonly("realizable", &TorqueSetMembership::realizable)
      .def_readonly("hyperplane_holds", &TorqueSetMembership::hyperplane_holds)
      .def_readonly("margins", &TorqueSetMembership::margins)
      .def_readonly("witness_lambda", &TorqueSetMembership::witness_lambda)
      .def_readonly("witness_hyperplane", &TorqueSetMembership::witness_hyperplane);
  m.def(
      "torque_set_membership",
      [](const std::vector<FingerContacts>& f, const std::vector<Eigen::VectorXd>& taus,
         const Eigen::Vector3d& c, const DesiredRegion& region,
         const std::vector<Eigen::VectorXd>& lo, const std::vector<Eigen::VectorXd>& hi, int sides,
         Kind kind) {
        return torque_set_membership(f, taus, c, region, lo, hi, sides, kind);
      },
      py::arg("fingers"), py::arg("taus"), py::arg("center"), py::arg("region"),
      py::arg("tau_min") = std::vector<Eigen::VectorXd>{},
      py::arg("tau_max") = std::vector<Eigen::VectorXd>{}, py::arg("sides") = 4,
      py::arg("kind") = Kind(PyramidKind::kCircumscribed),
      "Seed 001 Theorem 1 (eq. 14-18): whether the torques lie in T_c, exactly.");

  py::class_<ProjectionPlane>(m, "ProjectionPlane", "Seed 001 sec. 4.1: a plane Pi of Theorem 2.")
      .def(py::init([](const Eigen::Vector3d& push, const Eigen::Vector3d& up, double phi,
                       const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
             ProjectionPlane p{push, up, phi, e1, e2};
             check_projection_plane(p);
             return p;
           }),
           py::arg("push"), py::arg("up"), py::arg("friction_angle"), py::arg("edge1"),
           py::arg("edge2"))
      .def_readonly("push", &ProjectionPlane::push)
      .def_readonly("up", &ProjectionPlane::up)
      .def_readonly("friction_angle", &ProjectionPlane::friction_angle)
      .def_readonly("edge1", &ProjectionPlane::edge1)
      .def_readonly("edge2", &ProjectionPlane::edge2);
  m.def("desired_region", &desired_region, py::arg("planes"),
        "F^(d) of Theorem 2's planes as supporting hyperplanes for Theorem 1.");
  py::class_<ManipulationCheck>(m, "ManipulationCheck")
      .def_readonly("force_in_region", &ManipulationCheck::force_in_region)
      .def_readonly("case1", &ManipulationCheck::case1)
      .def_readonly("case2", &ManipulationCheck::case2)
      .def_readonly("holds", &ManipulationCheck::holds)
      .def_readonly("moment_edge1_min", &ManipulationCheck::moment_edge1_min)
      .def_readonly("moment_edge1_max", &ManipulationCheck::moment_edge1_max)
      .def_readonly("moment_edge2_min", &ManipulationCheck::moment_edge2_min)
      .def_readonly("moment_edge2_max", &ManipulationCheck::moment_edge2_max);
  m.def(
      "positive_manipulation",
      [](const std::vector<FingerContacts>& f, const std::vector<Eigen::VectorXd>& taus,
         const Eigen::Vector3d& c, const std::vector<ProjectionPlane>& planes, int sides,
         Kind kind, const Eigen::Vector3d& g) {
        return positive_manipulation(f, taus, c, planes, sides, kind, g);
      },
      py::arg("fingers"), py::arg("taus"), py::arg("center"), py::arg("planes"),
      py::arg("sides") = 4, py::arg("kind") = Kind(PyramidKind::kCircumscribed),
      py::arg("gravity_force") = Eigen::Vector3d::Zero().eval(),
      "Seed 001 Theorem 2 on every plane: positive manipulation along the P-finger; "
      "gravity_force (N, palm frame): its part along the P-finger surface joins the T-total force.");

  py::class_<SphereEnvelopExample>(m, "SphereEnvelopExample",
                                   "Seed 001 sec. 4.2: the sphere, two T-fingers, one P-finger.")
      .def_readonly("radius", &SphereEnvelopExample::radius)
      .def_readonly("finger_distance", &SphereEnvelopExample::finger_distance)
      .def_readonly("friction_angle", &SphereEnvelopExample::friction_angle)
      .def_readonly("sides", &SphereEnvelopExample::sides)
      .def_readonly("theta1", &SphereEnvelopExample::theta1)
      .def_readonly("theta2", &SphereEnvelopExample::theta2)
      .def_readonly("base_angle", &SphereEnvelopExample::base_angle)
      .def_readonly("center", &SphereEnvelopExample::center)
      .def_readonly("fingers", &SphereEnvelopExample::fingers)
      .def_readonly("finger_points", &SphereEnvelopExample::finger_points)
      .def_readonly("p_finger_contact", &SphereEnvelopExample::p_finger_contact)
      .def_readonly("planes", &SphereEnvelopExample::planes)
      .def("torques", &SphereEnvelopExample::torques, py::arg("tau11"), py::arg("tau12"),
           "The same (tau_11, tau_12) on both T-fingers.");
  m.def("sphere_envelop_example", &sphere_envelop_example, py::arg("plane_tilt") = M_PI / 36,
        py::arg("base_angle") = 77 * M_PI / 180, py::arg("finger_distance") = 0.1);
}

}  // namespace dexhand::python
