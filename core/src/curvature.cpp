#include "adaseg/curvature.hpp"

namespace adaseg {

Eigen::VectorXd moment_curvature(const Points& points, const Neighbourhoods& neighbourhoods,
                                 const LocalMoments& moments, double alpha, CurvatureGain gain) {
  const Eigen::Index n = points.rows();
  Eigen::VectorXd curvature(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double largest = moments.eigenvalues(i, 2);
    if (!(largest > 0)) {
      curvature[i] = 0;
      continue;
    }
    const double shift = (moments.centroid.row(i) - points.row(i)).norm();
    const double k = static_cast<double>(neighbourhoods.size(static_cast<std::size_t>(i)));
    const double g = gain == CurvatureGain::One ? 1.0 : 1.0 / (alpha + k * k);
    curvature[i] = g * shift * moments.eigenvalues(i, 0) / (alpha * largest);
  }
  return curvature;
}

}  // namespace adaseg
