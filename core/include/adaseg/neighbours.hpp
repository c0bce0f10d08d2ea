// Neighbour search, built once and shared by every stage: a kd-tree (nanoflann) over the
// points, and the fixed-distance neighbourhoods FDN(p) = { q : ||p - q|| < alpha } of every
// point as one compact list (32-bit indices, one allocation).
#pragma once

#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace adaseg {

class NeighbourIndex {
 public:
  // Keeps a reference to points: they must outlive the index.
  explicit NeighbourIndex(const Points& points);
  ~NeighbourIndex();
  NeighbourIndex(const NeighbourIndex&) = delete;
  NeighbourIndex& operator=(const NeighbourIndex&) = delete;

  const Points& points() const { return points_; }
  // Indices of all points strictly closer than radius to query (in the tree's order).
  void within(const double* query, double radius, std::vector<std::uint32_t>& out) const;
  // Number of points strictly closer than radius to query.
  std::size_t count_within(const double* query, double radius) const;
  // The nearest point to query.
  std::uint32_t nearest(const double* query) const;
  // Distance from query to the nearest point for which accept(index) holds; infinity if none.
  double nearest_distance_where(const double* query,
                                const std::function<bool(std::uint32_t)>& accept) const;
  // The nearest point for which accept(index) holds, its distance in *distance (when given);
  // returns false (and *distance = infinity) when there is none.
  bool nearest_where(const double* query, const std::function<bool(std::uint32_t)>& accept,
                     std::uint32_t& index, double* distance = nullptr) const;
  // The k nearest points to query (fewer when the cloud is smaller), nearest first, query's
  // own point included when it is one of the points; equal distances by index.
  void nearest_k(const double* query, std::size_t k, std::vector<std::uint32_t>& out) const;

 private:
  struct Tree;
  const Points& points_;
  std::unique_ptr<Tree> tree_;
};

// FDN(p) for every point, p itself included, as compressed rows (each row in the kd-tree's
// order, which depends only on the points).
struct Neighbourhoods {
  std::vector<std::uint64_t> offsets;  // size N + 1
  std::vector<std::uint32_t> indices;
  double radius = 0;

  std::size_t point_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t size(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
  const std::uint32_t* begin(std::size_t i) const { return indices.data() + offsets[i]; }
  const std::uint32_t* end(std::size_t i) const { return indices.data() + offsets[i + 1]; }
  double mean_size() const;
};

// One radius search per point, in parallel; the only full neighbour pass of the pipeline.
Neighbourhoods radius_neighbourhoods(const NeighbourIndex& index, double radius,
                                     Execution& execution);

// A permutation (order[k] = original index of the k-th point) along a Morton curve, so that
// points close in space are close in memory. Depends only on the geometry (ties by index).
std::vector<std::uint32_t> spatial_order(const Points& points);

}  // namespace adaseg
