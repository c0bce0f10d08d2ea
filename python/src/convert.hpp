// Conversions between NumPy arrays and the core's types, shared by adaseg._core and adaseg._io.
// Every function here is called with the GIL held.
#pragma once

#include "adaseg/point_cloud.hpp"
#include "adaseg/segment.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace adaseg_python {

namespace py = pybind11;

inline std::string shape_text(const py::array& array) {
  std::string out = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d)
    out += (d ? ", " : "") + std::to_string(array.shape(d));
  return out + (array.ndim() == 1 ? ",)" : ")");
}

inline std::string dtype_text(const py::array& array) {
  return py::str(array.dtype()).cast<std::string>();
}

// An (N, 3) array as the core's PointsView. A native float64 array whose rows are each
// contiguous (C order, or rows picked with a step, or the first three columns of a wider
// array) is mapped without a copy; float32 is copied once into doubles, any other real
// dtype (integers, float16, big-endian, ...) is converted once by NumPy. The object keeps
// the array alive; the mapped memory must not change while the core reads it.
class PointsArg {
 public:
  PointsArg(py::handle object, const char* what = "points") {
    if (!py::isinstance<py::array>(object))
      throw py::type_error(std::string(what) + " must be a NumPy array of shape (N, 3); got " +
                           Py_TYPE(object.ptr())->tp_name);
    array_ = py::reinterpret_borrow<py::array>(object);
    const char kind = array_.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw py::type_error(std::string(what) + " must be a float32 or float64 array (integers are "
                           "converted); got dtype " + dtype_text(array_));
    if (array_.ndim() != 2 || array_.shape(1) != 3)
      throw py::value_error(std::string(what) + " must have shape (N, 3); got shape " + shape_text(array_));
    float32_ = py::array_t<float>::check_(array_);
    if (!float32_ && !py::array_t<double>::check_(array_)) {
      // One conversion by NumPy into a new C-ordered float64 array, mapped below.
      array_ = py::module_::import("numpy").attr("ascontiguousarray")(array_, "float64");
      converted_ = true;
    }
    const auto rows = static_cast<Eigen::Index>(array_.shape(0));
    const py::ssize_t row_stride = array_.strides(0), column_stride = array_.strides(1);
    const auto* bytes = static_cast<const unsigned char*>(array_.data());
    if (!float32_ && column_stride == static_cast<py::ssize_t>(sizeof(double)) &&
        row_stride >= static_cast<py::ssize_t>(3 * sizeof(double)) &&
        row_stride % static_cast<py::ssize_t>(sizeof(double)) == 0 &&
        reinterpret_cast<std::uintptr_t>(bytes) % alignof(double) == 0) {
      using Map = Eigen::Map<const adaseg::Points, Eigen::Unaligned, Eigen::OuterStride<>>;
      view_.emplace(Map(reinterpret_cast<const double*>(bytes), rows, 3,
                        Eigen::OuterStride<>(row_stride / static_cast<py::ssize_t>(sizeof(double)))));
      mapped_ = view_->data() == reinterpret_cast<const double*>(bytes);
      return;
    }
    // Any other layout (Fortran order, columns with a step, negative or zero strides,
    // unaligned): one copy, element by element.
    copy_.resize(rows, 3);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < 3; ++j) {
        const unsigned char* at = bytes + i * row_stride + j * column_stride;
        if (float32_) {
          float value;
          std::memcpy(&value, at, sizeof value);
          copy_(i, j) = value;
        } else {
          double value;
          std::memcpy(&value, at, sizeof value);
          copy_(i, j) = value;
        }
      }
    view_.emplace(copy_);
  }
  PointsArg(const PointsArg&) = delete;
  PointsArg& operator=(const PointsArg&) = delete;

  const adaseg::PointsView& view() const { return *view_; }
  // True when the core reads the caller's memory itself.
  bool zero_copy() const { return mapped_ && !converted_; }
  bool float32() const { return float32_; }

 private:
  py::array array_;
  adaseg::Points copy_;
  std::optional<adaseg::PointsView> view_;
  bool float32_ = false, mapped_ = false, converted_ = false;
};

// A std::vector or an Eigen object moved into a NumPy array that owns it (no copy).
template <class Container>
py::capsule owner_of(std::unique_ptr<Container>& holder) {
  py::capsule owner(holder.get(), [](void* p) { delete static_cast<Container*>(p); });
  holder.release();
  return owner;
}

template <class T>
py::array_t<T> to_array(std::vector<T>&& values) {
  auto holder = std::make_unique<std::vector<T>>(std::move(values));
  const auto n = static_cast<py::ssize_t>(holder->size());
  T* data = holder->data();
  py::capsule owner = owner_of(holder);
  return py::array_t<T>({n}, {static_cast<py::ssize_t>(sizeof(T))}, data, owner);
}

inline py::array_t<double> to_array(Eigen::VectorXd&& values) {
  auto holder = std::make_unique<Eigen::VectorXd>(std::move(values));
  const auto n = static_cast<py::ssize_t>(holder->size());
  double* data = holder->data();
  py::capsule owner = owner_of(holder);
  return py::array_t<double>({n}, {static_cast<py::ssize_t>(sizeof(double))}, data, owner);
}

inline py::array_t<double> to_array(adaseg::Points&& rows) {
  auto holder = std::make_unique<adaseg::Points>(std::move(rows));
  const auto n = static_cast<py::ssize_t>(holder->rows());
  double* data = holder->data();
  py::capsule owner = owner_of(holder);
  constexpr auto d = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>({n, py::ssize_t{3}}, {3 * d, d}, data, owner);
}

}  // namespace adaseg_python
