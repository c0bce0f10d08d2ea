// The paper's first comparator: smoothness-constrained region growing (Rabbani, van den
// Heuvel & Vosselman 2006) as PCL's pcl::RegionGrowing does it.
//
// - Normals and curvature by PCA over the normal_neighbours nearest points (the point itself
//   included): the normal is the smallest axis, curvature = l0 / (l0 + l1 + l2).
// - Points are visited in ascending curvature (ties by index); each point not yet in a region
//   starts one. A region grows from a queue of seeds: every one of the growing_neighbours
//   nearest points of the current seed that is in no region joins when the angle between its
//   normal and the current seed's normal is below angle_degrees (normals unoriented: |cos|);
//   it becomes a further seed when its curvature is not above curvature_threshold.
// - Regions smaller than min_cluster_size (or larger than max_cluster_size) are dropped: their
//   points get label -1. The rest are numbered 0.. in the order they were started.
// Defaults are PCL's region-growing tutorial's. Deterministic: the same labels for any thread
// count (only the normals run in parallel, each point on its own).
#pragma once

#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <vector>

namespace adaseg {

struct RabbaniParams {
  std::size_t normal_neighbours = 50;
  std::size_t growing_neighbours = 30;
  double angle_degrees = 3.0;
  double curvature_threshold = 1.0;
  std::size_t min_cluster_size = 50;
  std::size_t max_cluster_size = std::numeric_limits<std::size_t>::max();
  int threads = 0;  // 0: OpenMP's default
};

struct RabbaniResult {
  std::vector<int> labels;
  std::size_t segment_count = 0;
  Normals normals;
  Eigen::VectorXd curvature;
};

// PCA normals and curvature over the k nearest points of each point.
void knn_normals(const Points& points, std::size_t k, Normals& normals, Eigen::VectorXd& curvature,
                 Execution& execution);

// Throws std::invalid_argument for fewer than 3 points, k < 3, or an angle outside (0, 180).
RabbaniResult region_growing_rabbani(const Points& points, const RabbaniParams& params = {},
                                     const ProgressCallback& progress = {});

// The growing alone, on given normals and curvature (e.g. to compare with PCL on the same ones).
std::vector<int> grow_rabbani(const Points& points, const Normals& normals,
                              const Eigen::VectorXd& curvature, const RabbaniParams& params);

}  // namespace adaseg
