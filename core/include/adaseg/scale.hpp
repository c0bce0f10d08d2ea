// Step 1 of the paper: the neighbourhood size alpha, found from the cloud itself (Eqs. 1-3).
#pragma once

#include "adaseg/neighbours.hpp"
#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"

#include <Eigen/Core>

namespace adaseg {

// Length of the diagonal of the bounding box aligned with the cloud's principal axes (the
// paper's "minimal area" box, read as the PCA-aligned one: rotating the cloud leaves it
// unchanged, unlike an axis-aligned box).
double bounding_box_diagonal(const Points& points);

// Eq. 1: alpha0 = diagonal / cbrt(N).
double initial_radius(const Points& points);

// Weiszfeld's iteration for argmin_m sum_i ||m - p_i|| over all points, O(N) per iteration.
// Points the iterate lands on are left out of that iteration's weights (Vardi-Zhang guard).
Eigen::Vector3d geometric_median(const Points& points, int max_iterations = 200);

struct NeighbourhoodRadius {
  double initial = 0;          // alpha0, Eq. 1
  double radius = 0;           // alpha after Eq. 3's iteration
  Eigen::Index median_point = 0;  // mp: the data point nearest the geometric median (Eq. 2)
  int iterations = 0;
  std::size_t median_neighbours = 0;  // K = |FDN(mp)| at the final alpha
};

struct NeighbourhoodRadiusParams {
  // phi's width on the 1 - |cos| scale (see docs/algorithm.md, Eq. 3): 1 - cos 20 degrees.
  double normal_weight_width = 0.06030737921409157;
  int max_iterations = 50;
  // Fewer neighbours than this at mp (a sparse or uneven cloud): alpha is doubled until met.
  std::size_t min_neighbours = 8;
};

// Eqs. 1-3: alpha_i = alpha_{i-1} + dL, dL = (1/K) sum w_i r_i / sum w_i over FDN(mp),
// w_i = theta(r_i) phi(n_mp, n_i), until K = |FDN(mp)| stops changing. Normals here are PCA
// normals at radius alpha0. Reports the fraction of max_iterations done and polls for
// cancellation between normals: where FDN(mp) holds most of the cloud this stage costs N^2.
NeighbourhoodRadius neighbourhood_radius(const NeighbourIndex& index,
                                         const NeighbourhoodRadiusParams& params,
                                         Execution& execution);

}  // namespace adaseg
