#include "adaseg/scale.hpp"

#include "adaseg/moments.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace adaseg {

double bounding_box_diagonal(const Points& points) {
  if (points.rows() == 0) return 0.0;
  const Eigen::RowVector3d mean = points.colwise().mean();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d o = (points.row(i) - mean).transpose();
    covariance.noalias() += o * o.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Matrix3d axes = solver.eigenvectors();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d c = axes.transpose() * (points.row(i) - mean).transpose();
    low = low.cwiseMin(c);
    high = high.cwiseMax(c);
  }
  return (high - low).norm();
}

double initial_radius(const Points& points) {
  return bounding_box_diagonal(points) / std::cbrt(static_cast<double>(points.rows()));
}

Eigen::Vector3d geometric_median(const Points& points, int max_iterations) {
  Eigen::Vector3d m = points.colwise().mean().transpose();
  if (points.rows() < 2) return m;
  const double scale = (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
  const double tiny = 1e-12 * (scale > 0 ? scale : 1.0);
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    double weight_sum = 0;
    int coincident = 0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Eigen::Vector3d p = points.row(i).transpose();
      const double d = (p - m).norm();
      if (d < tiny) {  // the iterate sits on this point: leave it out of the weights
        ++coincident;
        continue;
      }
      weighted += p / d;
      weight_sum += 1.0 / d;
    }
    if (weight_sum == 0) break;
    // Vardi-Zhang: a data point is the median when the pull of all the others, a sum of unit
    // vectors, is no stronger than its own multiplicity.
    if (coincident > 0 && (weighted - weight_sum * m).norm() <= coincident) break;
    const Eigen::Vector3d next = weighted / weight_sum;
    const double step = (next - m).norm();
    m = next;
    if (step <= 1e-10 * scale) break;
  }
  return m;
}

namespace {
double theta(double r, double alpha) {
  const double h = alpha / 2;
  return std::exp(-(r * r) / (h * h));
}
}  // namespace

NeighbourhoodRadius neighbourhood_radius(const NeighbourIndex& index,
                                         const NeighbourhoodRadiusParams& params,
                                         Execution& execution) {
  const Points& points = index.points();
  NeighbourhoodRadius result;
  result.initial = initial_radius(points);
  const Eigen::Vector3d median = geometric_median(points);
  result.median_point = index.nearest(median.data());
  const double* mp = points.row(result.median_point).data();

  // A cloud too sparse or uneven around mp for alpha0: grow until FDN(mp) is usable.
  double alpha0 = result.initial;
  if (!(alpha0 > 0)) throw std::invalid_argument("neighbourhood_radius: the points span no volume");
  while (index.count_within(mp, alpha0) < params.min_neighbours &&
         index.count_within(mp, alpha0) < static_cast<std::size_t>(points.rows())) {
    alpha0 *= 2;
    // Squared distances overflow (coordinates near 1e154 and beyond): no radius would do.
    if (!std::isfinite(alpha0 * alpha0))
      throw std::invalid_argument("neighbourhood_radius: the cloud is too large for squared distances");
  }
  result.initial = alpha0;

  // PCA normals at radius alpha0, computed once per point that ever enters FDN(mp).
  std::unordered_map<std::uint32_t, Eigen::Vector3d> normal_cache;
  std::vector<std::uint32_t> scratch;
  double done = 0;  // fraction of max_iterations
  auto normal_at = [&](std::uint32_t i) -> const Eigen::Vector3d& {
    auto found = normal_cache.find(i);
    if (found != normal_cache.end()) return found->second;
    if (normal_cache.size() % 64 == 0 && !execution.report(done)) throw Cancelled();
    index.within(points.row(i).data(), alpha0, scratch);
    const Moments m = moments_of(points, scratch.data(), scratch.data() + scratch.size());
    return normal_cache.emplace(i, m.smallest_axis).first->second;
  };

  double alpha = alpha0;
  std::vector<std::uint32_t> around;
  index.within(mp, alpha, around);
  std::size_t k = around.size();
  const Eigen::Vector3d n_mp = normal_at(static_cast<std::uint32_t>(result.median_point));
  for (int it = 0; it < params.max_iterations; ++it) {
    double weighted = 0, weight_sum = 0;
    for (std::uint32_t j : around) {
      const double r = (points.row(j) - points.row(result.median_point)).norm();
      const double deviation = (1.0 - std::fabs(n_mp.dot(normal_at(j)))) / params.normal_weight_width;
      const double w = theta(r, alpha) * std::exp(-deviation * deviation);
      weighted += w * r;
      weight_sum += w;
    }
    const double step = weight_sum > 0 ? weighted / weight_sum / static_cast<double>(k) : 0.0;
    alpha += step;
    result.iterations = it + 1;
    done = static_cast<double>(result.iterations) / params.max_iterations;
    index.within(mp, alpha, around);
    if (around.size() == k) break;
    k = around.size();
  }
  result.radius = alpha;
  result.median_neighbours = around.size();
  return result;
}

}  // namespace adaseg
