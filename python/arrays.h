// NumPy views over objscan's buffers: no copy, the owner (a Python object
// holding the C++ data) kept alive as the array's base.
#pragma once

#include <cstddef>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace objscan::python {

namespace py = pybind11;

// rows x cols of T at `data`, row stride in bytes; owned by `base`.
template <typename T>
py::array view_2d(const T* data, std::size_t rows, std::size_t cols, std::size_t row_stride_bytes, py::handle base) {
  return py::array(py::dtype::of<T>(), {rows, cols}, {row_stride_bytes, sizeof(T)}, data, base);
}

// rows x cols x channels of T, pixels packed; owned by `base`.
template <typename T>
py::array view_3d(const T* data, std::size_t rows, std::size_t cols, std::size_t channels, std::size_t row_stride_bytes,
                  py::handle base) {
  return py::array(py::dtype::of<T>(), {rows, cols, channels}, {row_stride_bytes, channels * sizeof(T), sizeof(T)},
                   data, base);
}

// A vector of fixed-size items (Eigen::Vector3f, Rgb8, ...) as an n x k array of Scalar.
template <typename Scalar, std::size_t K, typename Item>
py::array view_items(const std::vector<Item>& items, py::handle base) {
  static_assert(sizeof(Item) == K * sizeof(Scalar), "items must be packed");
  return view_2d(reinterpret_cast<const Scalar*>(items.data()), items.size(), K, sizeof(Item), base);
}

}  // namespace objscan::python
