#include "adaseg/moments.hpp"

#include "adaseg/parallel.hpp"

#include <Eigen/Eigenvalues>

namespace adaseg {

Moments moments_of(const Points& points, const std::uint32_t* first, const std::uint32_t* last) {
  Moments m;
  const std::ptrdiff_t k = last - first;
  if (k <= 0) {
    m.centroid.setZero();
    m.eigenvalues.setZero();
    m.smallest_axis = Eigen::Vector3d::UnitZ();
    return m;
  }
  // Sums of offsets from the first point: the neighbourhood is small next to its distance
  // from the origin, so this keeps the covariance free of cancellation.
  const Eigen::Vector3d origin = points.row(*first).transpose();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (const std::uint32_t* j = first; j != last; ++j) {
    const Eigen::Vector3d o = points.row(*j).transpose() - origin;
    sum += o;
    outer.noalias() += o * o.transpose();
  }
  const Eigen::Vector3d mean = sum / static_cast<double>(k);
  Eigen::Matrix3d covariance = outer / static_cast<double>(k) - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  m.centroid = origin + mean;
  m.eigenvalues = solver.eigenvalues().cwiseMax(0.0);
  m.smallest_axis = solver.eigenvectors().col(0);
  return m;
}

LocalMoments local_moments(const Points& points, const Neighbourhoods& neighbourhoods,
                           Execution& execution) {
  const std::size_t n = neighbourhoods.point_count();
  LocalMoments result;
  result.centroid.resize(n, 3);
  result.smallest_axis.resize(n, 3);
  result.eigenvalues.resize(n, 3);
  parallel_for(n, execution, [&](std::size_t i) {
    const Moments m = moments_of(points, neighbourhoods.begin(i), neighbourhoods.end(i));
    result.centroid.row(i) = m.centroid.transpose();
    result.smallest_axis.row(i) = m.smallest_axis.transpose();
    result.eigenvalues.row(i) = m.eigenvalues.transpose();
  });
  return result;
}

}  // namespace adaseg
