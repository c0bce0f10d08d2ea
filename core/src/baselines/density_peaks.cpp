#include "adaseg/baselines/density_peaks.hpp"

#include "adaseg/diversity.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace adaseg {

DensityPeaksResult density_peaks(const Points& points, const DensityPeaksParams& params,
                                 const ProgressCallback& progress) {
  const std::size_t n = static_cast<std::size_t>(points.rows());
  if (!(params.cutoff > 0) || !std::isfinite(params.cutoff))
    throw std::invalid_argument("density_peaks: cutoff must be > 0; got " + std::to_string(params.cutoff));
  if (params.centres < 1 || params.centres > n)
    throw std::invalid_argument("density_peaks: centres must be in [1, " + std::to_string(n) +
                                "]; got " + std::to_string(params.centres));
  if (!points.allFinite())
    throw std::invalid_argument("density_peaks: every coordinate must be finite");
  Execution execution(params.threads, progress);
  const NeighbourIndex index(points);
  execution.begin_stage("neighbours");
  const Neighbourhoods hoods = radius_neighbourhoods(index, params.cutoff, execution);

  DensityPeaksResult result;
  result.density.resize(static_cast<Eigen::Index>(n));
  execution.begin_stage("density");
  const double scale = 1.0 / (params.cutoff * params.cutoff);
  parallel_for(n, execution, [&](std::size_t i) {
    double rho = 0;
    for (const std::uint32_t* j = hoods.begin(i); j != hoods.end(i); ++j) {
      if (*j == i) continue;
      rho += params.kernel == DensityKernel::Cutoff
                 ? 1.0
                 : std::exp(-(points.row(*j) - points.row(static_cast<Eigen::Index>(i))).squaredNorm() * scale);
    }
    result.density[static_cast<Eigen::Index>(i)] = rho;
  });
  const std::vector<std::uint32_t> rank = density_rank(result.density);

  execution.begin_stage("delta");
  result.delta = diversity(index, hoods, rank, execution);
  result.nearest_denser.assign(n, -1);
  parallel_for(n, execution, [&](std::size_t i) {
    const std::uint32_t own = rank[i];
    if (own == 0) return;
    double best = std::numeric_limits<double>::infinity();
    std::int64_t best_index = -1;
    for (const std::uint32_t* j = hoods.begin(i); j != hoods.end(i); ++j) {
      if (rank[*j] >= own) continue;
      const double d = (points.row(*j) - points.row(static_cast<Eigen::Index>(i))).squaredNorm();
      if (d < best || (d == best && *j < best_index)) {
        best = d;
        best_index = *j;
      }
    }
    if (best_index < 0) {
      std::uint32_t found = 0;
      index.nearest_where(points.row(static_cast<Eigen::Index>(i)).data(),
                          [&](std::uint32_t j) { return rank[j] < own; }, found);
      best_index = found;
    }
    result.nearest_denser[i] = best_index;
  });

  // Centres: largest gamma, ties by density rank; the densest point always.
  std::vector<std::uint32_t> by_gamma(n);
  std::iota(by_gamma.begin(), by_gamma.end(), 0u);
  const auto gamma = [&](std::uint32_t i) {
    return result.density[i] * result.delta[i];
  };
  std::sort(by_gamma.begin(), by_gamma.end(), [&](std::uint32_t a, std::uint32_t b) {
    return gamma(a) > gamma(b) || (gamma(a) == gamma(b) && rank[a] < rank[b]);
  });
  result.centres.assign(by_gamma.begin(), by_gamma.begin() + static_cast<std::ptrdiff_t>(params.centres));
  std::vector<std::uint32_t> by_density(n);
  for (std::size_t i = 0; i < n; ++i) by_density[rank[i]] = static_cast<std::uint32_t>(i);
  if (std::find(result.centres.begin(), result.centres.end(), by_density[0]) == result.centres.end())
    result.centres.back() = by_density[0];

  result.labels.assign(n, -1);
  for (std::size_t c = 0; c < result.centres.size(); ++c) result.labels[result.centres[c]] = static_cast<int>(c);
  for (const std::uint32_t i : by_density)
    if (result.labels[i] == -1) result.labels[i] = result.labels[static_cast<std::size_t>(result.nearest_denser[i])];
  return result;
}

}  // namespace adaseg
