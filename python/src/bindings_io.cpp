// adaseg._io: reading and writing point clouds (and the decision graph) through the core's
// readers and writers, core/src/io. Thin, like adaseg._core: the user-facing functions are
// adaseg.read and adaseg.write.
//
// What it expects of the core (core/include/adaseg/io/*.hpp): read_point_cloud fills
// positions, position_type (Float32 or Float64) and every extra property with its type;
// write_ply writes positions with position_type and each property with its own type,
// atomically; bad input is an adaseg::InputError, other failures a std::runtime_error.
#include "convert.hpp"

#include "adaseg/io/decision_graph.hpp"
#include "adaseg/io/read_point_cloud.hpp"

#include <pybind11/stl.h>

#include <exception>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace adaseg_python;

namespace {

PyObject* input_error_type = nullptr;  // adaseg.InputError from adaseg._core

template <class T>
py::array typed_values(const std::vector<double>& values) {
  // Shape and strides spelled out: array_t's (count) constructor gave stride 0 with pybind11 2.10.
  const auto n = static_cast<py::ssize_t>(values.size());
  py::array_t<T> out(py::array::ShapeContainer{n}, py::array::StridesContainer{py::ssize_t{sizeof(T)}});
  T* data = out.mutable_data();
  for (std::size_t i = 0; i < values.size(); ++i) data[i] = static_cast<T>(values[i]);
  return std::move(out);
}

py::array property_array(const adaseg::PointProperty& p) {
  switch (p.type) {
    case adaseg::ScalarType::Int8: return typed_values<std::int8_t>(p.values);
    case adaseg::ScalarType::UInt8: return typed_values<std::uint8_t>(p.values);
    case adaseg::ScalarType::Int16: return typed_values<std::int16_t>(p.values);
    case adaseg::ScalarType::UInt16: return typed_values<std::uint16_t>(p.values);
    case adaseg::ScalarType::Int32: return typed_values<std::int32_t>(p.values);
    case adaseg::ScalarType::UInt32: return typed_values<std::uint32_t>(p.values);
    case adaseg::ScalarType::Float32: return typed_values<float>(p.values);
    case adaseg::ScalarType::Float64: break;
  }
  return typed_values<double>(p.values);
}

template <class T>
bool read_as(const py::array& a, adaseg::ScalarType type, adaseg::ScalarType& out_type,
             std::vector<double>& out) {
  if (!py::array_t<T>::check_(a)) return false;
  const auto n = a.shape(0);
  const py::ssize_t stride = a.strides(0);
  const auto* bytes = static_cast<const unsigned char*>(a.data());
  out.resize(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    T value;
    std::memcpy(&value, bytes + i * stride, sizeof value);
    out[static_cast<std::size_t>(i)] = static_cast<double>(value);
  }
  out_type = type;
  return true;
}

// A 1-D array of one of PLY's scalar types, as the core's property.
void add_property(adaseg::PointCloud& cloud, const std::string& name, py::handle object) {
  if (!py::isinstance<py::array>(object))
    throw py::type_error("field '" + name + "' must be a NumPy array");
  const auto a = py::reinterpret_borrow<py::array>(object);
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != cloud.size())
    throw py::value_error("field '" + name + "' must have shape (" + std::to_string(cloud.size()) +
                          ",), one value per point; got shape " + shape_text(a));
  using T = adaseg::ScalarType;
  T type = T::Float64;
  std::vector<double> values;
  const bool known = read_as<std::int8_t>(a, T::Int8, type, values) ||
                     read_as<std::uint8_t>(a, T::UInt8, type, values) ||
                     read_as<std::int16_t>(a, T::Int16, type, values) ||
                     read_as<std::uint16_t>(a, T::UInt16, type, values) ||
                     read_as<std::int32_t>(a, T::Int32, type, values) ||
                     read_as<std::uint32_t>(a, T::UInt32, type, values) ||
                     read_as<float>(a, T::Float32, type, values) ||
                     read_as<double>(a, T::Float64, type, values);
  if (!known)
    throw py::type_error("field '" + name + "': dtype " + dtype_text(a) +
                         " has no PLY type; use int8, uint8, int16, uint16, int32, uint32, float32 "
                         "or float64");
  cloud.set_property(name, type, std::move(values));
}

// Sets a Python exception of that type from a core message. The message starts with the
// file's path, which need not be UTF-8: it is decoded as os.fsdecode decodes paths (undecodable
// bytes as surrogates), so that str(error) holds os.fsdecode(path); PyErr_SetString would
// raise UnicodeDecodeError instead.
void set_error(PyObject* type, const std::string& what) {
  PyObject* message = PyUnicode_DecodeFSDefaultAndSize(what.data(), static_cast<Py_ssize_t>(what.size()));
  if (!message) return;  // the decoding error is set instead
  PyErr_SetObject(type, message);
  Py_DECREF(message);
}

// Runs a reader or writer without the GIL; its failures become InputError (bad input),
// OSError (any other runtime failure: unwritable folder, full disk) or ValueError.
template <class Call>
void run_io(Call&& call) {
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    try {
      call();
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (!failure) return;
  try {
    std::rethrow_exception(failure);
  } catch (const adaseg::InputError& e) {
    set_error(input_error_type, e.what());
  } catch (const std::invalid_argument& e) {
    set_error(PyExc_ValueError, e.what());
  } catch (const std::runtime_error& e) {
    set_error(PyExc_OSError, e.what());
  }
  throw py::error_already_set();
}

py::tuple read_cloud(const std::string& path) {
  adaseg::PointCloud cloud;
  run_io([&] { cloud = adaseg::read_point_cloud(path); });
  py::array positions;
  if (cloud.position_type == adaseg::ScalarType::Float32) {
    constexpr auto f = static_cast<py::ssize_t>(sizeof(float));
    py::array_t<float> p(py::array::ShapeContainer{static_cast<py::ssize_t>(cloud.size()), py::ssize_t{3}},
                         py::array::StridesContainer{3 * f, f});
    auto out = p.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < out.shape(0); ++i)
      for (py::ssize_t j = 0; j < 3; ++j) out(i, j) = static_cast<float>(cloud.positions(i, j));
    positions = std::move(p);
  } else {
    positions = to_array(std::move(cloud.positions));
  }
  py::list properties;
  for (const auto& p : cloud.properties) properties.append(py::make_tuple(p.name, property_array(p)));
  return py::make_tuple(positions, properties);
}

py::tuple read_mesh_faces(const std::string& path) {
  adaseg::MeshWithFaces mesh;
  run_io([&] { mesh = adaseg::read_mesh_with_faces(path); });
  return py::make_tuple(to_array(std::move(mesh.vertices.positions)),
                        to_array(std::move(mesh.faces.offsets)), to_array(std::move(mesh.faces.indices)));
}

py::array read_seg(const std::string& path) {
  std::vector<int> labels;
  run_io([&] { labels = adaseg::read_seg(path); });
  return to_array(std::move(labels));
}

void write_cloud(const std::string& path, py::handle points, const py::list& fields, bool ascii) {
  PointsArg arg(points);
  adaseg::PointCloud cloud;
  cloud.positions = arg.view();
  cloud.position_type = arg.float32() ? adaseg::ScalarType::Float32 : adaseg::ScalarType::Float64;
  for (py::handle field : fields) {
    const auto pair = field.cast<py::tuple>();
    if (pair.size() != 2) throw py::type_error("fields must be (name, array) pairs");
    add_property(cloud, pair[0].cast<std::string>(), pair[1]);
  }
  const auto encoding = ascii ? adaseg::PlyEncoding::Ascii : adaseg::PlyEncoding::BinaryLittleEndian;
  run_io([&] { adaseg::write_ply(path, cloud, encoding); });
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Ints = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;

Eigen::VectorXd vector_of(const Doubles& a) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

void write_decision_graph(const std::string& svg, const std::string& csv, const Doubles& density,
                          const Doubles& diversity, const Doubles& score, const Ints& labels,
                          const Ints& seeds, const std::string& title) {
  const auto n = density.size();
  if (density.ndim() != 1 || diversity.ndim() != 1 || score.ndim() != 1 || labels.ndim() != 1 ||
      seeds.ndim() != 1 || diversity.size() != n || score.size() != n || labels.size() != n)
    throw py::value_error("decision graph: density, diversity, score and labels must be 1-D arrays "
                          "of one length, seeds a 1-D array");
  adaseg::DecisionGraphData graph{vector_of(density), vector_of(diversity), vector_of(score),
                                  std::vector<int>(labels.data(), labels.data() + labels.size()),
                                  std::vector<int>(seeds.data(), seeds.data() + seeds.size())};
  run_io([&] {
    if (!svg.empty()) adaseg::write_decision_graph_svg(svg, graph, title);
    if (!csv.empty()) adaseg::write_decision_graph_csv(csv, graph);
  });
}

}  // namespace

PYBIND11_MODULE(_io, m) {
  m.doc() = "adaseg's file readers and writers (the core's); use adaseg.read and adaseg.write.";
  input_error_type = py::object(py::module_::import("adaseg._core").attr("InputError")).release().ptr();
  m.def("read", &read_cloud, py::arg("path"),
        "read_point_cloud: (positions (N, 3) float32 or float64 as stored, [(name, values)]).");
  m.def("read_mesh_faces", &read_mesh_faces, py::arg("path"),
        "read_mesh_with_faces (.off, .obj, .stl): (vertices (N, 3) float64, face offsets (F + 1,), "
        "face vertex indices).");
  m.def("read_seg", &read_seg, py::arg("path"), "read_seg: one int32 label per face, in face order.");
  m.def("write", &write_cloud, py::arg("path"), py::arg("points"), py::arg("fields"), py::arg("ascii") = false,
        "write_ply: positions (float32 arrays are written as float, others as double) and 1-D "
        "fields of PLY scalar types.");
  m.def("write_decision_graph", &write_decision_graph, py::arg("svg"), py::arg("csv"),
        py::arg("density"), py::arg("diversity"), py::arg("score"), py::arg("labels"),
        py::arg("seeds"), py::arg("title") = "Decision graph",
        "write_decision_graph_svg and _csv (an empty path skips that file).");
}
