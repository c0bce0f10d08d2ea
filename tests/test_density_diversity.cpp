// Representativeness rho (Eq. 4), density rank, diversity delta (Eqs. 5-6), seed score and
// seed order (Eq. 7).
#include "adaseg/density.hpp"
#include "adaseg/diversity.hpp"

#include "adaseg/neighbours.hpp"
#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

using namespace adaseg;
using namespace adaseg_test;

namespace {

// The kernel of Eq. 4 with bandwidth alpha / 2.
double kernel(double squared_distance, double alpha) {
  return std::exp(-squared_distance / (alpha * alpha / 4));
}

// rho_i from the definition, O(N): the truncated sum over ||p_i - p_j|| < alpha, or the
// untruncated sum over every j != i.
double rho_reference(const Points& p, Eigen::Index i, double alpha, bool truncated) {
  double sum = 1.0;
  for (Eigen::Index j = 0; j < p.rows(); ++j) {
    if (j == i) continue;
    const double d2 = squared_distance(p.row(i).data(), p.row(j).data());
    if (truncated && !(d2 < alpha * alpha)) continue;
    sum += kernel(d2, alpha);
  }
  return sum;
}

struct Stages {
  Points points;
  std::unique_ptr<NeighbourIndex> index;
  Neighbourhoods fdn;
  double alpha;
  Eigen::VectorXd rho, delta;
  std::vector<std::uint32_t> rank;
};

std::unique_ptr<Stages> run_stages(Points points, double alpha, int threads = 1) {
  auto s = std::make_unique<Stages>();
  s->points = std::move(points);
  s->alpha = alpha;
  s->index = std::make_unique<NeighbourIndex>(s->points);
  Execution execution(threads);
  s->fdn = radius_neighbourhoods(*s->index, alpha, execution);
  s->rho = representativeness(s->points, s->fdn, alpha, execution);
  s->rank = density_rank(s->rho);
  s->delta = diversity(*s->index, s->fdn, s->rank, execution);
  return s;
}

// Eqs. 5-6 by brute force: the distance to the nearest point of strictly higher rank (a
// smaller rank number); for the top-ranked point, the largest distance to any point.
Eigen::VectorXd diversity_reference(const Points& p, const std::vector<std::uint32_t>& rank) {
  Eigen::VectorXd delta(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity(), farthest = 0;
    for (Eigen::Index j = 0; j < p.rows(); ++j) {
      const double d2 = squared_distance(p.row(i).data(), p.row(j).data());
      farthest = std::max(farthest, d2);
      if (rank[j] < rank[i]) best = std::min(best, d2);
    }
    delta[i] = std::sqrt(rank[i] == 0 ? farthest : best);
  }
  return delta;
}

Points three_blobs(std::size_t per_blob, std::uint64_t seed) {
  return gaussian_blobs({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(0, 10, 3)},
                        per_blob, 0.3, seed);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// representativeness (Eq. 4)

TEST(Representativeness, RegularPlanarGridByHand) {
  // Planar lattice, spacing h = 1, alpha = 2.7: an interior point's rho is 1 plus the
  // kernel over the lattice offsets (a, b) != 0 with a^2 + b^2 < alpha^2, computed here
  // from the definition. Offsets within alpha reach 2 lattice steps, so points 2 or more
  // steps from every edge are interior.
  const double alpha = 2.7;
  const auto s = run_stages(grid(20, 15, 1, 1.0), alpha);
  double expected = 1.0;
  for (int a = -3; a <= 3; ++a)
    for (int b = -3; b <= 3; ++b) {
      const double d2 = a * a + b * b;
      if (d2 > 0 && d2 < alpha * alpha) expected += std::exp(-d2 / (alpha * alpha / 4));
    }
  int interior = 0;
  for (Eigen::Index i = 0; i < s->points.rows(); ++i) {
    const double x = s->points(i, 0), y = s->points(i, 1);
    if (x < 2 || x > 17 || y < 2 || y > 12) {
      EXPECT_LT(s->rho[i], expected);  // border points miss some neighbours
      continue;
    }
    ++interior;
    EXPECT_NEAR(s->rho[i], expected, 1e-12) << "point " << i;
  }
  EXPECT_EQ(interior, 16 * 11);
  // The hand sum itself: lattice offsets with a^2 + b^2 in {1, 2, 4, 5} (4, 4, 4 and 8 of
  // them; 8 > alpha^2 = 7.29 is out), h^2 = alpha^2 / 4 = 1.8225:
  // 1 + 4 e^{-1/h^2} + 4 e^{-2/h^2} + 4 e^{-4/h^2} + 8 e^{-5/h^2} = 5.6060627944...
  const double h2 = alpha * alpha / 4;
  EXPECT_NEAR(expected,
              1 + 4 * std::exp(-1 / h2) + 4 * std::exp(-2 / h2) + 4 * std::exp(-4 / h2) +
                  8 * std::exp(-5 / h2),
              1e-14);
  EXPECT_NEAR(expected, 5.606062794453984, 1e-12);
}

TEST(Representativeness, CubicGridByHand) {
  const double alpha = 1.9;
  const auto s = run_stages(grid(8, 8, 8, 1.0), alpha);
  double expected = 1.0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        const double d2 = a * a + b * b + c * c;  // 0, 1, 2 or 3: all < 1.9^2 = 3.61
        if (d2 > 0) expected += std::exp(-d2 / (alpha * alpha / 4));
      }
  const Eigen::Index interior = 3 + 8 * 3 + 64 * 4;  // (3, 3, 4)
  EXPECT_NEAR(s->rho[interior], expected, 1e-12);
}

TEST(Representativeness, MatchesTruncatedSumOnRandomClouds) {
  for (std::uint64_t seed : {1u, 2u}) {
    Points p(3000, 3);
    p.topRows(2000) = uniform_box(2000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.2), seed);
    p.bottomRows(1000) = gaussian_blobs({Eigen::Vector3d(0.5, 0.5, 0.1)}, 1000, 0.05, seed + 7);
    const double alpha = 0.06;
    const auto s = run_stages(p, alpha);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      const double reference = rho_reference(p, i, alpha, true);
      ASSERT_NEAR(s->rho[i], reference, 1e-12 * reference) << "point " << i;
    }
  }
}

TEST(Representativeness, TruncationLosesOnlyTheKernelTail) {
  // Untruncated vs truncated at alpha. Two bounds:
  //  (a) rigorous, per point: 0 <= rho_full - rho <= e^-4 (N - |FDN|), since every dropped
  //      term has distance >= alpha and so a kernel value <= e^-4;
  //  (b) for a uniform planar density the kernel's mass beyond alpha is a fraction
  //      P(chi^2_2 >= 8) = e^-4 = 0.0183 of its total; for interior points of a dense uniform
  //      square (more than 2 alpha from the edges) the relative loss
  //      (rho_full - rho) / (rho_full - 1) is tested to average within 10% of e^-4 (the
  //      sampling of ~40 neighbours makes it ~4% high here) and, point by point, to stay
  //      below 4 e^-4 (sampling fluctuation reaches ~3 e^-4).
  const Points p = uniform_box(3000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0), 3);
  const double alpha = 0.065;  // about 40 points per FDN
  const auto s = run_stages(p, alpha);
  const double tail = std::exp(-4.0);
  double loss_sum = 0, max_relative = 0;
  int interior = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double full = rho_reference(p, i, alpha, false);
    const double lost = full - s->rho[i];
    ASSERT_GE(lost, -1e-12 * full);
    ASSERT_LE(lost, tail * static_cast<double>(p.rows() - static_cast<Eigen::Index>(s->fdn.size(i))));
    const double x = p(i, 0), y = p(i, 1);
    if (x > 2 * alpha && x < 1 - 2 * alpha && y > 2 * alpha && y < 1 - 2 * alpha) {
      const double relative = lost / (full - 1);
      max_relative = std::max(max_relative, relative);
      loss_sum += relative;
      ++interior;
    }
  }
  ASSERT_GT(interior, 1500);
  EXPECT_NEAR(loss_sum / interior, tail, 0.10 * tail);
  EXPECT_LT(max_relative, 4 * tail);
}

TEST(Representativeness, SameWithTwoThreads) {
  const Points p = uniform_box(6000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.1), 4);
  const auto a = run_stages(p, 0.04, 1), b = run_stages(p, 0.04, 2);
  EXPECT_EQ(a->rho, b->rho);
  EXPECT_EQ(a->delta, b->delta);
}

// ---------------------------------------------------------------------------------------
// density_rank

TEST(DensityRank, TotalOrderWithTiesByIndex) {
  Eigen::VectorXd rho(8);
  rho << 2.0, 5.0, 2.0, 7.0, 5.0, 1.0, 7.0, 2.0;
  const std::vector<std::uint32_t> rank = density_rank(rho);
  // Densest first, equal densities by index: 3 (7), 6 (7), 1 (5), 4 (5), 0, 2, 7 (2), 5 (1).
  const std::vector<std::uint32_t> expected = {4, 2, 5, 0, 3, 7, 1, 6};
  EXPECT_EQ(rank, expected);
}

TEST(DensityRank, IsAPermutationConsistentWithDensity) {
  // Many ties: densities drawn from a handful of values.
  std::mt19937_64 engine(5);
  std::uniform_int_distribution<int> pick(0, 9);
  Eigen::VectorXd rho(2000);
  for (Eigen::Index i = 0; i < rho.size(); ++i) rho[i] = 1.0 + 0.5 * pick(engine);
  const std::vector<std::uint32_t> rank = density_rank(rho);
  std::vector<std::uint32_t> order(rank.size());
  std::vector<bool> seen(rank.size(), false);
  for (std::size_t i = 0; i < rank.size(); ++i) {
    ASSERT_LT(rank[i], rank.size());
    ASSERT_FALSE(seen[rank[i]]);
    seen[rank[i]] = true;
    order[rank[i]] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::uint32_t a = order[k - 1], b = order[k];
    ASSERT_TRUE(rho[a] > rho[b] || (rho[a] == rho[b] && a < b)) << "position " << k;
  }
}

// ---------------------------------------------------------------------------------------
// diversity (Eqs. 5-6)

TEST(Diversity, MatchesBruteForceOnUniformCloud) {
  const Points p = uniform_box(2500, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.3), 21);
  const auto s = run_stages(p, 0.08);
  const Eigen::VectorXd reference = diversity_reference(p, s->rank);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    ASSERT_NEAR(s->delta[i], reference[i], 1e-12 * reference[i]) << "point " << i;
}

TEST(Diversity, MatchesBruteForceWithClusteredLocalPeaks) {
  // Six well separated blobs plus sparse background: every blob's peak but the densest has
  // its nearest denser point in another blob, far outside FDN, so the tree search for local
  // peaks decides delta there.
  std::vector<Eigen::Vector3d> centres;
  for (int k = 0; k < 6; ++k) centres.emplace_back(3.0 * (k % 3), 4.0 * (k / 3), 0.5 * k);
  Points p(6 * 300 + 200, 3);
  p.topRows(1800) = gaussian_blobs(centres, 300, 0.15, 31);
  p.bottomRows(200) = uniform_box(200, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(7, 5, 3.5), 32);
  const double alpha = 0.12;
  const auto s = run_stages(p, alpha);
  const Eigen::VectorXd reference = diversity_reference(p, s->rank);
  int peaks = 0, far_peaks = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    ASSERT_NEAR(s->delta[i], reference[i], 1e-12 * reference[i]) << "point " << i;
    if (s->rank[i] != 0 && s->delta[i] >= alpha) {
      ++peaks;
      if (s->delta[i] > 2.0) ++far_peaks;  // a blob peak whose denser point is in another blob
    }
  }
  EXPECT_GE(far_peaks, 5);
  EXPECT_GT(peaks, far_peaks);  // the background's isolated points are local peaks too
}

TEST(Diversity, DensestPointGetsItsLargestDistance) {
  const Points p = three_blobs(400, 41);
  const auto s = run_stages(p, 0.2);
  const auto top = static_cast<Eigen::Index>(std::find(s->rank.begin(), s->rank.end(), 0u) - s->rank.begin());
  double farthest = 0;
  for (Eigen::Index j = 0; j < p.rows(); ++j) farthest = std::max(farthest, (p.row(j) - p.row(top)).norm());
  EXPECT_NEAR(s->delta[top], farthest, 1e-12 * farthest);
  EXPECT_EQ(s->delta.maxCoeff(), s->delta[top]);
}

TEST(Diversity, EqualDensitiesUseTheRankTieBreak) {
  // Four corners of a square: all densities equal, so the rank is by index: point 0 is the
  // densest (its delta is the diagonal), each other point's delta is the distance to the
  // nearest lower-index point.
  Points p(4, 3);
  p << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  const auto s = run_stages(p, 1.2);  // edges (1) within alpha, diagonals (1.41) not
  EXPECT_EQ(s->rho[0], s->rho[1]);
  EXPECT_EQ(s->rho[0], s->rho[2]);
  EXPECT_EQ(s->rho[0], s->rho[3]);
  EXPECT_DOUBLE_EQ(s->delta[0], std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s->delta[1], 1.0);
  EXPECT_DOUBLE_EQ(s->delta[2], 1.0);  // point 1
  EXPECT_DOUBLE_EQ(s->delta[3], 1.0);  // point 0 (and point 2)
}

// ---------------------------------------------------------------------------------------
// seed_score and seed_order (Eq. 7)

TEST(SeedScore, IsLogRhoPlusLogDelta) {
  Eigen::VectorXd rho(4), delta(4);
  rho << 1.0, 2.5, 10.0, 3.0;
  delta << 0.5, 0.01, 2.0, 1.0;
  const Eigen::VectorXd score = seed_score(rho, delta);
  ASSERT_EQ(score.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(score[i], std::log(rho[i]) + std::log(delta[i]), 1e-15);
  EXPECT_NEAR(score[2], std::log(20.0), 1e-14);  // log(rho delta)
}

TEST(SeedOrder, SortedByDescendingScoreTiesByRank) {
  Eigen::VectorXd score(6);
  score << 1.0, 3.0, 1.0, -2.0, 3.0, 0.5;
  // Rank (position by density): point 4 before point 1, point 2 before point 0.
  const std::vector<std::uint32_t> rank = {5, 3, 0, 1, 2, 4};
  const std::vector<std::uint32_t> order = seed_order(score, rank);
  const std::vector<std::uint32_t> expected = {4, 1, 2, 0, 5, 3};
  EXPECT_EQ(order, expected);
}

TEST(SeedOrder, OnARealCloudIsAPermutationSortedByScore) {
  const auto s = run_stages(three_blobs(300, 51), 0.2);
  const Eigen::VectorXd score = seed_score(s->rho, s->delta);
  const std::vector<std::uint32_t> order = seed_order(score, s->rank);
  ASSERT_EQ(order.size(), static_cast<std::size_t>(s->points.rows()));
  std::set<std::uint32_t> distinct(order.begin(), order.end());
  EXPECT_EQ(distinct.size(), order.size());
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::uint32_t a = order[k - 1], b = order[k];
    ASSERT_TRUE(score[a] > score[b] || (score[a] == score[b] && s->rank[a] < s->rank[b]));
  }
}

TEST(SeedOrder, ThreeBlobsGiveOneSeedPerBlobFirst) {
  const std::size_t per_blob = 600;
  const auto s = run_stages(three_blobs(per_blob, 61), 0.25);
  const Eigen::VectorXd score = seed_score(s->rho, s->delta);
  const std::vector<std::uint32_t> order = seed_order(score, s->rank);
  std::set<std::size_t> blobs;
  for (int k = 0; k < 3; ++k) blobs.insert(order[k] / per_blob);
  EXPECT_EQ(blobs.size(), 3u) << order[0] << " " << order[1] << " " << order[2];
  // The three peaks stand far above the rest: the 4th score is well below the 3rd.
  EXPECT_GT(score[order[2]] - score[order[3]], 2.0);
}
