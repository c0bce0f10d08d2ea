#include "adaseg/neighbours.hpp"

#include "adaseg/parallel.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace adaseg {
namespace {

// nanoflann's dataset adaptor: one row of the N x 3 matrix per point.
struct PointsAdaptor {
  const Points& points;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points.rows()); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points(i, d); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                                   PointsAdaptor, 3, std::uint32_t>;

// Result sets for nanoflann's findNeighbors: they receive squared distances.
struct CollectWithin {
  double squared_radius;
  std::vector<std::uint32_t>& out;
  std::size_t size() const { return out.size(); }
  bool full() const { return true; }
  bool addPoint(double squared_distance, std::uint32_t index) {
    if (squared_distance < squared_radius) out.push_back(index);
    return true;
  }
  double worstDist() const { return squared_radius; }
};

struct CountWithin {
  double squared_radius;
  std::size_t count = 0;
  std::size_t size() const { return count; }
  bool full() const { return true; }
  bool addPoint(double squared_distance, std::uint32_t) {
    if (squared_distance < squared_radius) ++count;
    return true;
  }
  double worstDist() const { return squared_radius; }
};

// Nearest accepted point: the best distance so far bounds the search, so the tree prunes.
struct NearestWhere {
  const std::function<bool(std::uint32_t)>& accept;
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t best_index = 0;
  bool found = false;
  std::size_t size() const { return found ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(double squared_distance, std::uint32_t index) {
    if (squared_distance < best && accept(index)) {
      best = squared_distance;
      best_index = index;
      found = true;
    }
    return true;
  }
  double worstDist() const { return best; }
};

}  // namespace

struct NeighbourIndex::Tree {
  PointsAdaptor adaptor;
  KdTree tree;
  explicit Tree(const Points& points)
      : adaptor{points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

NeighbourIndex::NeighbourIndex(const Points& points)
    : points_(points), tree_(std::make_unique<Tree>(points)) {}

NeighbourIndex::~NeighbourIndex() = default;

void NeighbourIndex::within(const double* query, double radius,
                            std::vector<std::uint32_t>& out) const {
  out.clear();
  CollectWithin result{radius * radius, out};
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams(32, 0.0f, false));
}

std::size_t NeighbourIndex::count_within(const double* query, double radius) const {
  CountWithin result{radius * radius};
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams(32, 0.0f, false));
  return result.count;
}

std::uint32_t NeighbourIndex::nearest(const double* query) const {
  static const std::function<bool(std::uint32_t)> any = [](std::uint32_t) { return true; };
  NearestWhere result{any};
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  return result.best_index;
}

double NeighbourIndex::nearest_distance_where(
    const double* query, const std::function<bool(std::uint32_t)>& accept) const {
  NearestWhere result{accept};
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  return result.found ? std::sqrt(result.best) : std::numeric_limits<double>::infinity();
}

double Neighbourhoods::mean_size() const {
  const std::size_t n = point_count();
  return n ? static_cast<double>(indices.size()) / static_cast<double>(n) : 0.0;
}

Neighbourhoods radius_neighbourhoods(const NeighbourIndex& index, double radius,
                                     Execution& execution) {
  const Points& points = index.points();
  const std::size_t n = static_cast<std::size_t>(points.rows());
  // Groups of consecutive points (close in space when the points are in spatial order) share
  // one tree search: the ball of radius alpha + e around the group's centre, e its
  // half-diagonal, holds every neighbour of every point of the group, and each point then
  // keeps the candidates within alpha. The sets are exactly those of one search per point;
  // each group writes its own buffer, so the result does not depend on the threads.
  constexpr std::size_t group = 128;
  const std::size_t groups = (n + group - 1) / group;
  std::vector<std::vector<std::uint32_t>> block_indices(groups);
  Neighbourhoods result;
  result.radius = radius;
  result.offsets.assign(n + 1, 0);
  const double squared_radius = radius * radius;
  parallel_for(groups, execution, [&](std::size_t g) {
    thread_local std::vector<std::uint32_t> candidates;
    thread_local std::vector<double> candidate_xyz;
    auto& out = block_indices[g];
    const std::size_t first = g * group, last = std::min(n, first + group);
    const Eigen::RowVector3d low = points.middleRows(first, last - first).colwise().minCoeff();
    const Eigen::RowVector3d high = points.middleRows(first, last - first).colwise().maxCoeff();
    const Eigen::RowVector3d centre = (low + high) / 2;
    const double extent = (high - low).norm() / 2;
    if (extent > radius) {  // a jump of the curve: the group is spread out
      for (std::size_t i = first; i < last; ++i) {
        index.within(points.row(i).data(), radius, candidates);
        result.offsets[i + 1] = candidates.size();
        out.insert(out.end(), candidates.begin(), candidates.end());
      }
      return;
    }
    index.within(centre.data(), radius + extent, candidates);
    // About (alpha / (alpha + e))^2 of the candidates are neighbours, on a surface.
    const double kept = radius / (radius + extent);
    out.reserve(static_cast<std::size_t>(1.3 * kept * kept * static_cast<double>(candidates.size()) *
                                         static_cast<double>(last - first)));
    candidate_xyz.resize(3 * candidates.size());
    for (std::size_t k = 0; k < candidates.size(); ++k)
      for (int d = 0; d < 3; ++d) candidate_xyz[3 * k + d] = points(candidates[k], d);
    for (std::size_t i = first; i < last; ++i) {
      const double x = points(i, 0), y = points(i, 1), z = points(i, 2);
      const std::size_t before = out.size();
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        const double dx = candidate_xyz[3 * k] - x, dy = candidate_xyz[3 * k + 1] - y,
                     dz = candidate_xyz[3 * k + 2] - z;
        if (dx * dx + dy * dy + dz * dz < squared_radius) out.push_back(candidates[k]);
      }
      result.offsets[i + 1] = out.size() - before;
    }
  });
  const std::size_t blocks = groups;
  std::partial_sum(result.offsets.begin(), result.offsets.end(), result.offsets.begin());
  result.indices.resize(result.offsets.back());
  std::vector<std::uint64_t> block_start(blocks + 1, 0);
  for (std::size_t b = 0; b < blocks; ++b) block_start[b + 1] = block_start[b] + block_indices[b].size();
  // Packing is quick next to the search: no progress of its own.
#pragma omp parallel for schedule(static) num_threads(execution.threads())
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
    std::copy(block_indices[b].begin(), block_indices[b].end(),
              result.indices.begin() + static_cast<std::ptrdiff_t>(block_start[b]));
    std::vector<std::uint32_t>().swap(block_indices[b]);
  }
  return result;
}

namespace {
// Spreads the low 21 bits of v so that two zero bits follow each one.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::uint32_t> spatial_order(const Points& points) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  const Eigen::RowVector3d low = points.colwise().minCoeff();
  const Eigen::RowVector3d extent = points.colwise().maxCoeff() - low;
  const double scale = extent.maxCoeff() > 0 ? ((1 << 21) - 1) / extent.maxCoeff() : 0.0;
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (int d = 0; d < 3; ++d)
      c |= spread_bits(static_cast<std::uint64_t>((points(i, d) - low[d]) * scale)) << d;
    code[i] = c;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace adaseg
