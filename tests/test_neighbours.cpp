// Neighbour search: the kd-tree queries, the fixed-distance neighbourhoods FDN(p) and the
// Morton spatial order, each against brute force.
#include "adaseg/neighbours.hpp"

#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

using namespace adaseg;
using namespace adaseg_test;

namespace {

// A cloud with uneven density: a uniform box plus two tight blobs.
Points mixed_cloud(std::uint64_t seed) {
  const Points box = uniform_box(1500, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.5), seed);
  const Points blobs = gaussian_blobs({Eigen::Vector3d(0.3, 0.3, 0.2), Eigen::Vector3d(0.8, 0.6, 0.3)},
                                      500, 0.03, seed + 1);
  Points p(box.rows() + blobs.rows(), 3);
  p << box, blobs;
  return p;
}

void expect_neighbourhoods_match_brute_force(const Points& points, double radius) {
  const NeighbourIndex index(points);
  Execution execution(1);
  const Neighbourhoods fdn = radius_neighbourhoods(index, radius, execution);
  ASSERT_EQ(fdn.point_count(), static_cast<std::size_t>(points.rows()));
  ASSERT_EQ(fdn.offsets.front(), 0u);
  ASSERT_EQ(fdn.offsets.back(), fdn.indices.size());
  EXPECT_EQ(fdn.radius, radius);
  std::size_t total = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    // Rows come in the kd-tree's order; as sets they must match.
    std::vector<std::uint32_t> row(fdn.begin(i), fdn.end(i));
    std::sort(row.begin(), row.end());
    const std::vector<std::uint32_t> expected = brute_within(points, points.row(i).data(), radius);
    ASSERT_TRUE(std::binary_search(row.begin(), row.end(), static_cast<std::uint32_t>(i))) << "row " << i;
    ASSERT_EQ(row, expected) << "row " << i;
    total += row.size();
  }
  EXPECT_DOUBLE_EQ(fdn.mean_size(), static_cast<double>(total) / static_cast<double>(points.rows()));
}

}  // namespace

TEST(RadiusNeighbourhoods, MatchBruteForceOnRandomClouds) {
  for (std::uint64_t seed : {1u, 2u}) {
    const Points p = mixed_cloud(seed);
    expect_neighbourhoods_match_brute_force(p, 0.05);
    expect_neighbourhoods_match_brute_force(p, 0.11);
  }
}

TEST(RadiusNeighbourhoods, StrictlyInsideTheRadius) {
  // Integer lattice, radius 2: neighbours at exactly distance 2 are left out, those at
  // sqrt(2), sqrt(3), 1 are in. Interior point: 1 + 6 + 12 + 8 = 27 (the 3 x 3 x 3 cube;
  // sqrt(4) = 2 is not < 2).
  const Points g = grid(7, 7, 7, 1.0);
  expect_neighbourhoods_match_brute_force(g, 2.0);
  const NeighbourIndex index(g);
  Execution execution(1);
  const Neighbourhoods fdn = radius_neighbourhoods(index, 2.0, execution);
  const std::size_t centre = 3 + 7 * 3 + 49 * 3;
  EXPECT_EQ(fdn.size(centre), 27u);
  // Radius 1 on the lattice: only the point itself.
  const Neighbourhoods self_only = radius_neighbourhoods(index, 1.0, execution);
  for (std::size_t i = 0; i < self_only.point_count(); ++i) {
    ASSERT_EQ(self_only.size(i), 1u);
    ASSERT_EQ(*self_only.begin(i), i);
  }
}

TEST(RadiusNeighbourhoods, SymmetricRelation) {
  const Points p = mixed_cloud(5);
  const NeighbourIndex index(p);
  Execution execution(1);
  const Neighbourhoods fdn = radius_neighbourhoods(index, 0.07, execution);
  for (std::size_t i = 0; i < fdn.point_count(); ++i)
    for (const std::uint32_t* j = fdn.begin(i); j != fdn.end(i); ++j)
      ASSERT_NE(std::find(fdn.begin(*j), fdn.end(*j), static_cast<std::uint32_t>(i)), fdn.end(*j));
}

TEST(RadiusNeighbourhoods, SameWithOneAndTwoThreads) {
  // More than one block of 4096 points, so both threads get work.
  const Points p = uniform_box(12000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 0.3), 9);
  const NeighbourIndex index(p);
  Execution one(1), two(2);
  const Neighbourhoods a = radius_neighbourhoods(index, 0.06, one);
  const Neighbourhoods b = radius_neighbourhoods(index, 0.06, two);
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_GT(a.mean_size(), 5.0);  // not a trivially empty comparison
}

TEST(NeighbourIndex, WithinAndCountWithinMatchBruteForce) {
  const Points p = mixed_cloud(3);
  const NeighbourIndex index(p);
  const Points queries = uniform_box(300, Eigen::Vector3d(-0.1, -0.1, -0.1), Eigen::Vector3d(1.1, 1.1, 0.6), 4);
  std::vector<std::uint32_t> found;
  for (double radius : {0.01, 0.04, 0.2}) {
    for (Eigen::Index q = 0; q < queries.rows(); ++q) {
      const std::vector<std::uint32_t> expected = brute_within(p, queries.row(q).data(), radius);
      EXPECT_EQ(index.count_within(queries.row(q).data(), radius), expected.size());
      index.within(queries.row(q).data(), radius, found);
      std::sort(found.begin(), found.end());
      EXPECT_EQ(found, expected);
    }
  }
  // within() clears its output first.
  found.assign(5, 123u);
  const double far_away[3] = {100, 100, 100};
  index.within(far_away, 0.5, found);
  EXPECT_TRUE(found.empty());
  EXPECT_EQ(index.count_within(far_away, 0.5), 0u);
}

TEST(NeighbourIndex, NearestMatchesBruteForce) {
  const Points p = mixed_cloud(6);
  const NeighbourIndex index(p);
  const Points queries = uniform_box(500, Eigen::Vector3d(-0.5, -0.5, -0.5), Eigen::Vector3d(1.5, 1.5, 1.0), 8);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_index = 0;
    for (Eigen::Index j = 0; j < p.rows(); ++j) {
      const double d = squared_distance(p.row(j).data(), queries.row(q).data());
      if (d < best) best = d, best_index = static_cast<std::uint32_t>(j);
    }
    ASSERT_EQ(index.nearest(queries.row(q).data()), best_index) << "query " << q;
  }
  // A data point is its own nearest.
  for (Eigen::Index j = 0; j < p.rows(); j += 37) EXPECT_EQ(index.nearest(p.row(j).data()), j);
}

TEST(NeighbourIndex, NearestDistanceWhereMatchesBruteForce) {
  const Points p = mixed_cloud(10);
  const NeighbourIndex index(p);
  const std::vector<std::function<bool(std::uint32_t)>> predicates = {
      [](std::uint32_t j) { return j % 7 == 3; },
      [](std::uint32_t j) { return j >= 2400; },  // the last 100 points, all in the second blob
      [](std::uint32_t j) { return j == 17; },
  };
  for (std::size_t k = 0; k < predicates.size(); ++k) {
    for (Eigen::Index q = 0; q < p.rows(); q += 11) {
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < p.rows(); ++j)
        if (predicates[k](static_cast<std::uint32_t>(j)))
          best = std::min(best, squared_distance(p.row(j).data(), p.row(q).data()));
      const double got = index.nearest_distance_where(p.row(q).data(), predicates[k]);
      ASSERT_NEAR(got, std::sqrt(best), 1e-14) << "predicate " << k << " query " << q;
    }
  }
  // Nothing accepted: infinity.
  const double none = index.nearest_distance_where(p.row(0).data(), [](std::uint32_t) { return false; });
  EXPECT_TRUE(std::isinf(none) && none > 0);
}

TEST(SpatialOrder, IsAPermutation) {
  const Points p = mixed_cloud(12);
  std::vector<std::uint32_t> order = spatial_order(p);
  ASSERT_EQ(order.size(), static_cast<std::size_t>(p.rows()));
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
  EXPECT_TRUE(spatial_order(Points(0, 3)).empty());
}

TEST(SpatialOrder, KeepsNearbyPointsTogether) {
  // Along the curve, consecutive points are much closer on average than random pairs.
  const Points p = uniform_box(4000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 13);
  const std::vector<std::uint32_t> order = spatial_order(p);
  double along = 0, input = 0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    along += (p.row(order[k]) - p.row(order[k - 1])).norm();
    input += (p.row(k) - p.row(k - 1)).norm();
  }
  EXPECT_LT(along, 0.25 * input);
}

TEST(SpatialOrder, InvariantToShufflingDistinctPoints) {
  // The same set of distinct points in two input orders gives the same sequence of
  // coordinates.
  for (std::uint64_t seed : {1u, 2u}) {
    const Points p = mixed_cloud(seed + 20);
    const std::vector<std::uint32_t> perm = random_permutation(static_cast<std::size_t>(p.rows()), seed);
    const Points shuffled = permuted_rows(p, perm);
    const std::vector<std::uint32_t> a = spatial_order(p), b = spatial_order(shuffled);
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(p.row(a[k]), shuffled.row(b[k])) << "position " << k;
      ASSERT_EQ(perm[b[k]], a[k]);
    }
  }
  // A lattice too (many points share coordinates along each axis).
  const Points g = grid(13, 11, 7, 0.25);
  const std::vector<std::uint32_t> perm = random_permutation(static_cast<std::size_t>(g.rows()), 77);
  const Points shuffled = permuted_rows(g, perm);
  const std::vector<std::uint32_t> a = spatial_order(g), b = spatial_order(shuffled);
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(g.row(a[k]), shuffled.row(b[k])) << "position " << k;
}

TEST(SpatialOrder, DuplicatePointsAreOrderedByIndex) {
  // Identical points tie; ties keep input order.
  Points p(6, 3);
  p << 1, 1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1, 0.5, 0.5, 0.5;
  const std::vector<std::uint32_t> order = spatial_order(p);
  const std::vector<std::uint32_t> expected = {1, 3, 5, 0, 2, 4};
  EXPECT_EQ(order, expected);
}
