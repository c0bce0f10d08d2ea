// Moment-based curvature (Sect. 4.2, Eq. 12).
#pragma once

#include "adaseg/moments.hpp"

#include <Eigen/Core>

namespace adaseg {

// G in Eq. 12.
enum class CurvatureGain {
  One,      // G = 1: scale-free (the default; docs/algorithm.md has the measurements)
  Printed,  // G = 1 / (alpha + K^2), as printed: depends on the units and on each K
};

// varsigma_i = G ||M0(p_i) - p_i|| lambda_min / (alpha lambda_max); 0 where lambda_max = 0.
Eigen::VectorXd moment_curvature(const Points& points, const Neighbourhoods& neighbourhoods,
                                 const LocalMoments& moments, double alpha, CurvatureGain gain);

}  // namespace adaseg
