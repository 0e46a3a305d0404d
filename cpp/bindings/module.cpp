// memnav._core: thin pybind11 layer over the C++ core. Logic lives in cpp/src; the Python
// package (python/memnav) adds input checking, configuration and docs for users.

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace memnav::bindings {
void bind_settings_schema(py::module_& m);
void bind_mapping(py::module_& m);
void bind_scene(py::module_& m);
void bind_field(py::module_& m);
void bind_control(py::module_& m);
void bind_sim(py::module_& m);
void bind_planning(py::module_& m);
void bind_perception(py::module_& m);
void bind_baselines(py::module_& m);
void bind_estimation(py::module_& m);
}  // namespace memnav::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "memnav C++ core (mapping, scene extraction, distance fields, control, route planning, people perception, state estimation, simulation)";
  memnav::bindings::bind_settings_schema(m);
  memnav::bindings::bind_mapping(m);
  memnav::bindings::bind_scene(m);
  memnav::bindings::bind_field(m);
  memnav::bindings::bind_control(m);
  memnav::bindings::bind_sim(m);
  memnav::bindings::bind_planning(m);
  memnav::bindings::bind_perception(m);
  memnav::bindings::bind_baselines(m);
  memnav::bindings::bind_estimation(m);
}
