// dexhand._core: the C++ library for Python. Each bind_<folder>.cpp exposes one
// folder of cpp/include/dexhand; the public package `dexhand` re-exports them.
#include <pybind11/pybind11.h>

namespace dexhand::python {
void bind_model(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_spatial(pybind11::module_& m);
void bind_grasp(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
void bind_envelop(pybind11::module_& m);
void bind_multi_object(pybind11::module_& m);
void bind_slip(pybind11::module_& m);
}

PYBIND11_MODULE(_core, m) {
  m.doc() = "dexhand: real-time grasp control for tendon-driven hands (C++ core)";
  m.attr("__version__") = DEXHAND_VERSION;
  dexhand::python::bind_model(m);
  dexhand::python::bind_control(m);
  dexhand::python::bind_spatial(m);
  dexhand::python::bind_grasp(m);
  dexhand::python::bind_sim(m);
  dexhand::python::bind_envelop(m);
  dexhand::python::bind_multi_object(m);
  dexhand::python::bind_slip(m);
}
