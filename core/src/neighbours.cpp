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

bool NeighbourIndex::nearest_where(const double* query,
                                   const std::function<bool(std::uint32_t)>& accept,
                                   std::uint32_t& index, double* distance) const {
  NearestWhere result{accept};
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  if (distance) *distance = result.found ? std::sqrt(result.best) : std::numeric_limits<double>::infinity();
  if (result.found) index = result.best_index;
  return result.found;
}

void NeighbourIndex::nearest_k(const double* query, std::size_t k,
                               std::vector<std::uint32_t>& out) const {
  const std::size_t n = static_cast<std::size_t>(points_.rows());
  k = std::min(k, n);
  out.resize(k);
  if (k == 0) return;
  std::vector<double> squared(k);
  nanoflann::KNNResultSet<double, std::uint32_t> result(k);
  result.init(out.data(), squared.data());
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  out.resize(result.size());
  squared.resize(result.size());
  // Ties in a deterministic order whatever the tree's traversal.
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return squared[a] < squared[b] || (squared[a] == squared[b] && out[a] < out[b]);
  });
  std::vector<std::uint32_t> sorted(out.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = out[order[i]];
  out.swap(sorted);
}

double Neighbourhoods::mean_size() const {
  const std::size_t n = point_count();
  return n ? static_cast<double>(indices.size()) / static_cast<double>(n) : 0.0;
}

namespace {

// The neighbours closer than radius of every point of the group [first, last): with rows ==
// nullptr their counts go to counts[i]; else each point's are written at rows[offsets[i]].
// Consecutive points (close in space when the points are in spatial order) share one tree
// search: the ball of radius alpha + e around the group's centre, e its half-diagonal, holds
// every neighbour of every point of the group, and each point keeps the candidates within
// alpha. The sets are exactly those of one search per point. The filter is branch-free (a
// candidate is written, then kept or overwritten), so it runs at the speed of the arithmetic.
void group_neighbours(const NeighbourIndex& index, std::size_t first, std::size_t last,
                      double radius, std::uint64_t* counts, const std::uint64_t* offsets,
                      std::uint32_t* rows) {
  thread_local std::vector<std::uint32_t> candidates, kept;
  thread_local std::vector<double> candidate_xyz;
  const Points& points = index.points();
  const Eigen::RowVector3d low = points.middleRows(first, last - first).colwise().minCoeff();
  const Eigen::RowVector3d high = points.middleRows(first, last - first).colwise().maxCoeff();
  const Eigen::RowVector3d centre = (low + high) / 2;
  const double extent = (high - low).norm() / 2;
  if (extent > radius) {  // a jump of the curve: the group is spread out
    for (std::size_t i = first; i < last; ++i) {
      index.within(points.row(i).data(), radius, candidates);
      if (rows) std::copy(candidates.begin(), candidates.end(), rows + offsets[i]);
      else counts[i] = candidates.size();
    }
    return;
  }
  index.within(centre.data(), radius + extent, candidates);
  const std::size_t c = candidates.size();
  candidate_xyz.resize(3 * c);
  kept.resize(c);
  for (std::size_t k = 0; k < c; ++k)
    for (int d = 0; d < 3; ++d) candidate_xyz[3 * k + d] = points(candidates[k], d);
  const double squared_radius = radius * radius;
  for (std::size_t i = first; i < last; ++i) {
    const double x = points(i, 0), y = points(i, 1), z = points(i, 2);
    std::size_t count = 0;
    for (std::size_t k = 0; k < c; ++k) {
      const double dx = candidate_xyz[3 * k] - x, dy = candidate_xyz[3 * k + 1] - y,
                   dz = candidate_xyz[3 * k + 2] - z;
      kept[count] = candidates[k];
      count += dx * dx + dy * dy + dz * dz < squared_radius;
    }
    if (rows) std::copy(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(count), rows + offsets[i]);
    else counts[i] = count;
  }
}

}  // namespace

Neighbourhoods radius_neighbourhoods(const NeighbourIndex& index, double radius,
                                     Execution& execution) {
  const std::size_t n = static_cast<std::size_t>(index.points().rows());
  constexpr std::size_t group = 16;
  const std::size_t groups = (n + group - 1) / group;
  Neighbourhoods result;
  result.radius = radius;
  result.offsets.assign(n + 1, 0);
  // Two passes, counting then filling the one allocation in place: no per-thread buffers to
  // copy, and each row's order is the candidates' order, whatever the thread count.
  execution.begin_part(0.0, 0.5);
  parallel_for(groups, execution, [&](std::size_t g) {
    group_neighbours(index, g * group, std::min(n, (g + 1) * group), radius,
                     result.offsets.data() + 1, nullptr, nullptr);
  });
  std::partial_sum(result.offsets.begin(), result.offsets.end(), result.offsets.begin());
  result.indices.resize(result.offsets.back());
  execution.begin_part(0.5, 1.0);
  parallel_for(groups, execution, [&](std::size_t g) {
    group_neighbours(index, g * group, std::min(n, (g + 1) * group), radius, nullptr,
                     result.offsets.data(), result.indices.data());
  });
  execution.begin_part(0.0, 1.0);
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
