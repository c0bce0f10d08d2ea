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
  // Blocks of points searched in parallel into their own buffers, then packed in order:
  // the result is the same whatever thread searched which block.
  constexpr std::size_t block = 4096;
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<std::vector<std::uint32_t>> block_indices(blocks);
  Neighbourhoods result;
  result.radius = radius;
  result.offsets.assign(n + 1, 0);
  parallel_for(blocks, execution, [&](std::size_t b) {
    std::vector<std::uint32_t> found;
    auto& out = block_indices[b];
    const std::size_t last = std::min(n, (b + 1) * block);
    for (std::size_t i = b * block; i < last; ++i) {
      // In the tree's order: deterministic, and spatially coherent like the points.
      index.within(points.row(i).data(), radius, found);
      result.offsets[i + 1] = found.size();
      out.insert(out.end(), found.begin(), found.end());
    }
  });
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
