// Bindings of atstar/window.hpp: points are checked with the GIL held, the
// rasterisation runs with it released.

#include <cstdint>
#include <string>

#include "arrays.hpp"
#include "atstar/window.hpp"

namespace atstar_bind {

void init_window(py::module_& m) {
  m.def(
      "rasterize_window",
      [](const py::array& points, int cells, double cell, double inflation, double robot_radius) {
        const py::dtype dt = points.dtype();
        if (!(dt.kind() == 'f' && dt.itemsize() == 8) || points.ndim() != 2 || points.shape(1) != 2 ||
            !(points.flags() & py::array::c_style)) {
          throw py::type_error("points: expected a C-contiguous (k, 2) float64 array of (x, y) metres");
        }
        atstar::WindowOptions o;
        o.cells = cells;
        o.cell = cell;
        o.inflation = inflation;
        o.robot_radius = robot_radius;
        atstar::check_window_options(o);
        py::array_t<bool> out = bool_grid(cells, cells);
        OutMap dst = out_view(out);
        double nearest;
        {
          py::gil_scoped_release release;
          nearest = atstar::rasterize_window(static_cast<const double*>(points.data()),
                                             static_cast<std::size_t>(points.shape(0)), o, dst);
        }
        return py::make_tuple(out, nearest);
      },
      py::arg("points"), py::arg("cells"), py::arg("cell"), py::arg("inflation"), py::arg("robot_radius"));
}

}  // namespace atstar_bind
