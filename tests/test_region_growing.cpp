// Region growing (Algorithm 2) and small-segment resolution, on hand-made neighbourhoods,
// normals and curvatures.
#include "adaseg/region_growing.hpp"
#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using namespace adaseg;
using adaseg_test::hand_neighbourhoods;

namespace {


// A chain 0 - 1 - ... - (n-1): FDN(i) = {i-1, i, i+1}.
Neighbourhoods chain(std::uint32_t n) {
  std::vector<std::vector<std::uint32_t>> rows(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i > 0) rows[i].push_back(i - 1);
    rows[i].push_back(i);
    if (i + 1 < n) rows[i].push_back(i + 1);
  }
  return hand_neighbourhoods(rows);
}

// Normals in the xz-plane at the given angles (degrees) from z.
Normals turning_normals(const std::vector<double>& degrees) {
  Normals n(static_cast<Eigen::Index>(degrees.size()), 3);
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    const double a = degrees[i] * M_PI / 180;
    n.row(static_cast<Eigen::Index>(i)) << std::sin(a), 0, std::cos(a);
  }
  return n;
}

std::vector<double> cumulative(const std::vector<double>& steps) {
  std::vector<double> angles(steps.size() + 1, 0.0);
  std::partial_sum(steps.begin(), steps.end(), angles.begin() + 1);
  return angles;
}

std::vector<std::uint32_t> identity_order(std::uint32_t n) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  return order;
}

double sigma_for_degrees(double degrees) { return 1 - std::cos(degrees * M_PI / 180); }

}  // namespace

// ---------------------------------------------------------------------------------------
// grow_regions

TEST(GrowRegions, GradualTurnCurrentSeedVersusSegmentSeed) {
  // 20 points, the normal turning 2 degrees per step; sigma = 1 - cos 9 degrees.
  const std::uint32_t n = 20;
  const Neighbourhoods fdn = chain(n);
  const Normals normals = turning_normals(cumulative(std::vector<double>(n - 1, 2.0)));
  const Connectivity all(fdn, Eigen::VectorXd::Zero(n), ConnectivityRule::Mutual);  // 0 <= 0: all connected
  const double sigma = sigma_for_degrees(9);

  // CurrentSeed: each step compares with its predecessor (2 < 9 degrees): one segment.
  const Segments current = grow_regions(fdn, normals, all, identity_order(n), sigma, NormalReference::CurrentSeed);
  EXPECT_EQ(current.labels, std::vector<int>(n, 0));
  EXPECT_EQ(current.segment_seeds, std::vector<std::uint32_t>{0});

  // SegmentSeed: compared with the segment's first seed, 0..8 degrees join, 10 does not:
  // segments of 5 points, each started by the first point left.
  const Segments fixed = grow_regions(fdn, normals, all, identity_order(n), sigma, NormalReference::SegmentSeed);
  for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(fixed.labels[i], static_cast<int>(i / 5)) << "point " << i;
  EXPECT_EQ(fixed.segment_seeds, (std::vector<std::uint32_t>{0, 5, 10, 15}));
}

TEST(GrowRegions, StopsAtASharpTurn) {
  // 2-degree steps except 12 degrees between points 11 and 12.
  const std::uint32_t n = 20;
  std::vector<double> steps(n - 1, 2.0);
  steps[11] = 12.0;
  const Neighbourhoods fdn = chain(n);
  const Normals normals = turning_normals(cumulative(steps));
  const Connectivity all(fdn, Eigen::VectorXd::Zero(n), ConnectivityRule::Mutual);
  const Segments s =
      grow_regions(fdn, normals, all, identity_order(n), sigma_for_degrees(9), NormalReference::CurrentSeed);
  for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(s.labels[i], i < 12 ? 0 : 1) << "point " << i;
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 12}));
  // With sigma above the jump (13 degrees) it does not stop.
  const Segments wide =
      grow_regions(fdn, normals, all, identity_order(n), sigma_for_degrees(13), NormalReference::CurrentSeed);
  EXPECT_EQ(wide.labels, std::vector<int>(n, 0));
}

TEST(GrowRegions, GrowsBothWaysFromAMiddleSeed) {
  const std::uint32_t n = 20;
  std::vector<double> steps(n - 1, 2.0);
  steps[3] = 15.0;  // between 3 and 4
  const Neighbourhoods fdn = chain(n);
  const Normals normals = turning_normals(cumulative(steps));
  const Connectivity all(fdn, Eigen::VectorXd::Zero(n), ConnectivityRule::Mutual);
  std::vector<std::uint32_t> order = {10};
  for (std::uint32_t i = 0; i < n; ++i)
    if (i != 10) order.push_back(i);
  const Segments s = grow_regions(fdn, normals, all, order, sigma_for_degrees(9), NormalReference::CurrentSeed);
  for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(s.labels[i], i >= 4 ? 0 : 1) << "point " << i;
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{10, 0}));
}

TEST(GrowRegions, ThresholdIsStrictAndSignFree) {
  // Point 1's normal makes 1 - |cos| exactly 1 - 0.8 with point 0's; sigma equal to it:
  // not joined (strict <). Point 2 is the flipped normal of point 1's direction, slightly
  // closer to z: joins from point 0 whatever its sign.
  const Neighbourhoods fdn = hand_neighbourhoods({{0, 1, 2}, {0, 1}, {0, 2}});
  Normals normals(3, 3);
  normals << 0, 0, 1, 0, 0.6, 0.8, 0, -0.5, -std::sqrt(0.75);
  const Connectivity all(fdn, Eigen::VectorXd::Zero(3), ConnectivityRule::Mutual);
  const double sigma = 1.0 - 0.8;
  const Segments s = grow_regions(fdn, normals, all, {0, 1, 2}, sigma, NormalReference::CurrentSeed);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 1, 0}));
  // Just above: joins.
  const Segments t = grow_regions(fdn, normals, all, {0, 1, 2}, std::nextafter(sigma, 1.0), NormalReference::CurrentSeed);
  EXPECT_EQ(t.labels, (std::vector<int>{0, 0, 0}));
}

TEST(GrowRegions, UnconnectedPointsJoinButDoNotPropagate) {
  // Same normals everywhere; point 5's curvature is high, so (4, 5) is not connected:
  // 5 joins the segment from 4 but is no further seed, and 6 is left for a new segment.
  // Mutual: SA_45 needs c5 <= mean(FDN(4)) = (0 + 0 + 10) / 3: false.
  const std::uint32_t n = 12;
  const Neighbourhoods fdn = chain(n);
  const Normals normals = turning_normals(std::vector<double>(n, 0.0));
  Eigen::VectorXd curvature = Eigen::VectorXd::Zero(n);
  curvature[5] = 10;
  for (ConnectivityRule rule : {ConnectivityRule::Mutual, ConnectivityRule::Own}) {
    const Connectivity sa(fdn, curvature, rule);
    ASSERT_FALSE(sa.connected(4, 5));
    ASSERT_TRUE(sa.connected(3, 4));
    const Segments s = grow_regions(fdn, normals, sa, identity_order(n), 0.01, NormalReference::CurrentSeed);
    for (std::uint32_t i = 0; i < n; ++i) EXPECT_EQ(s.labels[i], i <= 5 ? 0 : 1) << "point " << i;
    EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 6}));
  }
  // An unconnected seed still grows its own neighbourhood: started at 5, it takes 4 and 6
  // (its candidates) but neither becomes a further seed.
  const Connectivity sa(fdn, curvature, ConnectivityRule::Mutual);
  std::vector<std::uint32_t> order = {5};
  for (std::uint32_t i = 0; i < n; ++i)
    if (i != 5) order.push_back(i);
  const Segments s = grow_regions(fdn, normals, sa, order, 0.01, NormalReference::CurrentSeed);
  EXPECT_EQ(s.labels[4], 0);
  EXPECT_EQ(s.labels[5], 0);
  EXPECT_EQ(s.labels[6], 0);
  EXPECT_EQ(s.labels[3], 1);
  EXPECT_EQ(s.labels[7], 2);
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{5, 0, 7}));
}

// Known failure (core bug, see the report): whether a candidate becomes a further seed
// depends on which current seed reaches it first, i.e. on the index order of FDN lists.
// Roles: seed s, its neighbours a and b, a point q beside both, r beyond q, and helpers
// h_b, h_r (normals at 90 degrees: they never join) that only tune neighbourhood means.
// Curvatures s, a, b, r = 0, q = 1, h_b = h_r = 5; Mutual rule:
//   SA(s,a), SA(s,b): 0 <= means, true
//   SA(a,q): c_q = 1 <= mean FDN(a) = (0 + 0 + 1) / 3? no  -> false
//   SA(b,q): c_q = 1 <= mean FDN(b) = (0 + 0 + 1 + 5) / 4 = 1.5, c_b = 0 <= mean FDN(q) -> true
//   SA(q,r): c_r = 0 <= mean FDN(q), c_q = 1 <= mean FDN(r) = (1 + 0 + 5) / 3 = 2 -> true
// q is admitted next to a connected region seed (b), so it should propagate and r join
// s's segment, whatever the indices. The implementation propagates q only if b happens to
// come before a in FDN(s).
TEST(GrowRegions, ResultDoesNotDependOnIndexOrder) {
  enum Role { S, A, B, Q, R, HB, HR, Roles };
  const std::vector<std::vector<int>> fdn_roles = {
      {S, A, B}, {S, A, Q}, {S, B, Q, HB}, {A, B, Q, R}, {Q, R, HR}, {B, HB}, {R, HR}};
  const double curvature_roles[Roles] = {0, 0, 0, 1, 0, 5, 5};
  std::vector<std::vector<int>> results;
  for (const std::vector<std::uint32_t>& index_of : {std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6},
                                                     std::vector<std::uint32_t>{0, 2, 1, 3, 4, 5, 6}}) {
    std::vector<std::vector<std::uint32_t>> rows(Roles);
    Normals normals(Roles, 3);
    Eigen::VectorXd curvature(Roles);
    for (int role = 0; role < Roles; ++role) {
      const std::uint32_t i = index_of[role];
      for (int other : fdn_roles[role]) rows[i].push_back(index_of[other]);
      std::sort(rows[i].begin(), rows[i].end());  // as radius_neighbourhoods gives them
      normals.row(i) = role == HB || role == HR ? Eigen::RowVector3d(1, 0, 0) : Eigen::RowVector3d(0, 0, 1);
      curvature[i] = curvature_roles[role];
    }
    const Neighbourhoods fdn = hand_neighbourhoods(rows);
    const Connectivity sa(fdn, curvature, ConnectivityRule::Mutual);
    ASSERT_FALSE(sa.connected(index_of[A], index_of[Q]));
    ASSERT_TRUE(sa.connected(index_of[B], index_of[Q]));
    ASSERT_TRUE(sa.connected(index_of[Q], index_of[R]));
    std::vector<std::uint32_t> order;
    for (int role : {S, A, B, Q, R, HB, HR}) order.push_back(index_of[role]);
    const Segments s = grow_regions(fdn, normals, sa, order, 0.01, NormalReference::CurrentSeed);
    std::vector<int> by_role(Roles);
    for (int role = 0; role < Roles; ++role) by_role[role] = s.labels[index_of[role]];
    results.push_back(by_role);
  }
  EXPECT_EQ(results[0], results[1]);
  for (const auto& by_role : results) EXPECT_EQ(by_role[R], by_role[S]) << "r left out of s's segment";
}

TEST(GrowRegions, EveryPointLabelledAndSeedsStartTheirSegments) {
  // A 2-D grid with random normals around z and random curvatures: whatever the outcome,
  // every point gets a label, labels count up from 0, and seed k carries label k.
  const int w = 30, h = 20;
  std::vector<std::vector<std::uint32_t>> rows(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h)
            rows[y * w + x].push_back(static_cast<std::uint32_t>((y + dy) * w + x + dx));
  const Neighbourhoods fdn = hand_neighbourhoods(rows);
  std::srand(3);
  Normals normals(w * h, 3);
  Eigen::VectorXd curvature(w * h);
  for (int i = 0; i < w * h; ++i) {
    normals.row(i) = Eigen::RowVector3d(0.3 * (std::rand() / double(RAND_MAX) - 0.5),
                                        0.3 * (std::rand() / double(RAND_MAX) - 0.5), 1)
                         .normalized();
    curvature[i] = std::rand() / double(RAND_MAX);
  }
  const Connectivity sa(fdn, curvature, ConnectivityRule::Mutual);
  std::vector<std::uint32_t> order = identity_order(w * h);
  std::reverse(order.begin(), order.end());
  const Segments s = grow_regions(fdn, normals, sa, order, 0.005, NormalReference::CurrentSeed);
  ASSERT_GT(s.segment_seeds.size(), 3u);
  for (int l : s.labels) {
    ASSERT_GE(l, 0);
    ASSERT_LT(l, static_cast<int>(s.segment_seeds.size()));
  }
  for (std::size_t k = 0; k < s.segment_seeds.size(); ++k) EXPECT_EQ(s.labels[s.segment_seeds[k]], static_cast<int>(k));
}

// ---------------------------------------------------------------------------------------
// resolve_small_segments

namespace {

// 14 points in five grown segments (label = order started), min_size 3:
//   0: A = {0, 1, 2, 3}     seed 0   (chain)
//   1: C = {4}              seed 4   small; FDN(4) = {3, 4, 5, 6}: 1 pair with A, 2 with B
//   2: B = {5, 6, 7, 8}     seed 5   (chain)
//   3: D = {9, 10}          seed 9   small and isolated (only each other)
//   4: E = {11, 12, 13}     seed 11  exactly min_size: not small
Neighbourhoods five_segment_neighbourhoods() {
  return hand_neighbourhoods({
      {0, 1},           // 0
      {0, 1, 2},        // 1
      {1, 2, 3},        // 2
      {2, 3, 4},        // 3
      {3, 4, 5, 6},     // 4
      {4, 5, 6},        // 5
      {4, 5, 6, 7},     // 6
      {6, 7, 8},        // 7
      {7, 8},           // 8
      {9, 10},          // 9
      {9, 10},          // 10
      {11, 12},         // 11
      {11, 12, 13},     // 12
      {12, 13},         // 13
  });
}

Segments five_segments() {
  Segments s;
  s.labels = {0, 0, 0, 0, 1, 2, 2, 2, 2, 3, 3, 4, 4, 4};
  s.segment_seeds = {0, 4, 5, 9, 11};
  return s;
}

}  // namespace

TEST(ResolveSmallSegments, MergeIntoTheMostSharedNeighbourAndUnassignIsolated) {
  Segments s = five_segments();
  resolve_small_segments(s, five_segment_neighbourhoods(), 3, 3, SmallSegmentPolicy::Merge);
  // C joins B (2 pairs vs 1); D is isolated: -1. Survivors A, B, E renumbered 0, 1, 2.
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 1, -1, -1, 2, 2, 2}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 5, 11}));
}

TEST(ResolveSmallSegments, IsolatedSegmentsOfAtLeastMinIsolatedSizeStay) {
  // min_isolated_size 2: D (2 points, isolated) is a part of its own; with 3 it is noise.
  Segments s = five_segments();
  resolve_small_segments(s, five_segment_neighbourhoods(), 3, 2, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 3, 3, 3}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 5, 9, 11}));
}

TEST(ResolveSmallSegments, Unassign) {
  Segments s = five_segments();
  resolve_small_segments(s, five_segment_neighbourhoods(), 3, 3, SmallSegmentPolicy::Unassign);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 0, -1, 1, 1, 1, 1, -1, -1, 2, 2, 2}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 5, 11}));
}

TEST(ResolveSmallSegments, Keep) {
  Segments s = five_segments();
  resolve_small_segments(s, five_segment_neighbourhoods(), 3, 3, SmallSegmentPolicy::Keep);
  EXPECT_EQ(s.labels, five_segments().labels);
  EXPECT_EQ(s.segment_seeds, five_segments().segment_seeds);
}

TEST(ResolveSmallSegments, MinSizeBoundary) {
  // min_size 4: E (3 points) is small too, and isolated; A and B (4) are not.
  Segments s = five_segments();
  resolve_small_segments(s, five_segment_neighbourhoods(), 4, 4, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 1, -1, -1, -1, -1, -1}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 5}));
  // min_size 0 or 1: nothing is small.
  for (std::size_t min_size : {0u, 1u}) {
    Segments t = five_segments();
    resolve_small_segments(t, five_segment_neighbourhoods(), min_size, min_size, SmallSegmentPolicy::Merge);
    EXPECT_EQ(t.labels, five_segments().labels);
  }
}

TEST(ResolveSmallSegments, TiesGoToTheEarlierSegment) {
  // Point 2 (its own segment, label 1) shares one pair with segment 0 and one with
  // segment 2: it joins segment 0.
  const Neighbourhoods n = hand_neighbourhoods({{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4}});
  Segments s;
  s.labels = {0, 0, 1, 2, 2};
  s.segment_seeds = {0, 2, 3};
  resolve_small_segments(s, n, 2, 2, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 3}));
}

TEST(ResolveSmallSegments, SmallMergedIntoSmallThatBecomesLargeEnoughStays) {
  // 0: big {0, 1, 2, 3}; 1: t = {4, 5}; 2: s = {6}, touching only t (2 pairs). min_size 3:
  // s (smallest) joins t, making it 3 points: no longer small, kept, not unassigned.
  const Neighbourhoods n = hand_neighbourhoods(
      {{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3}, {4, 5, 6}, {4, 5, 6}, {4, 5, 6}});
  Segments s;
  s.labels = {0, 0, 0, 0, 1, 1, 2};
  s.segment_seeds = {0, 4, 6};
  resolve_small_segments(s, n, 3, 3, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0, 4}));
}

TEST(ResolveSmallSegments, MergedSmallSegmentsKeepTheirOutsideContacts) {
  // u = {0..4} (label 0), t = {5, 6} (label 1), s = {7} (label 2); min_size 4.
  // s touches t twice (5, 6) and u once (4); t touches only s. Smallest first: s joins t
  // (most pairs). t + s (3 points) is still small and, through point 7, shares a pair with
  // u: it is not isolated, so it must merge into u, leaving one segment and no -1.
  const Neighbourhoods n = hand_neighbourhoods({
      {0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4, 7},  // u
      {5, 6, 7}, {5, 6, 7},                              // t
      {4, 5, 6, 7},                                      // s
  });
  Segments s;
  s.labels = {0, 0, 0, 0, 0, 1, 1, 2};
  s.segment_seeds = {0, 5, 7};
  resolve_small_segments(s, n, 4, 4, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, std::vector<int>(8, 0));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{0}));
}

TEST(ResolveSmallSegments, RenumbersInSeedOrder) {
  // Segments 0..5 where 1 and 3 are small and merge forward/backward: survivors keep their
  // relative order and are numbered 0..k-1 with matching seeds.
  const Neighbourhoods n = hand_neighbourhoods({
      {0, 1}, {0, 1, 2},  // seg 0: {0, 1}
      {1, 2, 3},          // seg 1: {2}, touches 0 (1) and 2 (1): tie -> 0
      {2, 3, 4},          // seg 2: {3, 4}
      {3, 4, 5},          //
      {4, 5, 6, 7},       // seg 3: {5}, touches 2 (1) and 4 (2) -> 4
      {5, 6, 7},          // seg 4: {6, 7}
      {5, 6, 7},          //
  });
  Segments s;
  s.labels = {0, 0, 1, 2, 2, 3, 4, 4};
  s.segment_seeds = {1, 2, 4, 5, 7};
  resolve_small_segments(s, n, 2, 2, SmallSegmentPolicy::Merge);
  EXPECT_EQ(s.labels, (std::vector<int>{0, 0, 0, 1, 1, 2, 2, 2}));
  EXPECT_EQ(s.segment_seeds, (std::vector<std::uint32_t>{1, 4, 7}));
}
