// atstar._core: the compiled core. Private: the public API is the Python
// package atstar, which converts and checks arguments before calling here.

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace atstar_bind {
void init_astar(py::module_& m);
void init_heading_astar(py::module_& m);
void init_thinning(py::module_& m);
void init_planning(py::module_& m);
void init_inflate(py::module_& m);
void init_window(py::module_& m);
void init_components(py::module_& m);
void init_raycast(py::module_& m);
void init_tracking(py::module_& m);
void init_perception(py::module_& m);
void init_safety(py::module_& m);
void init_footprint(py::module_& m);
}  // namespace atstar_bind

PYBIND11_MODULE(_core, m) {
  m.doc() = "atstar compiled core (private; use the atstar package)";
#ifdef ATSTAR_VERSION_INFO
  m.attr("__version__") = ATSTAR_VERSION_INFO;
#endif
  atstar_bind::init_astar(m);
  atstar_bind::init_heading_astar(m);
  atstar_bind::init_thinning(m);
  atstar_bind::init_planning(m);
  atstar_bind::init_inflate(m);
  atstar_bind::init_window(m);
  atstar_bind::init_components(m);
  atstar_bind::init_raycast(m);
  atstar_bind::init_tracking(m);
  atstar_bind::init_footprint(m);
  atstar_bind::init_perception(m);
  atstar_bind::init_safety(m);
}
