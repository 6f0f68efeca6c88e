// Bindings of cpp/include/dexhand/grasp: Contact, Grasp (G, H, J and the analysis),
// friction cones, force closure, Ferrari-Canny, and the force distribution
// (ForceDistribution, with a workspace; distribute_forces, one-shot).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "dexhand/grasp/contact.hpp"
#include "dexhand/grasp/ferrari_canny.hpp"
#include "dexhand/grasp/distribution_feasibility.hpp"
#include "dexhand/grasp/force_closure.hpp"
#include "dexhand/grasp/force_distribution.hpp"
#include "dexhand/grasp/friction_cone.hpp"
#include "dexhand/grasp/grasp.hpp"
#include "dexhand/grasp/grasp_properties.hpp"
#include "named_enum.hpp"
#include "python_hand_model.hpp"

namespace py = pybind11;

namespace dexhand::python {

namespace {

using Kind = NamedEnum<PyramidKind>;
using Model = NamedEnum<ContactModel>;

FerrariCannyOptions fc_options(int sides, Kind kind, std::optional<double> torque_length) {
  FerrariCannyOptions o;
  o.cone_sides = sides;
  o.kind = kind;
  o.torque_length = torque_length.value_or(0.0);
  return o;
}

struct PyForceDistribution {
  std::unique_ptr<ForceDistribution> fd;
};

ForceDistributionSettings make_settings(int cone_sides, Kind kind, double eps_abs, double eps_rel,
                                        double rho, int max_iter, double time_limit_us,
                                        std::optional<std::vector<double>> weights, bool reuse_active_set,
                                        int polish_interval, double cone_margin, int adaptive_rho_interval,
                                        int max_polish_solves) {
  ForceDistributionSettings s;
  s.cone_sides = cone_sides;
  s.kind = kind;
  s.eps_abs = eps_abs;
  s.eps_rel = eps_rel;
  s.rho = rho;
  s.max_iter = max_iter;
  s.time_limit_us = time_limit_us;
  if (weights) s.weights = *weights;
  s.reuse_active_set = reuse_active_set;
  s.polish_interval = polish_interval;
  s.cone_margin = cone_margin;
  s.adaptive_rho_interval = adaptive_rho_interval;
  s.max_polish_solves = max_polish_solves;
  return s;
}

ForceDistributionResult run(ForceDistribution& fd, const Grasp& g, const Eigen::VectorXd& w, double f_min,
                            double f_max, const std::optional<Eigen::VectorXd>& desired) {
  if (w.size() != 6) throw std::invalid_argument("external_wrench must have 6 entries [f; m]");
  if (desired && desired->size() != g.num_forces()) {
    throw std::invalid_argument("desired_internal must have " + std::to_string(g.num_forces()) + " entries");
  }
  const Wrench ww = w;
  return desired ? fd.solve(g, ww, f_min, f_max, *desired) : fd.solve(g, ww, f_min, f_max);
}

}  // namespace

void bind_grasp(py::module_& m) {
  bind_named_enum<ContactModel>(m, "ContactModel", "contact model",
                                "Contact models (seed 003): the transmitted components of a contact.",
                                {{"FRICTIONLESS", ContactModel::kFrictionless, {"frictionless", "pcwof"}},
                                 {"HARD", ContactModel::kHardFinger, {"hard", "hard_finger", "pcwf"}},
                                 {"SOFT", ContactModel::kSoftFinger, {"soft", "soft_finger"}}});
  bind_named_enum<PyramidKind>(m, "PyramidKind", "pyramid kind",
                               "Linearised friction cone: inscribed in the exact cone (safe) or "
                               "circumscribed about it (optimistic).",
                               {{"INSCRIBED", PyramidKind::kInscribed, {"inscribed", "inner"}},
                                {"CIRCUMSCRIBED", PyramidKind::kCircumscribed, {"circumscribed", "outer"}}});
  py::enum_<ForceStatus>(m, "ForceStatus", "Why a force distribution succeeded or not.")
      .value("SOLVED", ForceStatus::kSolved)
      .value("INFEASIBLE", ForceStatus::kInfeasible)
      .value("MAX_ITERATIONS", ForceStatus::kMaxIterations)
      .value("TIME_LIMIT", ForceStatus::kTimeLimit)
      .value("INACCURATE", ForceStatus::kInaccurate)
      .value("CHECK_FAILED", ForceStatus::kCheckFailed)
      .value("UNBALANCEABLE", ForceStatus::kUnbalanceable)
      .value("RANK_CHANGED", ForceStatus::kRankChanged)
      .value("BAD_INPUT", ForceStatus::kBadInput)
      .value("SOLVER_ERROR", ForceStatus::kSolverError);

  py::class_<Contact>(m, "Contact", R"pbdoc(
    A contact in the palm frame: point (m), inward normal (toward the object), model
    (ContactModel, or 'frictionless' | 'hard' | 'soft'), friction coefficient mu, torsional coefficient
    mu_torsion (m, soft fingers: |m_n| <= mu_torsion f_n).

    Contact frame {n, t, o}: n the unit inward normal, t the projection of `tangent`
    (default: the palm axis with the smallest |n_k|) onto the tangent plane, o = n x t.
    Contact-frame components are [f_n, f_t, f_o (, m_n)].
  )pbdoc")
      .def(py::init([](const Eigen::Vector3d& p, const Eigen::Vector3d& n, Model model, double mu,
                       double mu_torsion, std::optional<Eigen::Vector3d> tangent) {
             return Contact(p, n, model, mu, mu_torsion,
                            tangent.value_or(Eigen::Vector3d::Zero()));
           }),
           py::arg("point"), py::arg("normal"), py::arg("model") = Model(ContactModel::kHardFinger), py::arg("mu") = 0.5,
           py::arg("mu_torsion") = 0.0, py::arg("tangent") = py::none())
      .def_property_readonly("point", &Contact::point)
      .def_property_readonly("normal", &Contact::normal)
      .def_property_readonly("tangent", &Contact::tangent)
      .def_property_readonly("bitangent", &Contact::bitangent)
      .def_property_readonly("frame", &Contact::frame, "3 x 3 rotation, columns [n t o] in the palm frame.")
      .def_property_readonly("model", &Contact::model)
      .def_property_readonly("mu", &Contact::mu)
      .def_property_readonly("mu_torsion", &Contact::mu_torsion)
      .def_property_readonly("size", &Contact::size, "Number of transmitted components (1, 3 or 4).")
      .def("__repr__", [](const Contact& c) {
        return "<dexhand.Contact " + std::string(to_string(c.model())) + " mu=" + std::to_string(c.mu()) + ">";
      });

  py::class_<ForceClosureResult>(m, "ForceClosureResult")
      .def_readonly("force_closure", &ForceClosureResult::force_closure)
      .def_readonly("rank", &ForceClosureResult::rank)
      .def_readonly("decided", &ForceClosureResult::decided)
      .def_readonly("below_floor", &ForceClosureResult::below_floor)
      .def_readonly("cone_sides", &ForceClosureResult::cone_sides)
      .def_readonly("margin", &ForceClosureResult::margin)
      .def_readonly("internal_force", &ForceClosureResult::internal_force)
      .def_readonly("separating_wrench", &ForceClosureResult::separating_wrench)
      .def_readonly("lp_solves", &ForceClosureResult::lp_solves)
      .def("__bool__", [](const ForceClosureResult& r) { return r.force_closure; });

  py::class_<Grasp>(m, "Grasp", R"pbdoc(
    Contacts on one object and the grasp maps of seed 003 eq. 1. Object twists and
    wrenches are in palm axes about the object origin; lambda (dim m) stacks the
    contact-frame components of the wrenches the hand applies to the object, and
    equilibrium is G @ lambda + w_ext = 0.
  )pbdoc")
      .def(py::init<std::vector<Contact>, const Eigen::Matrix4d&>(), py::arg("contacts"),
           py::arg("object_pose") = Eigen::Matrix4d::Identity())
      .def_property_readonly("num_contacts", &Grasp::num_contacts)
      .def_property_readonly("num_forces", &Grasp::num_forces)
      .def_property_readonly("contacts", &Grasp::contacts)
      .def_property_readonly("object_pose", &Grasp::object_pose)
      .def("offset", &Grasp::offset, py::arg("i"), "Index of contact i's first component in lambda.")
      .def("update_contact",
           [](Grasp& g, int i, const Eigen::Vector3d& p, const Eigen::Vector3d& n) { return g.update_contact(i, p, n); },
           py::arg("i"), py::arg("point"), py::arg("normal"),
           "Move contact i; False (and no change) on bad numbers or index.")
      .def("set_object_pose", &Grasp::set_object_pose, py::arg("object_pose"))
      .def("grasp_matrix", [](const Grasp& g) { return Eigen::MatrixXd(g.grasp_matrix()); }, "G (6 x m).")
      .def("complete_grasp_matrix", &Grasp::complete_grasp_matrix, "G~ (6 x 6 nc).")
      .def("selection_matrix", &Grasp::selection_matrix, "H (m x 6 nc).")
      .def(
          "hand_jacobian",
          [](const Grasp& g, PyHandModel& h, const Eigen::VectorXd& q, const std::vector<std::string>& fingers) {
            if (static_cast<int>(fingers.size()) != g.num_contacts()) {
              throw std::invalid_argument("hand_jacobian: " + std::to_string(fingers.size()) + " fingers for " +
                                          std::to_string(g.num_contacts()) + " contacts");
            }
            return g.hand_jacobian(*h.model, *h.data, h.joints(q, "q"), fingers);
          },
          py::arg("hand"), py::arg("q"), py::arg("fingers"),
          "J = H J~ (m x 16) at joint positions q for contacts on the named fingers.")
      .def(
          "complete_hand_jacobian",
          [](const Grasp& g, PyHandModel& h, const Eigen::VectorXd& q, const std::vector<std::string>& fingers) {
            std::vector<int> idx;
            for (const std::string& f : fingers) idx.push_back(h.model->finger_index(f));
            fingertip_jacobians(*h.model, *h.data, h.joints(q, "q"));
            return g.complete_hand_jacobian(h.data->tip_pose, h.data->tip_jacobian, idx);
          },
          py::arg("hand"), py::arg("q"), py::arg("fingers"), "J~ (6 nc x 16).")
      .def("rank", [](const Grasp& g) { return rank(g.grasp_matrix()); }, "rank G.")
      .def("internal_force_basis", [](const Grasp& g) { return internal_force_basis(g.grasp_matrix()); },
           "Orthonormal basis of N(G) (m x (m - rank G)), seed 003 eq. 4.")
      .def("is_non_indeterminate", [](const Grasp& g) { return is_non_indeterminate(g.grasp_matrix()); })
      .def("is_graspable", [](const Grasp& g) { return is_graspable(g.grasp_matrix()); })
      .def("is_force_closure", [](const Grasp& g) { return is_force_closure(g); },
           "Frictional force closure, decided exactly (rational LPs, certificates checked on the round "
           "cones). Raises ValueError in the 4.7e-6 band the 1024-sided pyramids cannot decide.")
      .def("force_closure", [](const Grasp& g) { return force_closure(g); },
           "Force closure with its certificate: internal_force (yes) or separating_wrench (no).")
      .def(
          "ferrari_canny",
          [](const Grasp& g, int sides, Kind kind, std::optional<double> rho) {
            return ferrari_canny(g, fc_options(sides, kind, rho));
          },
          py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed), py::arg("torque_length") = py::none(),
          "Ferrari-Canny epsilon, L1 (moments divided by torque_length, default the largest contact distance).")
      .def(
          "primitive_wrenches",
          [](const Grasp& g, int sides, Kind kind, std::optional<double> rho) {
            return primitive_wrenches(g, fc_options(sides, kind, rho));
          },
          py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed), py::arg("torque_length") = py::none(),
          "The wrenches [f; m / rho] (6 x K) whose convex hull Ferrari-Canny measures.")
      .def("torque_length",
           [](const Grasp& g, std::optional<double> rho) { return torque_length(g, fc_options(8, PyramidKind::kInscribed, rho)); },
           py::arg("torque_length") = py::none())
      .def("min_singular_value", [](const Grasp& g) { return min_singular_value(g.grasp_matrix()); })
      .def("__repr__", [](const Grasp& g) {
        return "<dexhand.Grasp " + std::to_string(g.num_contacts()) + " contacts, m=" + std::to_string(g.num_forces()) + ">";
      });

  m.def("rank", [](const Eigen::MatrixXd& M, double tol) { return rank(M, tol); }, py::arg("M"),
        py::arg("tol") = kRankTolerance, "Numerical rank (singular values > tol * max(1, sigma_max)).");
  m.def("null_space", [](const Eigen::MatrixXd& M, double tol) { return null_space(M, tol); }, py::arg("M"),
        py::arg("tol") = kRankTolerance, "Orthonormal basis of N(M).");
  m.def("wrench_hull_epsilon", &wrench_hull_epsilon, py::arg("W"),
        "Distance from the origin to the boundary of the convex hull of the columns of W (6 x K); 0 if "
        "the hull is flat (affine rank < 6) or does not contain the origin strictly. No closure gate.");
  m.def("is_non_defective", [](const Eigen::MatrixXd& J, double tol) { return is_non_defective(J, tol); },
        py::arg("J"), py::arg("tol") = kRankTolerance, "Seed 003: N(J^T) = 0.");
  m.def("cone_margin", [](const Contact& c, const Eigen::VectorXd& l) {
        if (l.size() != c.size()) throw std::invalid_argument("lambda_i must have contact.size entries");
        return cone_margin(c, l);
      }, py::arg("contact"), py::arg("lambda_i"), "Distance (N) to the exact friction cone wall; < 0 outside.");
  m.def("zero_width_deviation", [](const Contact& c, const Eigen::VectorXd& l) {
        if (l.size() != c.size()) throw std::invalid_argument("lambda_i must have contact.size entries");
        return zero_width_deviation(c, l);
      }, py::arg("contact"), py::arg("lambda_i"),
      "Largest |component| that a zero-width bound (mu = 0, mu_torsion = 0) pins to 0.");
  m.def("pyramid_rows", [](const Contact& c, int sides, Kind kind) {
        if (sides < 3) throw std::invalid_argument("cone_sides must be >= 3");
        Eigen::MatrixXd A(num_pyramid_rows(c.model(), sides), c.size());
        pyramid_rows(c, sides, kind, A);
        return A;
      }, py::arg("contact"), py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed),
      "Unit-norm rows A with A @ lambda_i <= 0 the linearised cone (+ torsion rows).");
  m.def("pyramid_generators", [](const Contact& c, int sides, Kind kind) {
        if (sides < 3) throw std::invalid_argument("cone_sides must be >= 3");
        return pyramid_generators(c, sides, kind);
      }, py::arg("contact"), py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed),
      "Pyramid edges with f_n = 1 (size x L, 2L for soft fingers).");

  py::class_<ForceDistributionResult>(m, "ForceDistributionResult", R"pbdoc(
    forces (contact-frame lambda, NaN unless feasible), feasible, status, osqp_status,
    margin (N, to the exact cone walls), balance_residual, iterations (ADMM),
    solve_time_us, polished, active_constraints.
  )pbdoc")
      .def_readonly("forces", &ForceDistributionResult::forces)
      .def_readonly("feasible", &ForceDistributionResult::feasible)
      .def_property_readonly("status", [](const ForceDistributionResult& r) { return r.status; })
      .def_readonly("osqp_status", &ForceDistributionResult::osqp_status)
      .def_readonly("margin", &ForceDistributionResult::margin)
      .def_readonly("balance_residual", &ForceDistributionResult::balance_residual)
      .def_readonly("iterations", &ForceDistributionResult::iterations)
      .def_readonly("solve_time_us", &ForceDistributionResult::solve_time_us)
      .def_readonly("polished", &ForceDistributionResult::polished)
      .def_readonly("active_constraints", &ForceDistributionResult::active_constraints)
      .def_readonly("polish_solves", &ForceDistributionResult::polish_solves)
      .def("__bool__", [](const ForceDistributionResult& r) { return r.feasible; })
      .def("__repr__", [](const ForceDistributionResult& r) {
        return "<dexhand.ForceDistributionResult " + std::string(to_string(r.status)) +
               " iterations=" + std::to_string(r.iterations) + ">";
      });

  const double inf = std::numeric_limits<double>::infinity();
  py::class_<PyForceDistribution>(m, "ForceDistribution", R"pbdoc(
    The force-distribution QP with a persistent OSQP workspace, set up for the contacts
    (count and models) of `grasp`; solve() may then be called with the grasp moved.
  )pbdoc")
      .def(py::init([](const Grasp& g, int cone_sides, Kind kind, double eps_abs, double eps_rel,
                       double rho, int max_iter, double time_limit_us, std::optional<std::vector<double>> weights,
                       bool reuse_active_set, int polish_interval, double cone_margin, int adaptive_rho_interval,
                       int max_polish_solves) {
             PyForceDistribution p;
             p.fd = std::make_unique<ForceDistribution>(
                 g, make_settings(cone_sides, kind, eps_abs, eps_rel, rho, max_iter, time_limit_us, weights,
                                  reuse_active_set, polish_interval, cone_margin, adaptive_rho_interval,
                                  max_polish_solves));
             return p;
           }),
           py::arg("grasp"), py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed), py::arg("eps_abs") = 1e-6,
           py::arg("eps_rel") = 1e-6, py::arg("rho") = 2.0, py::arg("max_iter") = 400,
           py::arg("time_limit_us") = 500.0, py::arg("weights") = py::none(), py::arg("reuse_active_set") = true,
           py::arg("polish_interval") = 5, py::arg("cone_margin") = 0.0, py::arg("adaptive_rho_interval") = 0,
           py::arg("max_polish_solves") = 400)
      .def(
          "solve",
          [](PyForceDistribution& p, const Grasp& g, const Eigen::VectorXd& w, double f_min, double f_max,
             std::optional<Eigen::VectorXd> desired) { return run(*p.fd, g, w, f_min, f_max, desired); },
          py::arg("grasp"), py::arg("external_wrench"), py::arg("f_min") = 0.1, py::arg("f_max") = inf,
          py::arg("desired_internal") = py::none())
      .def("reset_warm_start", [](PyForceDistribution& p) { p.fd->reset_warm_start(); })
      .def_property_readonly("num_variables", [](const PyForceDistribution& p) { return p.fd->num_variables(); })
      .def_property_readonly("num_constraints", [](const PyForceDistribution& p) { return p.fd->num_constraints(); })
      .def_property_readonly("grasp_rank", [](const PyForceDistribution& p) { return p.fd->grasp_rank(); });

  m.def(
      "distribute_forces",
      [](const Grasp& g, const Eigen::VectorXd& w, double f_min, double f_max, std::optional<Eigen::VectorXd> desired,
         int cone_sides, Kind kind, std::optional<std::vector<double>> weights, double eps_abs,
         double eps_rel, int max_iter, double time_limit_us, int adaptive_rho_interval) {
        ForceDistribution fd(g, make_settings(cone_sides, kind, eps_abs, eps_rel, 2.0, max_iter, time_limit_us,
                                              weights, true, 5, 0.0, adaptive_rho_interval, 400));
        return run(fd, g, w, f_min, f_max, desired);
      },
      py::arg("grasp"), py::arg("external_wrench"), py::arg("f_min") = 0.1, py::arg("f_max") = inf,
      py::arg("desired_internal") = py::none(), py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed),
      py::arg("weights") = py::none(), py::arg("eps_abs") = 1e-6, py::arg("eps_rel") = 1e-6,
      py::arg("max_iter") = 4000, py::arg("time_limit_us") = 0.0, py::arg("adaptive_rho_interval") = 5,
      R"pbdoc(
    Contact forces lambda with G @ lambda + external_wrench = 0, inside the linearised
    cones, f_min <= f_n <= f_max, closest to desired_internal (default 0: the gentlest
    grip). One-shot: sets up a ForceDistribution (use that class in a loop).
  )pbdoc");

  py::class_<DistributionFeasibility>(m, "DistributionFeasibility", R"pbdoc(
    The distribution's problem decided exactly (grasp/distribution_feasibility.hpp):
    feasible with forces, or infeasible with a Farkas vector (dual_balance u, dual_rows
    v >= 0: G^T u + A^T v = 0, -w . u + b . v = -1), both checked in exact rationals.
  )pbdoc")
      .def_readonly("feasible", &DistributionFeasibility::feasible)
      .def_readonly("cone_sides", &DistributionFeasibility::cone_sides)
      .def_property_readonly("kind", [](const DistributionFeasibility& r) { return r.kind; })
      .def_readonly("forces", &DistributionFeasibility::forces)
      .def_readonly("dual_balance", &DistributionFeasibility::dual_balance)
      .def_readonly("dual_rows", &DistributionFeasibility::dual_rows)
      .def_readonly("rank", &DistributionFeasibility::rank)
      .def_readonly("unbalanceable", &DistributionFeasibility::unbalanceable)
      .def_readonly("pivots", &DistributionFeasibility::pivots)
      .def("__bool__", [](const DistributionFeasibility& r) { return r.feasible; });

  m.def(
      "distribution_feasibility",
      [](const Grasp& g, const Eigen::VectorXd& w, double f_min, double f_max, int cone_sides, Kind kind) {
        if (w.size() != 6) throw std::invalid_argument("external_wrench must have 6 entries, got " + std::to_string(w.size()));
        return distribution_feasibility(g, Wrench(w), f_min, f_max, cone_sides, kind);
      },
      py::arg("grasp"), py::arg("external_wrench"), py::arg("f_min") = 0.1, py::arg("f_max") = inf,
      py::arg("cone_sides") = 8, py::arg("kind") = Kind(PyramidKind::kInscribed),
      "Offline, exact (rational LP): can forces in the pyramids with f_min <= f_n <= f_max balance "
      "external_wrench? With the certificate (forces or a Farkas vector). Rows of dual_rows: per "
      "contact its pyramid_rows, then -f_n <= -f_min, then f_n <= f_max if finite.");
}

}  // namespace dexhand::python
