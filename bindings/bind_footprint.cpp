// Bindings of atstar/footprint.hpp: the footprint is checked once when it is
// made (it is immutable afterwards, so many threads may share it); distances
// of many points are computed with the GIL released.

#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "atstar/footprint.hpp"

namespace atstar_bind {

void init_footprint(py::module_& m) {
  py::class_<atstar::Footprint>(m, "FootprintCore")
      .def(py::init([](double radius, const py::object& vertices) {
             atstar::FootprintView v;
             v.radius = radius;
             if (!vertices.is_none()) {
               const py::array a = vertices.cast<py::array>();
               v.vertices = f64_rows(a, 2, "vertices", v.vertex_count);
               if (v.vertex_count == 0) {
                 throw py::value_error("footprint polygon: expected at least 3 vertices (x, y), got 0");
               }
             }
             return new atstar::Footprint(v);  // copies the vertices: the array may go
           }),
           py::arg("radius"), py::arg("vertices"))
      .def(
          "distance",
          [](const atstar::Footprint& self, const py::array& points) {
            std::size_t n = 0;
            const double* xy = f64_rows(points, 2, "points", n);
            py::array_t<double> out(static_cast<py::ssize_t>(n));
            double* d = out.mutable_data();
            {
              py::gil_scoped_release release;  // the footprint is immutable; `points` and `out` are held
              for (std::size_t i = 0; i < n; ++i) d[i] = self.distance(xy[2 * i], xy[2 * i + 1]);
            }
            return out;
          },
          py::arg("points"))
      .def_property_readonly("reach", &atstar::Footprint::reach)
      .def_property_readonly("is_polygon", &atstar::Footprint::is_polygon)
      .def_property_readonly("radius", &atstar::Footprint::radius)
      .def_property_readonly("edges", [](const atstar::Footprint& self) {
        const std::vector<double>& e = self.edges();
        py::array_t<double> out({static_cast<py::ssize_t>(e.size() / 4), static_cast<py::ssize_t>(4)});
        if (!e.empty()) std::memcpy(out.mutable_data(), e.data(), e.size() * sizeof(double));
        return out;
      });
}

}  // namespace atstar_bind
