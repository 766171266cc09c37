// Bindings of atstar/inflate.hpp: the GIL is released around the transform.

#include <cmath>

#include "arrays.hpp"
#include "atstar/inflate.hpp"

namespace atstar_bind {

void init_inflate(py::module_& m) {
  m.def(
      "inflate",
      [](const py::array& free, double radius) {
        const FreeMap grid = free_view(free);
        atstar::check_grid_shape(grid.rows(), grid.cols(), "free");
        py::array_t<bool> out({static_cast<py::ssize_t>(grid.rows()), static_cast<py::ssize_t>(grid.cols())});
        Eigen::Map<atstar::GridU8, 0, Eigen::OuterStride<>> dst(reinterpret_cast<std::uint8_t*>(out.mutable_data()),
                                                                grid.rows(), grid.cols(),
                                                                Eigen::OuterStride<>(grid.cols()));
        {
          py::gil_scoped_release release;
          atstar::inflate(grid, radius, dst);
        }
        return out;
      },
      py::arg("free"), py::arg("radius"));
  m.def(
      "obstacle_distance",
      [](const py::array& free) {
        const FreeMap grid = free_view(free);
        atstar::check_grid_shape(grid.rows(), grid.cols(), "free");
        py::array_t<double> out({static_cast<py::ssize_t>(grid.rows()), static_cast<py::ssize_t>(grid.cols())});
        Eigen::Map<atstar::GridF64, 0, Eigen::OuterStride<>> dst(out.mutable_data(), grid.rows(), grid.cols(),
                                                                 Eigen::OuterStride<>(grid.cols()));
        {
          py::gil_scoped_release release;
          atstar::obstacle_distance_squared(grid, dst);
          dst = dst.array().sqrt().matrix();
        }
        return out;
      },
      py::arg("free"));
}

}  // namespace atstar_bind
