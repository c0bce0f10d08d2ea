// Diversity delta (Eqs. 5-6) and the seed score and order (Eq. 7).
#pragma once

#include "adaseg/neighbours.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace adaseg {

// The points ranked by density, densest first; equal densities by index, so the order is
// total and deterministic. rank[i] = position of point i.
std::vector<std::uint32_t> density_rank(const Eigen::VectorXd& density);

// Eq. 5: delta_i = distance to the nearest point ranked above i (denser). Most points find
// it in FDN(p_i); the rest (local density peaks) search the tree with that predicate.
// Eq. 6: the densest point gets its largest distance to any point.
Eigen::VectorXd diversity(const NeighbourIndex& index, const Neighbourhoods& neighbourhoods,
                          const std::vector<std::uint32_t>& rank, Execution& execution);

// Eq. 7: sp_i = log rho_i + log delta_i.
Eigen::VectorXd seed_score(const Eigen::VectorXd& density, const Eigen::VectorXd& diversity);

// S_L: all points by descending score; equal scores by density rank.
std::vector<std::uint32_t> seed_order(const Eigen::VectorXd& score,
                                      const std::vector<std::uint32_t>& rank);

}  // namespace adaseg
