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

// The offsets o_k = p_k - p of one neighbourhood, gathered once (every iteration of a
// reweighted fit reads them again), as separate coordinate arrays so the loops vectorise.
struct Offsets {
  std::vector<double> x, y, z, w;
  void gather(const Points& points, std::size_t point, const std::uint32_t* first,
              const std::uint32_t* last) {
    const std::size_t k = static_cast<std::size_t>(last - first);
    x.resize(k), y.resize(k), z.resize(k), w.resize(k);
    for (std::size_t j = 0; j < k; ++j) {
      x[j] = points(first[j], 0) - points(point, 0);
      y[j] = points(first[j], 1) - points(point, 1);
      z[j] = points(first[j], 2) - points(point, 2);
    }
  }
};

// One pass of a reweighted plane fit: w_k from the residual r_k = (o_k - c).n by the
// reweighting rule, then sum w, sum w o and sum w o o^T.
struct WeightedSums {
  double weight = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
};

WeightedSums weighted_sums(Offsets& o, const Eigen::Vector3d& c, const Eigen::Vector3d& n,
                           double lambda, Reweighting rule) {
  const std::size_t k = o.x.size();
  const double d = c.dot(n);
  for (std::size_t j = 0; j < k; ++j) {
    const double r = o.x[j] * n.x() + o.y[j] * n.y() + o.z[j] * n.z() - d;
    o.w[j] = lambda * r * r;
  }
  for (std::size_t j = 0; j < k; ++j) {
    const double t = o.w[j];
    o.w[j] = rule == Reweighting::Welsch ? std::exp(-t) : std::exp(-t) * (1.0 - t);
  }
  double s = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (std::size_t j = 0; j < k; ++j) {
    const double w = o.w[j], x = o.x[j], y = o.y[j], z = o.z[j];
    s += w, sx += w * x, sy += w * y, sz += w * z;
    sxx += w * x * x, sxy += w * x * y, sxz += w * x * z;
    syy += w * y * y, syz += w * y * z, szz += w * z * z;
  }
  WeightedSums sums;
  sums.weight = s;
  sums.first << sx, sy, sz;
  sums.second << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  return sums;
}

Eigen::Vector3d smallest_axis(const Eigen::Matrix3d& scatter) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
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
  thread_local Offsets offsets;
  offsets.gather(points, point, first, last);
  Eigen::Vector3d n = initial.normalized();
  for (int it = 0; it < params.max_iterations; ++it) {
    const Eigen::Vector3d previous = n;
    // Eq. 8's plane passes through p itself: the scatter is about p.
    n = smallest_axis(weighted_sums(offsets, Eigen::Vector3d::Zero(), previous, lambda, params.reweighting).second);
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
    thread_local Offsets offsets;
    offsets.gather(points, i, neighbourhoods.begin(i), neighbourhoods.end(i));
    const Eigen::Vector3d p = points.row(i).transpose();
    // The plane (c, n), c relative to p: start from the PCA plane through M0. Each iteration
    // weights the points by their residual to the current plane and fits the weighted plane
    // (weighted centroid, smallest axis of the weighted scatter about it) in one pass.
    Eigen::Vector3d c = moments.centroid.row(i).transpose() - p;
    Eigen::Vector3d n = moments.smallest_axis.row(i).transpose();
    for (int it = 0; it < params.max_iterations; ++it) {
      const Eigen::Vector3d previous = n;
      const WeightedSums sums = weighted_sums(offsets, c, n, lambda, params.reweighting);
      if (sums.weight <= 0) break;
      c = sums.first / sums.weight;
      n = smallest_axis(sums.second - sums.weight * (c * c.transpose()));
      if (1.0 - std::fabs(n.dot(previous)) < params.tolerance) break;
    }
    result.positions.row(i) = (p + c.dot(n) * n).transpose();
    result.normals.row(i) = n.transpose();
  });
  orient_outwards(result.normals, result.positions);
  return result;
}

}  // namespace adaseg
