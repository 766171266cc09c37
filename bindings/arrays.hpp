#pragma once
// Zero-copy views of numpy arrays for the core. The Python layer converts
// inputs (np.ascontiguousarray, dtype) before calling; these checks refuse
// anything else instead of converting silently.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// A (row, col) from Python ints, which are unbounded: refuse what does not fit before narrowing.
inline atstar::Cell to_cell(std::int64_t row, std::int64_t col, const char* name) {
  if (row < INT32_MIN || row > INT32_MAX || col < INT32_MIN || col > INT32_MAX) {
    throw py::index_error(std::string(name) + " (" + std::to_string(row) + ", " + std::to_string(col) +
                          ") is outside the grid");
  }
  return atstar::Cell{static_cast<std::int32_t>(row), static_cast<std::int32_t>(col)};
}

// A C-contiguous (k, 2) int32 array of (row, col) cells, viewed as Cells (no copy).
inline std::pair<const atstar::Cell*, std::size_t> cells_view(const py::array& a, const char* name) {
  const py::dtype dt = a.dtype();
  if (!(dt.kind() == 'i' && dt.itemsize() == 4) || a.ndim() != 2 || a.shape(1) != 2 ||
      !(a.flags() & py::array::c_style)) {
    throw py::type_error(std::string(name) + ": expected a C-contiguous (k, 2) int32 array of cells");
  }
  return {static_cast<const atstar::Cell*>(a.data()), static_cast<std::size_t>(a.shape(0))};
}

// As cells_view, with None giving no cells, and a list or tuple of (row, col)
// tuples of Python ints (the Python layer's fast path for a few cells) read
// into `buffer`.
inline std::pair<const atstar::Cell*, std::size_t> optional_cells_view(const py::object& cells, const char* name,
                                                                      std::vector<atstar::Cell>& buffer) {
  if (cells.is_none()) return {nullptr, 0};
  PyObject* seq = cells.ptr();
  if (PyList_Check(seq) || PyTuple_Check(seq)) {
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    PyObject** items = PySequence_Fast_ITEMS(seq);
    buffer.clear();
    for (Py_ssize_t i = 0; i < n; ++i) {
      PyObject* cell = items[i];
      if (!PyTuple_Check(cell) || PyTuple_GET_SIZE(cell) != 2 || !PyLong_Check(PyTuple_GET_ITEM(cell, 0)) ||
          !PyLong_Check(PyTuple_GET_ITEM(cell, 1))) {
        throw py::type_error(std::string(name) + ": expected (row, col) tuples of ints");
      }
      int overflow = 0;
      const long long row = PyLong_AsLongLongAndOverflow(PyTuple_GET_ITEM(cell, 0), &overflow);
      const long long col = overflow ? 0 : PyLong_AsLongLongAndOverflow(PyTuple_GET_ITEM(cell, 1), &overflow);
      if (overflow) throw py::index_error(std::string(name) + ": a cell index does not fit in 64 bits");
      buffer.push_back(to_cell(row, col, name));
    }
    return {buffer.data(), buffer.size()};
  }
  return cells_view(cells.cast<py::array>(), name);
}

// A C-contiguous float64 array of `width` columns ((k, width); width 0: 1-D (k,)),
// viewed without a copy; the number of rows goes to `count`.
inline const double* f64_rows(const py::array& a, py::ssize_t width, const char* name, std::size_t& count) {
  const py::dtype dt = a.dtype();
  const bool shape_ok = width == 0 ? a.ndim() == 1 : (a.ndim() == 2 && a.shape(1) == width);
  if (!(dt.kind() == 'f' && dt.itemsize() == 8) || !shape_ok || !(a.flags() & py::array::c_style)) {
    const std::string want = width == 0 ? "(k,)" : "(k, " + std::to_string(width) + ")";
    throw py::type_error(std::string(name) + ": expected a C-contiguous " + want + " float64 array, got dtype " +
                         py::str(static_cast<py::object>(dt)).cast<std::string>() + " shape " + shape_of(a));
  }
  count = static_cast<std::size_t>(a.shape(0));
  return static_cast<const double*>(a.data());
}

// A new C-contiguous (rows, cols) bool array, and a view of it as a 0 / 1 grid to fill from C++.
using OutMap = Eigen::Map<atstar::GridU8, 0, Eigen::OuterStride<>>;

inline py::array_t<bool> bool_grid(py::ssize_t rows, py::ssize_t cols) { return py::array_t<bool>({rows, cols}); }

inline OutMap out_view(py::array_t<bool>& a) {
  return OutMap(reinterpret_cast<std::uint8_t*>(a.mutable_data()), a.shape(0), a.shape(1),
                Eigen::OuterStride<>(a.shape(1)));
}

// Packed (x, y) pairs as a C-contiguous (k, 2) float64 array.
inline py::array_t<double> pairs_array(const std::vector<double>& xy) {
  py::array_t<double> out({static_cast<py::ssize_t>(xy.size() / 2), static_cast<py::ssize_t>(2)});
  if (!xy.empty()) std::memcpy(out.mutable_data(), xy.data(), xy.size() * sizeof(double));
  return out;
}

template <class T>
py::array_t<T> vector_array(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(T));
  return out;
}

// Flags (0 / 1 bytes) as a bool array.
inline py::array_t<bool> flags_array(const std::vector<std::uint8_t>& v) {
  py::array_t<bool> out(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), v.size());
  return out;
}

// Raises if an object is entered from two threads at once instead of racing.
class BusyGuard {
 public:
  BusyGuard(std::atomic<bool>& flag, const char* what) : flag_(flag) {
    if (flag_.exchange(true)) {
      throw std::runtime_error(std::string(what) + " is in use by another thread; create one object per thread");
    }
  }
  ~BusyGuard() { flag_.store(false); }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  std::atomic<bool>& flag_;
};

// Cells are written as a C-contiguous (n, 2) int32 array of (row, col).
inline py::array_t<std::int32_t> cells_array(const atstar::Cell* cells, std::size_t n) {
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(2)});
  if (n) std::memcpy(out.mutable_data(), cells, n * sizeof(atstar::Cell));
  return out;
}

}  // namespace atstar_bind
