// adaseg._core: the core's segmentation, metrics, colours and synthetic scenes for Python.
// Thin: converts NumPy arrays and Python values, calls the core, converts back. The
// user-facing API (adaseg.segment, ...) is the pure-Python package around it.
//
// The core runs with the GIL released. Its progress callback takes the GIL back (at most
// every 20 ms inside a stage, and at every stage's start and end) to run the Python callback
// and the signal handlers; an exception there, KeyboardInterrupt included, cancels the core
// and is raised again once the core has returned.
#include "convert.hpp"

#include "adaseg/baselines/density_peaks.hpp"
#include "adaseg/baselines/region_growing_rabbani.hpp"
#include "adaseg/colours.hpp"
#include "adaseg/mesh_metrics.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/normals.hpp"
#include "adaseg/progress.hpp"
#include "adaseg/option_words.hpp"
#include "adaseg/segment.hpp"
#include "adaseg/synthetic.hpp"

#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <exception>
#include <sstream>
#include <utility>

namespace py = pybind11;
using namespace adaseg_python;

namespace {

PyObject* cancelled_type = nullptr;  // adaseg.Cancelled, a KeyboardInterrupt

// The shortest text that reads back as the same double, as Python's repr.
std::string number(double x) {
  return py::repr(py::float_(x)).cast<std::string>();
}

std::string params_repr(const adaseg::Params& p) {
  std::ostringstream out;
  out << "Params(sigma=" << (p.sigma ? number(*p.sigma) : std::string("None"));
  out << ", sigma_factor=" << number(p.sigma_factor) << ", threads=" << p.threads
      << ", normal_method='" << adaseg::option_word(p.normal_method)
      << "', residual_scale=" << number(p.robust_normals.residual_scale)
      << ", robust_max_iterations=" << p.robust_normals.max_iterations
      << ", robust_tolerance=" << number(p.robust_normals.tolerance)
      << ", reweighting='" << adaseg::option_word(p.robust_normals.reweighting) << "'"
      << ", relocation='" << adaseg::option_word(p.relocation)
      << "', curvature_gain='" << adaseg::option_word(p.curvature_gain)
      << "', connectivity='" << adaseg::option_word(p.connectivity)
      << "', normal_reference='" << adaseg::option_word(p.normal_reference)
      << "', small_segments='" << adaseg::option_word(p.small_segments)
      << "', min_segment_neighbourhoods=" << number(p.min_segment_neighbourhoods)
      << ", min_isolated_neighbourhoods=" << number(p.min_isolated_neighbourhoods)
      << ", max_neighbour_bytes=" << p.max_neighbour_bytes
      << ", normal_weight_width=" << number(p.radius.normal_weight_width)
      << ", radius_max_iterations=" << p.radius.max_iterations
      << ", min_neighbours=" << p.radius.min_neighbours << ")";
  return out.str();
}

// --- Progress, signals and cancellation ------------------------------------------------------

// The core's ProgressCallback, called without the GIL from the thread that called the core.
// It never throws (it may run inside an OpenMP loop): a Python exception is kept and the core
// is asked to stop.
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callback) : callback_(std::move(callback)) {}
  ProgressBridge(const ProgressBridge&) = delete;
  ProgressBridge& operator=(const ProgressBridge&) = delete;

  adaseg::ProgressCallback callback() {
    return [this](const std::string& stage, double fraction) { return report(stage, fraction); };
  }

  // With the GIL, after the core returned: the callback's or a signal handler's exception.
  void raise_if_failed() {
    if (error_) {
      py::error_already_set error = std::move(*error_);
      error_.reset();
      throw error;
    }
  }
  bool declined() const { return declined_; }

 private:
  bool report(const std::string& stage, double fraction) noexcept {
    try {
      if (stop_) return false;
      const auto now = std::chrono::steady_clock::now();
      const bool boundary = fraction <= 0.0 || fraction >= 1.0 || stage != stage_;
      if (!boundary && now - last_ < std::chrono::milliseconds(20)) return true;
      last_ = now;
      if (stage != stage_) stage_ = stage;
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (callback_.is_none()) return true;
        const py::object answer = callback_(stage_, fraction);
        if (answer.is_none()) return true;
        const int keep_going = PyObject_IsTrue(answer.ptr());
        if (keep_going < 0) throw py::error_already_set();
        if (!keep_going) declined_ = stop_ = true;
        return !stop_;
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
      } catch (const std::exception& e) {
        PyErr_SetString(PyExc_RuntimeError, e.what());
        error_.emplace();
      }
    } catch (...) {
    }
    stop_ = true;
    return false;
  }

  py::object callback_;
  std::optional<py::error_already_set> error_;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
  bool stop_ = false, declined_ = false;
};

// Runs one core call without the GIL, then raises what the callback raised, or Cancelled
// when it asked to stop, or the core's own exception.
template <class Call>
auto run_released(ProgressBridge& bridge, Call&& call) {
  using Value = decltype(call(bridge.callback()));
  std::optional<Value> value;
  std::exception_ptr failure;
  {
    adaseg::ProgressCallback callback = bridge.callback();
    py::gil_scoped_release release;
    try {
      value.emplace(call(callback));
    } catch (...) {
      failure = std::current_exception();
    }
  }
  bridge.raise_if_failed();
  if (failure) std::rethrow_exception(failure);
  if (bridge.declined()) throw adaseg::Cancelled();
  return std::move(*value);
}

// --- Results ----------------------------------------------------------------------------------

py::list timings_list(const std::vector<adaseg::StageTiming>& timings) {
  py::list out;
  for (const auto& t : timings) out.append(py::make_tuple(t.stage, t.seconds));
  return out;
}

void put_analysis(py::dict& out, adaseg::Analysis&& a) {
  out["n_points"] = a.point_count;
  out["n_finite"] = a.finite_points.size();
  out["initial_alpha"] = a.initial_radius;
  out["alpha"] = a.radius;
  out["mean_neighbours"] = a.mean_neighbours;
  out["normal_spread"] = a.normal_spread;
  out["density"] = to_array(std::move(a.density));
  out["diversity"] = to_array(std::move(a.diversity));
  out["score"] = to_array(std::move(a.score));
  out["curvature"] = to_array(std::move(a.curvature));
  out["normals"] = to_array(std::move(a.normals));
  if (a.relocated.rows() > 0) out["relocated"] = to_array(std::move(a.relocated));
  else out["relocated"] = py::none();
}

// The Result as a dict of arrays; the arrays own the moved vectors. The analysis' internal
// work (neighbourhoods, tree) is dropped here.
py::dict result_dict(adaseg::Result&& r) {
  py::dict out;
  out["labels"] = to_array(std::move(r.labels));
  std::vector<std::int64_t> seeds(r.seeds.begin(), r.seeds.end());
  out["seeds"] = to_array(std::move(seeds));
  out["n_segments"] = r.segment_count;
  out["sigma"] = r.sigma;
  out["timings"] = timings_list(r.timings);
  adaseg::Analysis analysis = std::move(r.analysis);
  analysis.work.reset();
  put_analysis(out, std::move(analysis));
  return out;
}

// A read-only array over memory the Python object `base` owns.
template <class T>
py::array view_of(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                  py::handle base) {
  py::array out(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

py::array vector_view(const Eigen::VectorXd& v, py::handle base) {
  return view_of(v.data(), {static_cast<py::ssize_t>(v.size())},
                 {static_cast<py::ssize_t>(sizeof(double))}, base);
}

py::array rows_view(const adaseg::Points& p, py::handle base) {
  constexpr auto d = static_cast<py::ssize_t>(sizeof(double));
  return view_of(p.data(), {static_cast<py::ssize_t>(p.rows()), py::ssize_t{3}}, {3 * d, d}, base);
}

std::vector<int> int_labels(const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& a,
                            const char* what) {
  if (a.ndim() != 1)
    throw py::value_error(std::string(what) + " must be one-dimensional; got shape " + shape_text(a));
  return std::vector<int>(a.data(), a.data() + a.size());
}

using LabelArray = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An (N, 3) array copied into the core's Points (the baselines take a plain matrix).
adaseg::Points copy_points(const DoubleArray& a) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error("points must have shape (N, 3); got shape " + shape_text(a));
  adaseg::Points p(static_cast<Eigen::Index>(a.shape(0)), 3);
  std::copy(a.data(), a.data() + a.size(), p.data());
  return p;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "adaseg's C++ core (segmentation, metrics, colours, synthetic scenes); "
            "use the functions of the adaseg package rather than these.";
  m.attr("__version__") = ADASEG_VERSION;

  // Exceptions: Cancelled is a KeyboardInterrupt; InputError (raised by adaseg._io) is both an
  // OSError and a ValueError, like io.UnsupportedOperation.
  cancelled_type = PyErr_NewExceptionWithDoc(
      "adaseg.Cancelled", "The run was stopped: the progress callback returned False.",
      PyExc_KeyboardInterrupt, nullptr);
  if (!cancelled_type) throw py::error_already_set();
  m.attr("Cancelled") = py::handle(cancelled_type);  // the module and the static both hold it
  {
    py::tuple bases = py::make_tuple(py::handle(PyExc_OSError), py::handle(PyExc_ValueError));
    PyObject* input_error = PyErr_NewExceptionWithDoc(
        "adaseg.InputError", "A file that cannot be read: the message names it and what is wrong.",
        bases.ptr(), nullptr);
    if (!input_error) throw py::error_already_set();
    m.attr("InputError") = py::reinterpret_steal<py::object>(input_error);
  }
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const adaseg::Cancelled&) {
      PyErr_SetString(cancelled_type, "cancelled by the progress callback");
    }
  });

  py::class_<adaseg::Params>(m, "Params", "adaseg::Params: every option of the method.")
      .def(py::init<>())
      .def_property(
          "sigma", [](const adaseg::Params& p) { return p.sigma; },
          [](adaseg::Params& p, std::optional<double> v) { p.sigma = v; })
      .def_readwrite("sigma_factor", &adaseg::Params::sigma_factor)
      .def_readwrite("threads", &adaseg::Params::threads)
      .def_property(
          "normal_method", [](const adaseg::Params& p) { return adaseg::option_word(p.normal_method); },
          [](adaseg::Params& p, const std::string& w) {
            p.normal_method = adaseg::parse_option<adaseg::NormalMethod>("normal_method", w);
          })
      .def_property(
          "residual_scale", [](const adaseg::Params& p) { return p.robust_normals.residual_scale; },
          [](adaseg::Params& p, double v) { p.robust_normals.residual_scale = v; })
      .def_property(
          "robust_max_iterations", [](const adaseg::Params& p) { return p.robust_normals.max_iterations; },
          [](adaseg::Params& p, int v) { p.robust_normals.max_iterations = v; })
      .def_property(
          "robust_tolerance", [](const adaseg::Params& p) { return p.robust_normals.tolerance; },
          [](adaseg::Params& p, double v) { p.robust_normals.tolerance = v; })
      .def_property(
          "reweighting",
          [](const adaseg::Params& p) { return adaseg::option_word(p.robust_normals.reweighting); },
          [](adaseg::Params& p, const std::string& w) {
            p.robust_normals.reweighting = adaseg::parse_option<adaseg::Reweighting>("reweighting", w);
          })
      .def_property(
          "relocation", [](const adaseg::Params& p) { return adaseg::option_word(p.relocation); },
          [](adaseg::Params& p, const std::string& w) { p.relocation = adaseg::parse_option<adaseg::NoiseRelocation>("relocation", w); })
      .def_property(
          "curvature_gain", [](const adaseg::Params& p) { return adaseg::option_word(p.curvature_gain); },
          [](adaseg::Params& p, const std::string& w) {
            p.curvature_gain = adaseg::parse_option<adaseg::CurvatureGain>("curvature_gain", w);
          })
      .def_property(
          "connectivity", [](const adaseg::Params& p) { return adaseg::option_word(p.connectivity); },
          [](adaseg::Params& p, const std::string& w) {
            p.connectivity = adaseg::parse_option<adaseg::ConnectivityRule>("connectivity", w);
          })
      .def_property(
          "normal_reference",
          [](const adaseg::Params& p) { return adaseg::option_word(p.normal_reference); },
          [](adaseg::Params& p, const std::string& w) {
            p.normal_reference = adaseg::parse_option<adaseg::NormalReference>("normal_reference", w);
          })
      .def_property(
          "small_segments",
          [](const adaseg::Params& p) { return adaseg::option_word(p.small_segments); },
          [](adaseg::Params& p, const std::string& w) {
            p.small_segments = adaseg::parse_option<adaseg::SmallSegmentPolicy>("small_segments", w);
          })
      .def_readwrite("min_segment_neighbourhoods", &adaseg::Params::min_segment_neighbourhoods)
      .def_readwrite("min_isolated_neighbourhoods", &adaseg::Params::min_isolated_neighbourhoods)
      .def_readwrite("max_neighbour_bytes", &adaseg::Params::max_neighbour_bytes)
      .def_property(
          "normal_weight_width", [](const adaseg::Params& p) { return p.radius.normal_weight_width; },
          [](adaseg::Params& p, double v) { p.radius.normal_weight_width = v; })
      .def_property(
          "radius_max_iterations", [](const adaseg::Params& p) { return p.radius.max_iterations; },
          [](adaseg::Params& p, int v) { p.radius.max_iterations = v; })
      .def_property(
          "min_neighbours", [](const adaseg::Params& p) { return p.radius.min_neighbours; },
          [](adaseg::Params& p, std::size_t v) { p.radius.min_neighbours = v; })
      .def("__repr__", &params_repr)
      .def("__copy__", [](const adaseg::Params& p) { return p; })
      .def("copy", [](const adaseg::Params& p) { return p; });

  m.attr("CHOICES") = py::dict(
      py::arg("normal_method") = adaseg::option_words<adaseg::NormalMethod>(), py::arg("reweighting") = adaseg::option_words<adaseg::Reweighting>(),
      py::arg("relocation") = adaseg::option_words<adaseg::NoiseRelocation>(),
      py::arg("curvature_gain") = adaseg::option_words<adaseg::CurvatureGain>(),
      py::arg("connectivity") = adaseg::option_words<adaseg::ConnectivityRule>(),
      py::arg("normal_reference") = adaseg::option_words<adaseg::NormalReference>(),
      py::arg("small_segments") = adaseg::option_words<adaseg::SmallSegmentPolicy>());

  m.def("validate", &adaseg::validate, py::arg("params"),
        "Raises ValueError naming the option when a value is out of range.");
  m.def("have_ceres", &adaseg::have_ceres, "Whether normal_method='ceres' is available.");
  m.attr("min_point_count") = adaseg::min_point_count;

  m.def(
      "segment",
      [](py::handle points, const adaseg::Params& params, py::object progress) {
        PointsArg arg(points);
        const adaseg::Params p = params;
        ProgressBridge bridge(std::move(progress));
        adaseg::Result result = run_released(bridge, [&](const adaseg::ProgressCallback& callback) {
          return adaseg::segment(arg.view(), p, callback);
        });
        return result_dict(std::move(result));
      },
      py::arg("points"), py::arg("params"), py::arg("progress") = py::none(),
      "adaseg::segment on an (N, 3) array; returns a dict of arrays.");

  py::class_<adaseg::Analysis, std::shared_ptr<adaseg::Analysis>>(
      m, "Analysis", "adaseg::Analysis: the sigma-independent stages, kept for grow().")
      .def_property_readonly("n_points", [](const adaseg::Analysis& a) { return a.point_count; })
      .def_property_readonly("n_finite", [](const adaseg::Analysis& a) { return a.finite_points.size(); })
      .def_property_readonly("initial_alpha", [](const adaseg::Analysis& a) { return a.initial_radius; })
      .def_property_readonly("alpha", [](const adaseg::Analysis& a) { return a.radius; })
      .def_property_readonly("mean_neighbours", [](const adaseg::Analysis& a) { return a.mean_neighbours; })
      .def_property_readonly("normal_spread", [](const adaseg::Analysis& a) { return a.normal_spread; })
      .def_property_readonly("density", [](py::object self) {
        return vector_view(self.cast<const adaseg::Analysis&>().density, self);
      })
      .def_property_readonly("diversity", [](py::object self) {
        return vector_view(self.cast<const adaseg::Analysis&>().diversity, self);
      })
      .def_property_readonly("score", [](py::object self) {
        return vector_view(self.cast<const adaseg::Analysis&>().score, self);
      })
      .def_property_readonly("curvature", [](py::object self) {
        return vector_view(self.cast<const adaseg::Analysis&>().curvature, self);
      })
      .def_property_readonly("normals", [](py::object self) {
        return rows_view(self.cast<const adaseg::Analysis&>().normals, self);
      })
      .def_property_readonly("relocated", [](py::object self) -> py::object {
        const adaseg::Analysis& a = self.cast<const adaseg::Analysis&>();
        if (a.relocated.rows() == 0) return py::none();
        return rows_view(a.relocated, self);
      })
      .def_property_readonly("timings", [](const adaseg::Analysis& a) { return timings_list(a.timings); });

  m.def(
      "analyse",
      [](py::handle points, const adaseg::Params& params, py::object progress) {
        PointsArg arg(points);
        const adaseg::Params p = params;
        ProgressBridge bridge(std::move(progress));
        adaseg::Analysis analysis = run_released(bridge, [&](const adaseg::ProgressCallback& callback) {
          return adaseg::analyse(arg.view(), p, callback);
        });
        return std::make_shared<adaseg::Analysis>(std::move(analysis));
      },
      py::arg("points"), py::arg("params"), py::arg("progress") = py::none(),
      "adaseg::analyse: the stages that do not depend on sigma.");

  m.def(
      "grow",
      [](std::shared_ptr<adaseg::Analysis> analysis, const adaseg::Params& params, py::object progress) {
        if (!analysis) throw py::type_error("grow needs an Analysis");
        const adaseg::Params p = params;
        ProgressBridge bridge(std::move(progress));
        adaseg::Result result = run_released(bridge, [&](const adaseg::ProgressCallback& callback) {
          return adaseg::grow(*analysis, p, callback);
        });
        return result_dict(std::move(result));
      },
      py::arg("analysis"), py::arg("params"), py::arg("progress") = py::none(),
      "adaseg::grow: Algorithm 2 for one sigma on an analysis.");

  m.def(
      "check_points", [](py::handle points) { return PointsArg(points).zero_copy(); },
      py::arg("points"),
      "Raises TypeError/ValueError as segment() would; returns whether segment() reads the "
      "array's memory in place (True) or converts it once (False).");

  m.def(
      "adjusted_rand_index",
      [](const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& truth,
         const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& labels) {
        return adaseg::adjusted_rand_index(int_labels(truth, "truth"), int_labels(labels, "labels"));
      },
      py::arg("truth"), py::arg("labels"));


  m.def(
      "rand_index",
      [](const LabelArray& truth, const LabelArray& labels) {
        return adaseg::rand_index(int_labels(truth, "truth"), int_labels(labels, "labels"));
      },
      py::arg("truth"), py::arg("labels"));
  m.def(
      "hamming_distance",
      [](const LabelArray& truth, const LabelArray& labels, const DoubleArray& weights) {
        if (weights.ndim() != 1)
          throw py::value_error("weights must be one-dimensional; got shape " + shape_text(weights));
        const std::vector<double> w(weights.data(), weights.data() + weights.size());
        const adaseg::Hamming h =
            adaseg::hamming_distance(int_labels(truth, "truth"), int_labels(labels, "labels"), w);
        return py::make_tuple(h.missing, h.false_alarm, h.distance);
      },
      py::arg("truth"), py::arg("labels"), py::arg("weights"));
  m.def(
      "consistency_error",
      [](const LabelArray& truth, const LabelArray& labels) {
        const adaseg::ConsistencyError e =
            adaseg::consistency_error(int_labels(truth, "truth"), int_labels(labels, "labels"));
        return py::make_tuple(e.global, e.local);
      },
      py::arg("truth"), py::arg("labels"));
  m.def(
      "match_parts",
      [](const LabelArray& truth, const LabelArray& labels, double share) {
        const adaseg::PartMatching r =
            adaseg::match_parts(int_labels(truth, "truth"), int_labels(labels, "labels"), share);
        py::dict out;
        out["accuracy"] = r.accuracy;
        out["over_segmented"] = r.over_segmented;
        out["under_segmented"] = r.under_segmented;
        out["part_value"] = r.part_value;
        out["part_segment"] = r.part_segment;
        return out;
      },
      py::arg("truth"), py::arg("labels"), py::arg("share"));
  m.def(
      "cut_discrepancy",
      [](const DoubleArray& vertices, const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& faces,
         const LabelArray& truth, const LabelArray& labels) {
        const adaseg::Points v = copy_points(vertices);
        if (faces.ndim() != 2 || faces.shape(1) != 3)
          throw py::value_error("faces must have shape (F, 3); got shape " + shape_text(faces));
        adaseg::Triangles triangles(static_cast<std::size_t>(faces.shape(0)));
        const std::int64_t* f = faces.data();
        for (std::size_t i = 0; i < triangles.size(); ++i)
          for (int k = 0; k < 3; ++k) {
            const std::int64_t index = f[3 * i + static_cast<std::size_t>(k)];
            if (index < 0 || index >= v.rows())
              throw py::value_error("faces: vertex index " + std::to_string(index) + " out of range");
            triangles[i][static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(index);
          }
        const std::vector<int> t = int_labels(truth, "truth"), l = int_labels(labels, "labels");
        py::gil_scoped_release release;
        return adaseg::cut_discrepancy(v, triangles, t, l);
      },
      py::arg("vertices"), py::arg("faces"), py::arg("truth"), py::arg("labels"));
  m.def(
      "region_growing_rabbani",
      [](const DoubleArray& points, std::size_t normal_neighbours, std::size_t growing_neighbours,
         double angle_degrees, double curvature_threshold, std::size_t min_cluster_size, int threads) {
        adaseg::Points p = copy_points(points);
        adaseg::RabbaniParams params;
        params.normal_neighbours = normal_neighbours;
        params.growing_neighbours = growing_neighbours;
        params.angle_degrees = angle_degrees;
        params.curvature_threshold = curvature_threshold;
        params.min_cluster_size = min_cluster_size;
        params.threads = threads;
        adaseg::RabbaniResult r;
        {
          py::gil_scoped_release release;
          r = adaseg::region_growing_rabbani(p, params);
        }
        py::dict out;
        out["labels"] = to_array(std::move(r.labels));
        out["n_segments"] = r.segment_count;
        out["normals"] = to_array(std::move(r.normals));
        out["curvature"] = to_array(std::move(r.curvature));
        return out;
      },
      py::arg("points"), py::arg("normal_neighbours"), py::arg("growing_neighbours"),
      py::arg("angle_degrees"), py::arg("curvature_threshold"), py::arg("min_cluster_size"),
      py::arg("threads"));
  m.def(
      "density_peaks",
      [](const DoubleArray& points, double cutoff, std::size_t centres, const std::string& kernel,
         int threads) {
        adaseg::Points p = copy_points(points);
        adaseg::DensityPeaksParams params;
        params.cutoff = cutoff;
        params.centres = centres;
        if (kernel == "gaussian") params.kernel = adaseg::DensityKernel::Gaussian;
        else if (kernel == "cutoff") params.kernel = adaseg::DensityKernel::Cutoff;
        else throw py::value_error("kernel must be 'gaussian' or 'cutoff'; got '" + kernel + "'");
        params.threads = threads;
        adaseg::DensityPeaksResult r;
        {
          py::gil_scoped_release release;
          r = adaseg::density_peaks(p, params);
        }
        py::dict out;
        out["labels"] = to_array(std::move(r.labels));
        out["centres"] = to_array(std::move(r.centres));
        out["density"] = to_array(std::move(r.density));
        out["delta"] = to_array(std::move(r.delta));
        out["nearest_denser"] = to_array(std::move(r.nearest_denser));
        return out;
      },
      py::arg("points"), py::arg("cutoff"), py::arg("centres"), py::arg("kernel"), py::arg("threads"));
  m.def(
      "segment_colour",
      [](int label) {
        const adaseg::Rgb c = adaseg::segment_colour(label);
        return py::make_tuple(c[0], c[1], c[2]);
      },
      py::arg("label"));
  m.def(
      "segment_colours",
      [](const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& labels) {
        if (labels.ndim() != 1)
          throw py::value_error("labels must be one-dimensional; got shape " + shape_text(labels));
        const auto n = static_cast<py::ssize_t>(labels.size());
        py::array_t<std::uint8_t> out(py::array::ShapeContainer{n, py::ssize_t{3}},
                                      py::array::StridesContainer{py::ssize_t{3}, py::ssize_t{1}});
        auto rgb = out.mutable_unchecked<2>();
        const std::int32_t* l = labels.data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const adaseg::Rgb c = adaseg::segment_colour(l[i]);
          rgb(i, 0) = c[0], rgb(i, 1) = c[1], rgb(i, 2) = c[2];
        }
        return out;
      },
      py::arg("labels"));

  m.def(
      "primitives_scene",
      [](std::size_t point_count, double noise_fraction, std::uint64_t seed) {
        adaseg::LabelledPoints scene;
        {
          py::gil_scoped_release release;
          scene = adaseg::primitives_scene(point_count, noise_fraction, seed);
        }
        return py::make_tuple(to_array(std::move(scene.points)), to_array(std::move(scene.labels)));
      },
      py::arg("point_count"), py::arg("noise_fraction"), py::arg("seed"));
  m.def(
      "crease",
      [](std::size_t point_count, double angle_degrees, double noise, std::uint64_t seed) {
        adaseg::LabelledPoints scene;
        {
          py::gil_scoped_release release;
          scene = adaseg::crease(point_count, angle_degrees, noise, seed);
        }
        return py::make_tuple(to_array(std::move(scene.points)), to_array(std::move(scene.labels)));
      },
      py::arg("point_count"), py::arg("angle_degrees"), py::arg("noise"), py::arg("seed"));
}
