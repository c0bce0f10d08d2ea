#include "adaseg/baselines/region_growing_rabbani.hpp"

#include "adaseg/moments.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>
#include <string>

namespace adaseg {

void knn_normals(const Points& points, std::size_t k, Normals& normals, Eigen::VectorXd& curvature,
                 Execution& execution) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  const NeighbourIndex index(points);
  normals.resize(static_cast<Eigen::Index>(n), 3);
  curvature.resize(static_cast<Eigen::Index>(n));
  execution.begin_stage("normals");
  parallel_for(n, execution, [&](std::size_t i) {
    thread_local std::vector<std::uint32_t> neighbours;
    index.nearest_k(points.row(static_cast<Eigen::Index>(i)).data(), k, neighbours);
    const Moments m = moments_of(points, neighbours.data(), neighbours.data() + neighbours.size());
    const double sum = m.eigenvalues.sum();
    normals.row(static_cast<Eigen::Index>(i)) = m.smallest_axis.transpose();
    curvature[static_cast<Eigen::Index>(i)] = sum > 0 ? m.eigenvalues[0] / sum : 0.0;
  });
}

std::vector<int> grow_rabbani(const Points& points, const Normals& normals,
                              const Eigen::VectorXd& curvature, const RabbaniParams& params) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  if (normals.rows() != points.rows() || curvature.size() != points.rows())
    throw std::invalid_argument("grow_rabbani: normals and curvature must have one row per point");
  if (!(params.angle_degrees > 0 && params.angle_degrees < 180))
    throw std::invalid_argument("region_growing_rabbani: angle_degrees must be in (0, 180); got " +
                                std::to_string(params.angle_degrees));
  const double cos_threshold = std::cos(params.angle_degrees * M_PI / 180.0);
  const NeighbourIndex index(points);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return curvature[a] < curvature[b];
  });
  std::vector<int> region(n, -1);
  std::vector<std::size_t> region_size;
  std::vector<std::uint32_t> neighbours;
  std::deque<std::uint32_t> queue;
  for (const std::uint32_t start : order) {
    if (region[start] != -1) continue;
    const int id = static_cast<int>(region_size.size());
    std::size_t size = 1;
    region[start] = id;
    queue.assign(1, start);
    while (!queue.empty()) {
      const std::uint32_t current = queue.front();
      queue.pop_front();
      index.nearest_k(points.row(current).data(), params.growing_neighbours, neighbours);
      for (const std::uint32_t q : neighbours) {
        if (region[q] != -1) continue;
        const double dot = std::abs(normals.row(current).dot(normals.row(q)));
        if (dot < cos_threshold) continue;
        region[q] = id;
        ++size;
        if (!(curvature[q] > params.curvature_threshold)) queue.push_back(q);
      }
    }
    region_size.push_back(size);
  }
  // Drop regions outside the size limits; number the rest in the order they were started.
  std::vector<int> renumber(region_size.size(), -1);
  int next = 0;
  for (std::size_t r = 0; r < region_size.size(); ++r)
    if (region_size[r] >= params.min_cluster_size && region_size[r] <= params.max_cluster_size)
      renumber[r] = next++;
  for (auto& label : region) label = renumber[static_cast<std::size_t>(label)];
  return region;
}

RabbaniResult region_growing_rabbani(const Points& points, const RabbaniParams& params,
                                     const ProgressCallback& progress) {
  if (points.rows() < 3)
    throw std::invalid_argument("region_growing_rabbani: needs at least 3 points; got " +
                                std::to_string(points.rows()));
  if (params.normal_neighbours < 3 || params.growing_neighbours < 1)
    throw std::invalid_argument("region_growing_rabbani: normal_neighbours must be >= 3 and "
                                "growing_neighbours >= 1");
  if (!points.allFinite())
    throw std::invalid_argument("region_growing_rabbani: every coordinate must be finite");
  Execution execution(params.threads, progress);
  RabbaniResult result;
  knn_normals(points, params.normal_neighbours, result.normals, result.curvature, execution);
  execution.begin_stage("growing");
  result.labels = grow_rabbani(points, result.normals, result.curvature, params);
  execution.report(1.0);
  int top = -1;
  for (int l : result.labels) top = std::max(top, l);
  result.segment_count = static_cast<std::size_t>(top + 1);
  return result;
}

}  // namespace adaseg
