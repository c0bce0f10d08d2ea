#include "adaseg/segment.hpp"

#include "adaseg/density.hpp"
#include "adaseg/diversity.hpp"
#include "adaseg/moments.hpp"

#include <Eigen/Eigenvalues>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace adaseg {

struct Analysis::Work {
  Points points;                       // finite points, centred, in spatial order
  std::vector<std::uint32_t> input_index;  // work index -> input index
  std::unique_ptr<NeighbourIndex> index;
  Neighbourhoods neighbourhoods;
  Normals normals;
  std::unique_ptr<Connectivity> connectivity;
  std::vector<std::uint32_t> seed_order;
};

void validate(const Params& params) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (params.sigma && !(*params.sigma > 0 && *params.sigma <= 1))
    fail("sigma must be in (0, 1] (a 1 - |cos| normal threshold); got " + std::to_string(*params.sigma));
  if (!(params.sigma_factor > 0)) fail("sigma_factor must be positive");
  if (params.threads < 0) fail("threads must be 0 (automatic) or positive");
  if (!(params.robust_normals.residual_scale > 0))
    fail("robust_normals.residual_scale must be positive");
  if (params.robust_normals.max_iterations < 1) fail("robust_normals.max_iterations must be >= 1");
  if (!(params.min_segment_neighbourhoods >= 0)) fail("min_segment_neighbourhoods must be >= 0");
  if (!(params.min_isolated_neighbourhoods >= 0)) fail("min_isolated_neighbourhoods must be >= 0");
  if (!(params.radius.normal_weight_width > 0)) fail("radius.normal_weight_width must be positive");
  if (params.normal_method == NormalMethod::Ceres && !have_ceres())
    fail("normal_method Ceres: this build has no Ceres");
}

namespace {

class StageClock {
 public:
  StageClock(Execution& execution, std::vector<StageTiming>& timings)
      : execution_(execution), timings_(timings) {}
  void begin(const std::string& stage) {
    finish();
    stage_ = stage;
    start_ = std::chrono::steady_clock::now();
    execution_.begin_stage(stage);
  }
  void finish() {
    if (stage_.empty()) return;
    execution_.begin_part(0, 1);
    execution_.report(1.0);
    execution_.throw_if_cancelled();
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    timings_.push_back({stage_, elapsed.count()});
    stage_.clear();
  }

 private:
  Execution& execution_;
  std::vector<StageTiming>& timings_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

// Extents (bounding-box diagonal) accepted: the stages form products of up to three lengths
// (alpha times a covariance eigenvalue) and sums of squared lengths over all points, which
// stay finite and normal in between. Beyond the largest, squared distances overflow to
// infinity: radius searches find nothing and Eq. 1's alpha0 doubled for ever.
constexpr double min_extent = 1e-100, max_extent = 1e100;

// Refuses clouds on which the method is undefined, naming the problem. offset: the largest
// absolute coordinate of the centroid taken off, against which "identical" is judged (points
// 1e6 from the origin that differ by 1e-12 are one point given in double precision; points
// 1e-13 apart at the origin are not).
void check_geometry(const Points& centred, double offset) {
  const double extent = (centred.colwise().maxCoeff() - centred.colwise().minCoeff()).stableNorm();
  if (!(extent <= max_extent)) {
    std::ostringstream message;
    message << "the points span " << extent << " units, more than the " << max_extent
            << " allowed: squared distances would overflow; rescale the cloud";
    throw std::invalid_argument(message.str());
  }
  Eigen::Matrix3d covariance = centred.transpose() * centred / static_cast<double>(centred.rows());
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
  const double magnitude = offset + centred.cwiseAbs().maxCoeff();
  if (!(extent > 1e-12 * magnitude) || eig[2] <= 0)
    throw std::invalid_argument("all points are identical: there is nothing to segment");
  if (extent < min_extent) {
    std::ostringstream message;
    message << "the points span " << extent << " units, less than the " << min_extent
            << " allowed: squared distances would underflow; rescale the cloud";
    throw std::invalid_argument(message.str());
  }
  if (eig[1] <= 1e-12 * eig[2])
    throw std::invalid_argument("all points lie on one line: normals are undefined");
}

// Estimates the size of the FDN lists from a sample of points and refuses, before any
// allocation, a cloud whose lists would not fit. With at_least, radius is a lower bound of
// the final alpha (so is the estimate).
void check_neighbour_memory(const NeighbourIndex& index, double radius, std::size_t limit,
                            bool at_least = false) {
  if (limit == 0) {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    limit = pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2
                                  : std::numeric_limits<std::size_t>::max();
  }
  const Points& points = index.points();
  const std::size_t n = static_cast<std::size_t>(points.rows());
  const std::size_t step = std::max<std::size_t>(1, n / 1000);
  double sampled = 0, count = 0;
  for (std::size_t i = 0; i < n; i += step, ++count)
    sampled += static_cast<double>(index.count_within(points.row(static_cast<Eigen::Index>(i)).data(), radius));
  const double bytes = sampled / count * static_cast<double>(n) * sizeof(std::uint32_t) * 1.1;
  if (bytes > static_cast<double>(limit)) {
    std::ostringstream message;
    message.precision(3);
    message << "the neighbour lists would need " << (at_least ? "at least " : "about ")
            << bytes / (1 << 30) << " GiB (" << n << " points, about " << sampled / count
            << " neighbours each at " << (at_least ? "the initial radius alpha0 " : "alpha ") << radius
            << "), more than the " << static_cast<double>(limit) / (1 << 30)
            << " GiB allowed; thin the cloud (e.g. a voxel grid) or raise max_neighbour_bytes";
    throw std::invalid_argument(message.str());
  }
}

template <class Vector>
Eigen::VectorXd to_input_order(const Vector& work_values, const Analysis::Work& work,
                               std::size_t point_count) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(point_count),
                                                  std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < work.input_index.size(); ++k)
    out[work.input_index[k]] = work_values[static_cast<Eigen::Index>(k)];
  return out;
}

Points rows_to_input_order(const Points& work_rows, const Analysis::Work& work,
                           std::size_t point_count, const Eigen::RowVector3d& shift) {
  Points out = Points::Constant(static_cast<Eigen::Index>(point_count), 3,
                                std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < work.input_index.size(); ++k)
    out.row(work.input_index[k]) = work_rows.row(static_cast<Eigen::Index>(k)) + shift;
  return out;
}

}  // namespace

Analysis analyse(const PointsView& points, const Params& params, const ProgressCallback& progress) {
  validate(params);
  Execution execution(params.threads, progress);
  Analysis analysis;
  analysis.point_count = static_cast<std::size_t>(points.rows());
  StageClock clock(execution, analysis.timings);
  auto work = std::make_shared<Analysis::Work>();

  clock.begin("spatial order");
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (points.row(i).allFinite()) analysis.finite_points.push_back(static_cast<std::uint32_t>(i));
  if (analysis.finite_points.size() < min_point_count) {
    std::ostringstream message;
    message << "need at least " << min_point_count << " points with finite coordinates, got "
            << analysis.finite_points.size() << " of " << points.rows();
    throw std::invalid_argument(message.str());
  }
  if (points.rows() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("more than 2^32 - 1 points");
  // Centred coordinates keep far-from-origin (georeferenced) clouds exact enough.
  Eigen::RowVector3d shift = Eigen::RowVector3d::Zero();
  for (std::uint32_t i : analysis.finite_points) shift += points.row(i);
  shift /= static_cast<double>(analysis.finite_points.size());
  Points finite(static_cast<Eigen::Index>(analysis.finite_points.size()), 3);
  for (std::size_t k = 0; k < analysis.finite_points.size(); ++k)
    finite.row(static_cast<Eigen::Index>(k)) = points.row(analysis.finite_points[k]) - shift;
  check_geometry(finite, shift.cwiseAbs().maxCoeff());
  const std::vector<std::uint32_t> order = spatial_order(finite);
  work->points.resize(finite.rows(), 3);
  work->input_index.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    work->points.row(static_cast<Eigen::Index>(k)) = finite.row(order[k]);
    work->input_index[k] = analysis.finite_points[order[k]];
  }
  finite.resize(0, 3);
  work->index = std::make_unique<NeighbourIndex>(work->points);

  clock.begin("neighbourhood radius");
  // alpha only grows from Eq. 1's alpha0, so lists too large at alpha0 are refused now: the
  // radius search below costs N x |FDN| too (a dense clump with a few far outliers, where
  // alpha0 covers the whole clump, took 40 s at 70000 points, growing as N^2, before the
  // check after it refused it).
  check_neighbour_memory(*work->index, initial_radius(work->points), params.max_neighbour_bytes,
                         /*at_least=*/true);
  const NeighbourhoodRadius radius = neighbourhood_radius(*work->index, params.radius, execution);
  analysis.initial_radius = radius.initial;
  analysis.radius = radius.radius;

  clock.begin("neighbours");
  check_neighbour_memory(*work->index, radius.radius, params.max_neighbour_bytes);
  work->neighbourhoods = radius_neighbourhoods(*work->index, radius.radius, execution);
  analysis.mean_neighbours = work->neighbourhoods.mean_size();

  clock.begin("density");
  const Eigen::VectorXd density =
      representativeness(work->points, work->neighbourhoods, radius.radius, execution);

  clock.begin("diversity");
  const std::vector<std::uint32_t> rank = density_rank(density);
  const Eigen::VectorXd delta = diversity(*work->index, work->neighbourhoods, rank, execution);
  const Eigen::VectorXd score = seed_score(density, delta);
  work->seed_order = seed_order(score, rank);

  clock.begin("moments");
  LocalMoments moments = local_moments(work->points, work->neighbourhoods, execution);
  const Points* curvature_points = &work->points;
  Relocation relocation;
  if (params.relocation == NoiseRelocation::On) {
    // Eq. 9 gives both the moved points and their normals; the moments are taken again on
    // the moved points for the curvature.
    clock.begin("relocation");
    execution.begin_part(0.0, 0.8);
    relocation = relocate_points(work->points, work->neighbourhoods, moments, radius.radius,
                                 params.robust_normals, execution);
    execution.begin_part(0.8, 0.95);
    moments = local_moments(relocation.positions, work->neighbourhoods, execution);
    work->normals = relocation.normals;
    curvature_points = &relocation.positions;
  } else {
    clock.begin("normals");
    execution.begin_part(0.0, 0.95);
    work->normals = estimate_normals(work->points, work->neighbourhoods, moments, radius.radius,
                                     params.normal_method, params.robust_normals, execution);
  }

  execution.begin_part(0.95, 1.0);
  analysis.normal_spread = normal_spread(work->neighbourhoods, work->normals, execution);

  clock.begin("curvature");
  const Eigen::VectorXd curvature = moment_curvature(*curvature_points, work->neighbourhoods,
                                                     moments, radius.radius, params.curvature_gain);
  work->connectivity =
      std::make_unique<Connectivity>(work->neighbourhoods, curvature, params.connectivity);
  clock.finish();

  analysis.density = to_input_order(density, *work, analysis.point_count);
  analysis.diversity = to_input_order(delta, *work, analysis.point_count);
  analysis.score = to_input_order(score, *work, analysis.point_count);
  analysis.curvature = to_input_order(curvature, *work, analysis.point_count);
  analysis.normals = rows_to_input_order(work->normals, *work, analysis.point_count,
                                         Eigen::RowVector3d::Zero());
  if (params.relocation == NoiseRelocation::On)
    analysis.relocated = rows_to_input_order(relocation.positions, *work, analysis.point_count, shift);
  analysis.work = std::move(work);
  return analysis;
}

Result grow(const Analysis& analysis, const Params& params, const ProgressCallback& progress) {
  validate(params);
  if (!analysis.work) throw std::invalid_argument("grow: the analysis is empty");
  const Analysis::Work& work = *analysis.work;
  Execution execution(params.threads, progress);
  Result result;
  result.sigma = params.sigma ? *params.sigma
                              : std::clamp(params.sigma_factor * analysis.normal_spread, 1e-6, 1.0);
  result.timings = analysis.timings;
  StageClock clock(execution, result.timings);
  clock.begin("growing");
  Segments segments = grow_regions(work.neighbourhoods, work.normals, *work.connectivity,
                                   work.seed_order, result.sigma, params.normal_reference);
  const auto min_size = static_cast<std::size_t>(
      std::lround(params.min_segment_neighbourhoods * analysis.mean_neighbours));
  const auto min_isolated_size = static_cast<std::size_t>(
      std::lround(params.min_isolated_neighbourhoods * analysis.mean_neighbours));
  resolve_small_segments(segments, work.neighbourhoods, min_size, min_isolated_size,
                         params.small_segments);
  clock.finish();

  result.labels.assign(analysis.point_count, -1);
  for (std::size_t k = 0; k < work.input_index.size(); ++k)
    result.labels[work.input_index[k]] = segments.labels[k];
  for (std::uint32_t s : segments.segment_seeds) result.seeds.push_back(work.input_index[s]);
  result.segment_count = result.seeds.size();
  result.analysis = analysis;
  return result;
}

Result segment(const PointsView& points, const Params& params, const ProgressCallback& progress) {
  return grow(analyse(points, params, progress), params, progress);
}

}  // namespace adaseg
