#include "adaseg/normals.hpp"

#include "adaseg/parallel.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace adaseg {
namespace {

double lambda_for(double alpha, const RobustNormalParams& params) {
  const double s = params.residual_scale * alpha;
  return 1.0 / (s * s);
}

// Smallest eigenvector of the weighted scatter sum_k w_k (o_k - c)(o_k - c)^T.
template <class Weight>
Eigen::Vector3d weighted_smallest_axis(const Points& points, const Eigen::Vector3d& origin,
                                       const std::uint32_t* first, const std::uint32_t* last,
                                       const Eigen::Vector3d& centre, Weight&& weight) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const std::uint32_t* j = first; j != last; ++j) {
    const Eigen::Vector3d o = points.row(*j).transpose() - origin - centre;
    scatter.noalias() += weight(o) * (o * o.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  return solver.eigenvectors().col(0);
}

void orient_outwards(Normals& normals, const Points& points) {
  const Eigen::RowVector3d centre = points.colwise().mean();
  for (Eigen::Index i = 0; i < normals.rows(); ++i)
    if (normals.row(i).dot(points.row(i) - centre) < 0) normals.row(i) *= -1.0;
}

}  // namespace

double normal_objective(const Points& points, std::size_t point, const std::uint32_t* first,
                        const std::uint32_t* last, double lambda, const Eigen::Vector3d& normal) {
  double sum = 0;
  for (const std::uint32_t* j = first; j != last; ++j) {
    const double r = (points.row(*j) - points.row(point)).dot(normal.transpose());
    sum += std::exp(-lambda * r * r) * r * r;
  }
  return 0.5 * sum;
}

Eigen::Vector3d robust_normal(const Points& points, std::size_t point, const std::uint32_t* first,
                              const std::uint32_t* last, double lambda,
                              const Eigen::Vector3d& initial, const RobustNormalParams& params) {
  // The offsets o_k are gathered once: every iteration reads them again.
  thread_local std::vector<Eigen::Vector3d> offsets;
  offsets.clear();
  for (const std::uint32_t* j = first; j != last; ++j)
    offsets.push_back((points.row(*j) - points.row(point)).transpose());
  Eigen::Vector3d n = initial.normalized();
  for (int it = 0; it < params.max_iterations; ++it) {
    const Eigen::Vector3d previous = n;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& o : offsets) {
      const double t = lambda * o.dot(previous) * o.dot(previous);
      const double w = params.reweighting == Reweighting::Welsch ? std::exp(-t) : std::exp(-t) * (1.0 - t);
      scatter.noalias() += w * (o * o.transpose());
    }
    n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
    if (1.0 - std::fabs(n.dot(previous)) < params.tolerance) break;
  }
  return n;
}

Normals estimate_normals(const Points& points, const Neighbourhoods& neighbourhoods,
                         const LocalMoments& moments, double alpha, NormalMethod method,
                         const RobustNormalParams& params, Execution& execution) {
  Normals normals = moments.smallest_axis;
  if (method != NormalMethod::Pca) {
    const double lambda = lambda_for(alpha, params);
    parallel_for(neighbourhoods.point_count(), execution, [&](std::size_t i) {
      const Eigen::Vector3d initial = moments.smallest_axis.row(i).transpose();
      const Eigen::Vector3d n =
          method == NormalMethod::Robust
              ? robust_normal(points, i, neighbourhoods.begin(i), neighbourhoods.end(i), lambda,
                              initial, params)
              : ceres_normal(points, i, neighbourhoods.begin(i), neighbourhoods.end(i), lambda,
                             initial);
      normals.row(i) = n.transpose();
    });
  }
  orient_outwards(normals, points);
  return normals;
}

double normal_spread(const Neighbourhoods& neighbourhoods, const Normals& normals,
                     Execution& execution) {
  const std::size_t n = neighbourhoods.point_count();
  std::vector<double> spread(n, 0.0);
  parallel_for(n, execution, [&](std::size_t i) {
    double sum = 0;
    for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j)
      sum += 1.0 - std::fabs(normals.row(i).dot(normals.row(*j)));
    spread[i] = neighbourhoods.size(i) ? sum / static_cast<double>(neighbourhoods.size(i)) : 0.0;
  });
  if (n == 0) return 0.0;
  std::nth_element(spread.begin(), spread.begin() + static_cast<std::ptrdiff_t>(n / 2), spread.end());
  return spread[n / 2];
}

Relocation relocate_points(const Points& points, const Neighbourhoods& neighbourhoods,
                           const LocalMoments& moments, double alpha,
                           const RobustNormalParams& params, Execution& execution) {
  const double lambda = lambda_for(alpha, params);
  Relocation result{points, moments.smallest_axis};
  parallel_for(neighbourhoods.point_count(), execution, [&](std::size_t i) {
    const std::uint32_t* first = neighbourhoods.begin(i);
    const std::uint32_t* last = neighbourhoods.end(i);
    const Eigen::Vector3d p = points.row(i).transpose();
    // The plane (c, n), c relative to p: start from the PCA plane through M0.
    Eigen::Vector3d c = moments.centroid.row(i).transpose() - p;
    Eigen::Vector3d n = moments.smallest_axis.row(i).transpose();
    for (int it = 0; it < params.max_iterations; ++it) {
      const Eigen::Vector3d previous = n;
      Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
      double weight_sum = 0;
      for (const std::uint32_t* j = first; j != last; ++j) {
        const Eigen::Vector3d o = points.row(*j).transpose() - p;
        const double r = (o - c).dot(n);
        const double w = std::exp(-lambda * r * r);
        weighted += w * o;
        weight_sum += w;
      }
      if (weight_sum <= 0) break;
      c = weighted / weight_sum;
      n = weighted_smallest_axis(points, p, first, last, c, [&](const Eigen::Vector3d& o) {
        const double r = o.dot(previous);
        return std::exp(-lambda * r * r);
      });
      if (1.0 - std::fabs(n.dot(previous)) < params.tolerance) break;
    }
    result.positions.row(i) = (p + c.dot(n) * n).transpose();
    result.normals.row(i) = n.transpose();
  });
  orient_outwards(result.normals, result.positions);
  return result;
}

}  // namespace adaseg
