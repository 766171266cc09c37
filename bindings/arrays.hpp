#pragma once
// Zero-copy views of numpy arrays for the core. The Python layer converts
// inputs (np.ascontiguousarray, dtype) before calling; these checks refuse
// anything else instead of converting silently.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <string>

#include "atstar/types.hpp"

namespace atstar_bind {

namespace py = pybind11;

using FreeMap = Eigen::Map<const atstar::GridU8, 0, Eigen::OuterStride<>>;
using CostMap = Eigen::Map<const atstar::GridF64, 0, Eigen::OuterStride<>>;

inline std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Rows may be padded (outer stride >= cols) but each row must be contiguous.
inline void check_layout(const py::array& a, const char* name, py::ssize_t itemsize) {
  if (a.ndim() != 2) {
    throw py::value_error(std::string(name) + ": expected a 2-D array, got shape " + shape_of(a));
  }
  const bool rows_ok = a.shape(0) <= 1 || a.strides(0) >= a.shape(1) * itemsize;
  if ((a.shape(1) > 1 && a.strides(1) != itemsize) || !rows_ok || a.strides(0) % itemsize != 0) {
    throw py::type_error(std::string(name) + ": rows must be contiguous and in order (pass np.ascontiguousarray(" +
                         name + "))");
  }
}

inline FreeMap free_view(const py::array& a, const char* name = "free") {
  const py::dtype dt = a.dtype();
  if (!((dt.kind() == 'b' || dt.kind() == 'u') && dt.itemsize() == 1)) {
    throw py::type_error(std::string(name) + ": expected a bool or uint8 array, got dtype " +
                         py::str(static_cast<py::object>(dt)).cast<std::string>());
  }
  check_layout(a, name, 1);
  const py::ssize_t outer = a.shape(0) <= 1 ? a.shape(1) : a.strides(0);
  return FreeMap(static_cast<const std::uint8_t*>(a.data()), a.shape(0), a.shape(1), Eigen::OuterStride<>(outer));
}

inline CostMap cost_view(const py::array& a, const char* name = "cost") {
  const py::dtype dt = a.dtype();
  if (!(dt.kind() == 'f' && dt.itemsize() == 8)) {
    throw py::type_error(std::string(name) + ": expected a float64 array, got dtype " +
                         py::str(static_cast<py::object>(dt)).cast<std::string>());
  }
  check_layout(a, name, 8);
  const py::ssize_t outer = a.shape(0) <= 1 ? a.shape(1) : a.strides(0) / 8;
  return CostMap(static_cast<const double*>(a.data()), a.shape(0), a.shape(1), Eigen::OuterStride<>(outer));
}

// Cells are written as a C-contiguous (n, 2) int32 array of (row, col).
inline py::array_t<std::int32_t> cells_array(const atstar::Cell* cells, std::size_t n) {
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(2)});
  if (n) std::memcpy(out.mutable_data(), cells, n * sizeof(atstar::Cell));
  return out;
}

}  // namespace atstar_bind
