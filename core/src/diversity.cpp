#include "adaseg/diversity.hpp"

#include "adaseg/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace adaseg {

std::vector<std::uint32_t> density_rank(const Eigen::VectorXd& density) {
  const std::size_t n = static_cast<std::size_t>(density.size());
  std::vector<std::uint32_t> order(n), rank(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return density[a] > density[b] || (density[a] == density[b] && a < b);
  });
  for (std::size_t k = 0; k < n; ++k) rank[order[k]] = static_cast<std::uint32_t>(k);
  return rank;
}

Eigen::VectorXd diversity(const NeighbourIndex& index, const Neighbourhoods& neighbourhoods,
                          const std::vector<std::uint32_t>& rank, Execution& execution) {
  const Points& points = index.points();
  const std::size_t n = neighbourhoods.point_count();
  Eigen::VectorXd delta(static_cast<Eigen::Index>(n));
  parallel_for(n, execution, [&](std::size_t i) {
    double best = std::numeric_limits<double>::infinity();
    for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j)
      if (rank[*j] < rank[i]) best = std::min(best, (points.row(*j) - points.row(i)).squaredNorm());
    if (std::isfinite(best)) {
      best = std::sqrt(best);
    } else if (rank[i] == 0) {
      // Eq. 6: the densest point.
      best = 0;
      for (std::size_t j = 0; j < n; ++j) best = std::max(best, (points.row(j) - points.row(i)).squaredNorm());
      best = std::sqrt(best);
    } else {
      // A local peak: nothing denser within alpha. The tree finds the nearest denser point.
      const std::uint32_t own = rank[i];
      best = index.nearest_distance_where(points.row(i).data(),
                                          [&](std::uint32_t j) { return rank[j] < own; });
    }
    delta[static_cast<Eigen::Index>(i)] = best;
  });
  return delta;
}

Eigen::VectorXd seed_score(const Eigen::VectorXd& density, const Eigen::VectorXd& diversity) {
  return density.array().log() + diversity.array().log();
}

std::vector<std::uint32_t> seed_order(const Eigen::VectorXd& score,
                                      const std::vector<std::uint32_t>& rank) {
  std::vector<std::uint32_t> order(static_cast<std::size_t>(score.size()));
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return score[a] > score[b] || (score[a] == score[b] && rank[a] < rank[b]);
  });
  return order;
}

}  // namespace adaseg
