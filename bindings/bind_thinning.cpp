// Bindings of atstar/thinning.hpp. Inputs are checked and mapped (no copy)
// with the GIL held; thinning runs with the GIL released into an output
// array allocated here.

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "atstar/thinning.hpp"

namespace atstar_bind {

namespace {

class PyThinning {
 public:
  py::array_t<bool> thin(const py::array& free, const py::object& keep, bool fixed_border, int method) {
    BusyGuard guard(busy_, "this Thinning object");
    return run(workspace_, free, keep, fixed_border, method);
  }
  static py::array_t<bool> run(atstar::Thinning& workspace, const py::array& free, const py::object& keep,
                               bool fixed_border, int method) {
    thread_local std::vector<atstar::Cell> buffer;  // kept cells given as Python tuples
    const FreeMap grid = free_view(free);
    const auto cells = optional_cells_view(keep, "keep", buffer);
    atstar::check_grid_shape(grid.rows(), grid.cols(), "free");
    py::array_t<bool> out = bool_grid(grid.rows(), grid.cols());
    OutMap dst = out_view(out);
    atstar::ThinningOptions options;
    options.fixed_border = fixed_border;
    if (method < 0 || method > 3) throw py::value_error("method: expected 0..3, got " + std::to_string(method));
    options.method = static_cast<atstar::ThinningMethod>(method);
    {
      py::gil_scoped_release release;
      workspace.thin(grid, dst, cells.first, cells.second, options);
    }
    return out;
  }
  const atstar::Thinning& workspace() const { return workspace_; }

 private:
  atstar::Thinning workspace_;
  std::atomic<bool> busy_{false};
};

}  // namespace

void init_thinning(py::module_& m) {
  m.def(
      "thin",
      [](const py::array& free, const py::object& keep, bool fixed_border, int method) {
        thread_local atstar::Thinning workspace;  // one per thread: no allocation on reuse
        return PyThinning::run(workspace, free, keep, fixed_border, method);
      },
      py::arg("free"), py::arg("keep"), py::arg("fixed_border"), py::arg("method"),
      "Zhang-Suen thinning (improved variant with kept cells); returns a bool skeleton.");

  py::class_<PyThinning>(m, "Thinning")
      .def(py::init<>())
      .def("thin", &PyThinning::thin, py::arg("free"), py::arg("keep"), py::arg("fixed_border"),
           py::arg("method"))
      .def_property_readonly("sub_iterations",
                             [](const PyThinning& t) { return t.workspace().last_sub_iterations(); })
      .def_property_readonly("evaluations", [](const PyThinning& t) { return t.workspace().last_evaluations(); })
      .def_property_readonly("hand_over", [](const PyThinning& t) { return t.workspace().last_hand_over(); });

  m.def(
      "modify_for_keep",
      [](const py::array& free, const py::object& keep) {
        std::vector<atstar::Cell> buffer;
        const FreeMap grid = free_view(free);
        const auto cells = optional_cells_view(keep, "keep", buffer);
        atstar::check_grid_shape(grid.rows(), grid.cols(), "free");
        py::array_t<bool> modified = bool_grid(grid.rows(), grid.cols());
        py::array_t<bool> protect = bool_grid(grid.rows(), grid.cols());
        OutMap mod = out_view(modified), prot = out_view(protect);
        for (Eigen::Index r = 0; r < grid.rows(); ++r)
          for (Eigen::Index c = 0; c < grid.cols(); ++c) mod(r, c) = grid(r, c) != 0 ? 1 : 0;
        atstar::modify_for_keep(mod, prot, cells.first, cells.second);
        return py::make_tuple(modified, protect);
      },
      py::arg("free"), py::arg("keep"), "The improved thinning's modification (eqs. 15-18): (walkable, protected).");

  m.def(
      "keep_kind",
      [](std::int64_t row, std::int64_t col, std::int64_t rows, std::int64_t cols) {
        switch (atstar::keep_kind(atstar::Cell{static_cast<std::int32_t>(row), static_cast<std::int32_t>(col)}, rows,
                                  cols)) {
          case atstar::KeepKind::kCorner:
            return std::string("corner");
          case atstar::KeepKind::kEdge:
            return std::string("edge");
          default:
            return std::string("inner");
        }
      },
      py::arg("row"), py::arg("col"), py::arg("rows"), py::arg("cols"));

  m.def(
      "zhang_suen_table",
      [](int sub) {
        const std::uint8_t* t = atstar::zhang_suen_table(sub);
        py::array_t<std::uint8_t> out(256);
        std::memcpy(out.mutable_data(), t, 256);
        return out;
      },
      py::arg("sub"), "The 256-entry deletion table of sub-iteration 0 or 1.");
}

}  // namespace atstar_bind
