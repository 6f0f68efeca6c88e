// Bindings of cpp/include/dexhand/slip (seed 000 ch. 2-6, the controlled-slip analysis),
// as the submodule dexhand._core.slip; dexhand.slip re-exports it.
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dexhand/slip/constraint_state.hpp"
#include "dexhand/slip/contact_stiffness.hpp"
#include "dexhand/slip/contact_type.hpp"
#include "dexhand/slip/contact_type_relation.hpp"
#include "dexhand/slip/finite_motion.hpp"
#include "dexhand/slip/grasp_force.hpp"
#include "dexhand/slip/gravity_strategy.hpp"
#include "dexhand/slip/hertz_contact.hpp"
#include "dexhand/slip/permissible_twists.hpp"
#include "dexhand/slip/preferred_twists.hpp"
#include "dexhand/slip/twist_cone.hpp"
#include "dexhand/spatial/virtual_coefficient.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {

using namespace dexhand::slip;
using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

std::vector<SpatialTransform> frames_of(const Rows3& points, const Rows3& normals) {
  if (points.rows() != normals.rows()) {
    throw std::invalid_argument(std::to_string(points.rows()) + " contact points but " +
                                std::to_string(normals.rows()) + " normals");
  }
  std::vector<SpatialTransform> f;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    f.push_back(contact_frame(points.row(i).transpose(), normals.row(i).transpose()));
  }
  return f;
}

}  // namespace

void bind_slip(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "slip", "Controlled-slip analysis (seed 000 ch. 2-6): contact types, permissible and "
              "preferred twists, grasp force focus, contact wrenches, Hertz, constraint states.");

  py::enum_<ContactType>(m, "ContactType", "Seed 000 sec. 2.3 numbering (1-4 fingertips, 5-8 others).")
      .value("SOFT_FINGER", ContactType::kSoftFinger)
      .value("POINT_WITH_FRICTION", ContactType::kPointWithFriction)
      .value("POINT_WITHOUT_FRICTION", ContactType::kPointWithoutFriction)
      .value("NO_CONTACT", ContactType::kNoContact)
      .value("PLANE_WITH_FRICTION", ContactType::kPlaneWithFriction)
      .value("LINE_WITH_FRICTION", ContactType::kLineWithFriction)
      .value("PLANE_WITHOUT_FRICTION", ContactType::kPlaneWithoutFriction)
      .value("LINE_WITHOUT_FRICTION", ContactType::kLineWithoutFriction);
  m.def("contact_type", &contact_type_from_number, py::arg("number"),
        "The contact type of number 1..8 (ValueError otherwise).");
  m.def("contact_type_name", &contact_type_name, py::arg("contact_type"));
  m.def("fingertip_contact_types", &fingertip_contact_types);
  m.def("basis_wrenches", &basis_wrenches, py::arg("contact_type"),
        "Fig. 2.2-2.3: unidirectional unit basis wrenches [f; m] in the contact frame (z the "
        "outward normal).");
  m.def("contact_frame", &contact_frame, py::arg("point"), py::arg("normal"),
        "SpatialTransform of the contact frame (z along the outward normal).");
  m.def("constraint_state_string", &constraint_state_string, py::arg("state"));
  m.def("constraint_state_code", &constraint_state_code, py::arg("state"));
  m.def("all_constraint_states", &all_constraint_states, py::arg("num_contacts"),
        py::arg("types") = fingertip_contact_types(), "Sec. 2.6: every state, n^m of them.");

  m.def("classify_twist",
        [](const Wrench& w, const Twist& t, double tol) -> std::string {
          switch (dexhand::classify_twist(w, t, tol)) {
            case TwistClass::kReciprocal: return "reciprocal";
            case TwistClass::kRepelling: return "repelling";
            case TwistClass::kContrary: return "contrary";
          }
          return "unknown";
        },
        py::arg("wrench"), py::arg("twist"), py::arg("tol") = 0.0,
        "Eq. 2.25-2.27 with the tolerance band of sec. 2.5.1: 'reciprocal', 'repelling' or "
        "'contrary'.");

  py::class_<ConeGenerators>(m, "ConeGenerators")
      .def_readonly("lineality", &ConeGenerators::lineality)
      .def_readonly("rays", &ConeGenerators::rays)
      .def_readonly("dimension", &ConeGenerators::dimension)
      .def_readonly("lineality_probe_sign", &ConeGenerators::lineality_probe_sign)
      .def_readonly("ray_probe_sign", &ConeGenerators::ray_probe_sign)
      .def("is_zero", &ConeGenerators::is_zero);
  py::class_<TwistCone>(m, "TwistCone", "{t : A t >= 0}, exact (cddlib, GMP rationals).")
      .def(py::init<>())
      .def(py::init<const ConeRows&>(), py::arg("rows"))
      .def_property_readonly("rows", &TwistCone::rows)
      .def_property_readonly("num_rows", &TwistCone::num_rows)
      .def("contains", &TwistCone::contains, py::arg("twist"))
      .def("generators", py::overload_cast<>(&TwistCone::generators, py::const_))
      .def("intersect", &TwistCone::intersect, py::arg("other"));
  m.def("planar_motion_cone", &planar_motion_cone);
  m.def("permissible_twists",
        [](const Rows3& points, const Rows3& normals, const ConstraintState& state) {
          return permissible_twists(frames_of(points, normals), state);
        },
        py::arg("points"), py::arg("normals"), py::arg("state"),
        "Eq. 2.48: the permissible twists of contacts at points (N x 3) with outward normals "
        "(N x 3) in the constraint state (N contact types).");

  py::enum_<SlipOutcome>(m, "SlipOutcome")
      .value("HELD", SlipOutcome::kHeld)
      .value("UNIQUE_TWIST", SlipOutcome::kUniqueTwist)
      .value("MULTIPLE_TWISTS", SlipOutcome::kMultipleTwists);
  py::class_<SlipMotion>(m, "SlipMotion")
      .def_readonly("outcome", &SlipMotion::outcome)
      .def_readonly("twist", &SlipMotion::twist)
      .def_readonly("closure", &SlipMotion::closure);
  m.def("preferred_twist_cone", &preferred_twists, py::arg("external_wrench"),
        "Eq. 3.1 (closed): {t : w_e . t >= 0}.");
  m.def("slip_motion", &slip_motion, py::arg("permissible"), py::arg("external_wrench"),
        "Eq. 3.2: T = Tp n permissible: held, one twist, or more.");
  m.def("optimal_external_wrench", &optimal_external_wrench, py::arg("candidates"),
        py::arg("desired"), py::arg("tol") = 0.0, "Eq. 3.3: indices of the best candidates.");

  py::class_<GravityAngles>(m, "GravityAngles")
      .def_readonly("theta", &GravityAngles::theta)
      .def_readonly("phi", &GravityAngles::phi)
      .def_readonly("max_work_per_weight", &GravityAngles::max_work_per_weight);
  m.def("gravity_wrench", &gravity_wrench, py::arg("theta"), py::arg("phi"), py::arg("mass"),
        py::arg("g") = 9.81, "Eq. 3.5 (object frame, N).");
  m.def("gravity_hand_rotation", &gravity_hand_rotation, py::arg("theta"), py::arg("phi"));
  m.def("gravity_work", &gravity_work, py::arg("theta"), py::arg("phi"), py::arg("mass"),
        py::arg("desired"), py::arg("g") = 9.81, "Eq. 3.6.");
  m.def("gravity_strategy_angles", &gravity_strategy_angles, py::arg("desired"), "Eq. 3.7.");

  py::class_<GraspForce>(m, "GraspForce")
      .def_readonly("forces", &GraspForce::forces)
      .def_readonly("magnitudes", &GraspForce::magnitudes)
      .def_readonly("wrenches", &GraspForce::wrenches)
      .def_readonly("contact_wrenches", &GraspForce::contact_wrenches)
      .def_readonly("all_pressing", &GraspForce::all_pressing);
  m.def("grasp_force_two_full", &grasp_force_two, py::arg("points"), py::arg("normals"),
        py::arg("magnitude"), "Eq. 4.6-4.14.");
  m.def("grasp_force_three_full", &grasp_force_three, py::arg("points"), py::arg("normals"),
        py::arg("focus"), py::arg("magnitude"), py::arg("focus_at_infinity") = false,
        "Eq. 4.17-4.26.");
  m.def("internal_force_dimension", py::overload_cast<int, int>(&internal_force_dimension),
        py::arg("num_contacts"), py::arg("freedoms"), "Eq. 4.27: 3(N-2)+U.");
  m.def("internal_force_dimension_of_points",
        py::overload_cast<const Eigen::Matrix<double, Eigen::Dynamic, 3>&>(&internal_force_dimension),
        py::arg("points"));

  py::class_<ContactWrenches>(m, "ContactWrenches")
      .def_readonly("displacement", &ContactWrenches::displacement)
      .def_readonly("contact_wrenches", &ContactWrenches::contact_wrenches)
      .def_readonly("stiffness", &ContactWrenches::stiffness);
  m.def("contact_wrenches",
        [](const Rows3& points, const Rows3& normals, const std::vector<FingertipStiffness>& k,
           const Wrench& we, const std::vector<Wrench>& wg) {
          return contact_wrenches(frames_of(points, normals), k, we, wg);
        },
        py::arg("points"), py::arg("normals"), py::arg("stiffness"), py::arg("external_wrench"),
        py::arg("grasp_wrenches") = std::vector<Wrench>{}, "Eq. 5.1-5.9.");

  m.def("hertz_compliance", &hertz_compliance, py::arg("modulus"), py::arg("poisson"),
        py::arg("modulus2") = std::numeric_limits<double>::infinity(), py::arg("poisson2") = 0.0);
  m.def("hertz_contact_radius", &hertz_contact_radius, py::arg("force"), py::arg("radius"),
        py::arg("modulus"), py::arg("poisson"),
        py::arg("modulus2") = std::numeric_limits<double>::infinity(), py::arg("poisson2") = 0.0,
        "Eq. 6.9 (SI: N, m, Pa; rigid counter-surface by default).");
  m.def("hertz_peak_pressure", &hertz_peak_pressure, py::arg("force"), py::arg("radius"),
        py::arg("modulus"), py::arg("poisson"),
        py::arg("modulus2") = std::numeric_limits<double>::infinity(), py::arg("poisson2") = 0.0);
  m.def("hertz_max_twisting_moment", &hertz_max_twisting_moment, py::arg("force"), py::arg("mu"),
        py::arg("radius"), py::arg("modulus"), py::arg("poisson"),
        py::arg("modulus2") = std::numeric_limits<double>::infinity(), py::arg("poisson2") = 0.0,
        "Eq. 6.15: M = 3 pi mu a F / 16 (N m).");
  m.def("hertz_twisting_coefficient", &hertz_twisting_coefficient, py::arg("mu"), py::arg("radius"),
        py::arg("modulus"), py::arg("poisson"),
        py::arg("modulus2") = std::numeric_limits<double>::infinity(), py::arg("poisson2") = 0.0,
        "Eq. 6.18: beta of M = beta F^(4/3).");
  m.def("coulomb_contact_type_2d", &coulomb_contact_type_2d, py::arg("tangential"),
        py::arg("normal"), py::arg("mu"), "Eq. 6.2 (fingertip numbering).");
  m.def("contact_type_from_wrench", &contact_type_from_wrench, py::arg("contact_wrench"),
        py::arg("mu"), py::arg("twisting_coefficient"));

  py::class_<LocalSurface>(m, "LocalSurface")
      .def_static("plane", &LocalSurface::plane)
      .def_static("sphere", &LocalSurface::sphere, py::arg("radius"))
      .def_static("cylinder", &LocalSurface::cylinder, py::arg("radius"),
                  py::arg("axis") = Eigen::Vector2d::UnitX())
      .def_readonly("radius", &LocalSurface::radius);
  m.def("finite_clearance", &finite_clearance, py::arg("surface"), py::arg("frame"),
        py::arg("twist"), py::arg("m"), "Eq. 2.40-2.41: z_traj - z_proj (m).");
  m.def("finite_motion_permitted", &finite_motion_permitted, py::arg("surface"), py::arg("frame"),
        py::arg("twist"), py::arg("m"), py::arg("steps") = 8, py::arg("tol") = 0.0, "Eq. 2.42.");

  py::class_<SlipContact>(m, "SlipContact")
      .def_readwrite("frame", &SlipContact::frame)
      .def_readwrite("stiffness", &SlipContact::stiffness)
      .def_readwrite("mu", &SlipContact::mu)
      .def_readwrite("twisting_coefficient", &SlipContact::twisting_coefficient)
      .def_readwrite("surface", &SlipContact::surface);
  m.def("make_slip_contact", &make_slip_contact, py::arg("point"), py::arg("normal"),
        py::arg("stiffness"), py::arg("mu"), py::arg("twisting_coefficient") = 0.0,
        py::arg("surface") = LocalSurface::plane());
  py::class_<SlipGrasp>(m, "SlipGrasp")
      .def(py::init<>())
      .def(py::init([](std::vector<SlipContact> c, bool planar, double step) {
             SlipGrasp g;
             g.contacts = std::move(c);
             g.planar = planar;
             g.finite_step = step;
             return g;
           }),
           py::arg("contacts"), py::arg("planar") = false, py::arg("finite_step") = 1e-3)
      .def_readwrite("contacts", &SlipGrasp::contacts)
      .def_readwrite("planar", &SlipGrasp::planar)
      .def_readwrite("finite_step", &SlipGrasp::finite_step);
  py::class_<StateMotion>(m, "StateMotion")
      .def_readonly("outcome", &StateMotion::outcome)
      .def_readonly("twist", &StateMotion::twist)
      .def_readonly("finite_blocked", &StateMotion::finite_blocked);
  py::class_<ConstraintStateMap>(m, "ConstraintStateMap")
      .def_readonly("magnitudes", &ConstraintStateMap::magnitudes)
      .def_readonly("external_wrenches", &ConstraintStateMap::external_wrenches)
      .def_readonly("codes", &ConstraintStateMap::codes)
      .def_readonly("outcomes", &ConstraintStateMap::outcomes)
      .def_readonly("states", &ConstraintStateMap::states)
      .def_readonly("twists", &ConstraintStateMap::twists);
  py::class_<MagnitudeInterval>(m, "MagnitudeInterval")
      .def_readonly("lo", &MagnitudeInterval::lo)
      .def_readonly("hi", &MagnitudeInterval::hi)
      .def("__repr__", [](const MagnitudeInterval& i) {
        return "MagnitudeInterval(" + std::to_string(i.lo) + ", " + std::to_string(i.hi) + ")";
      });
  m.def("constraint_state", &constraint_state, py::arg("grasp"), py::arg("grasp_wrenches"),
        py::arg("external_wrench"), "Eq. 5.9 + 6.17: the state [c1..cm].");
  m.def("grasp_permissible_twists", &grasp_permissible_twists, py::arg("grasp"), py::arg("state"));
  m.def("state_motion", &state_motion, py::arg("grasp"), py::arg("state"), py::arg("external_wrench"));
  m.def("constraint_state_map", &constraint_state_map, py::arg("grasp"),
        py::arg("unit_grasp_wrenches"), py::arg("magnitudes"), py::arg("external_wrenches"));
  m.def("grasp_force_range", &grasp_force_range, py::arg("grasp"), py::arg("unit_grasp_wrenches"),
        py::arg("external_wrench"), py::arg("desired"), py::arg("lo"), py::arg("hi"));
  m.def("grasp_force_boundaries", &grasp_force_boundaries, py::arg("grasp"),
        py::arg("unit_grasp_wrenches"), py::arg("external_wrench"), py::arg("lo"), py::arg("hi"));
}

}  // namespace dexhand::python
