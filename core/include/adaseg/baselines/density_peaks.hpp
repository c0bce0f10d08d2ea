// The paper's second comparator: clustering by fast search and find of density peaks
// (Rodriguez & Laio, Science 2014).
//
// - Density rho_i over the neighbours closer than the cutoff distance d_c (itself excluded):
//   the Gaussian kernel sum_j exp(-(d_ij / d_c)^2), or the cutoff kernel (their count).
// - delta_i: the distance to the nearest denser point (densities ranked as the core's
//   density_rank does, ties by index; the densest point gets its largest distance to any
//   point), with the core's diversity(): neighbourhoods at d_c first, the kd-tree for the rest.
// - The `centres` points of largest gamma = rho * delta are the cluster centres (the densest
//   point always is one: it has no denser point to follow). Every other point, in order of
//   decreasing density, takes the label of its nearest denser point.
// - No halo: every point gets a label 0..centres-1 (in order of decreasing gamma).
// Every step is a neighbour or tree search per point: nothing is O(N^2). Deterministic for any
// thread count.
#pragma once

#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace adaseg {

enum class DensityKernel { Gaussian, Cutoff };

struct DensityPeaksParams {
  double cutoff = 0;          // d_c, > 0
  std::size_t centres = 2;    // Num, >= 1
  DensityKernel kernel = DensityKernel::Gaussian;
  int threads = 0;
};

struct DensityPeaksResult {
  std::vector<int> labels;
  std::vector<std::uint32_t> centres;  // point indices, by decreasing gamma
  Eigen::VectorXd density, delta;
  std::vector<std::int64_t> nearest_denser;  // -1 for the densest point
};

// Throws std::invalid_argument for a non-positive cutoff, no centres, or fewer points than
// centres.
DensityPeaksResult density_peaks(const Points& points, const DensityPeaksParams& params,
                                 const ProgressCallback& progress = {});

}  // namespace adaseg
