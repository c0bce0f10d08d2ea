// Adjusted Rand index and segment count.
#include "adaseg/metrics.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

using namespace adaseg;

namespace {

// Pair counting, O(N^2): over all pairs i < j, whether each partition puts them together.
//   n11 together in both, n10 together in truth only, n01 in labels only, n00 in neither.
// ARI = 2 (n11 n00 - n10 n01) / ((n11 + n10)(n10 + n00) + (n11 + n01)(n01 + n00))
// (Hubert and Arabie's index in pair-count form). Both trivial and equal: 1 by convention.
double reference_ari(const std::vector<int>& a, const std::vector<int>& b) {
  double n11 = 0, n10 = 0, n01 = 0, n00 = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      const bool sa = a[i] == a[j], sb = b[i] == b[j];
      if (sa && sb) ++n11;
      else if (sa) ++n10;
      else if (sb) ++n01;
      else ++n00;
    }
  const double denominator = (n11 + n10) * (n10 + n00) + (n11 + n01) * (n01 + n00);
  if (denominator == 0) return 1.0;
  return 2 * (n11 * n00 - n10 * n01) / denominator;
}

std::vector<int> random_labels(std::size_t n, int low, int high, std::mt19937_64& engine) {
  std::uniform_int_distribution<int> pick(low, high);
  std::vector<int> v(n);
  for (auto& x : v) x = pick(engine);
  return v;
}

}  // namespace

TEST(AdjustedRandIndex, IdenticalPartitionsScoreOne) {
  const std::vector<int> a = {0, 0, 1, 1, 2, 2, 2, -1, -1};
  EXPECT_DOUBLE_EQ(adjusted_rand_index(a, a), 1.0);
}

TEST(AdjustedRandIndex, RelabelledPartitionsScoreOne) {
  const std::vector<int> a = {0, 0, 1, 1, 2, 2, 2, -1, -1};
  const std::vector<int> b = {7, 7, -1, -1, 3, 3, 3, 0, 0};  // -1 is just another part
  EXPECT_NEAR(adjusted_rand_index(a, b), 1.0, 1e-15);
  EXPECT_NEAR(adjusted_rand_index(b, a), 1.0, 1e-15);
}

TEST(AdjustedRandIndex, HandComputedExample) {
  // truth  = 0 0 0 1 1 1
  // labels = 0 0 1 1 2 2
  // Contingency table (rows truth, columns labels):   l0 l1 l2
  //                                           t0:     2  1  0
  //                                           t1:     0  1  2
  // index    = sum C(n_ij, 2) = C(2,2) + C(2,2) = 2
  // a = sum C(row, 2) = C(3,2) + C(3,2) = 6 (rows 3, 3)
  // b = sum C(col, 2) = C(2,2) + C(2,2) + C(2,2) = 3 (columns 2, 2, 2)
  // expected = a b / C(6, 2) = 6 * 3 / 15 = 1.2;  max = (a + b) / 2 = 4.5
  // ARI = (2 - 1.2) / (4.5 - 1.2) = 0.8 / 3.3 = 8/33 = 0.242424...
  const std::vector<int> truth = {0, 0, 0, 1, 1, 1}, labels = {0, 0, 1, 1, 2, 2};
  EXPECT_NEAR(adjusted_rand_index(truth, labels), 8.0 / 33.0, 1e-15);
  EXPECT_NEAR(reference_ari(truth, labels), 8.0 / 33.0, 1e-15);
}

TEST(AdjustedRandIndex, SecondHandExampleCanBeNegative) {
  // truth = 0 0 1 1, labels = 0 1 0 1: no pair agrees.
  // rows (2, 2): a = 2; columns (2, 2): b = 2; index = 0 (all cells 1); C(4,2) = 6
  // expected = 2 * 2 / 6 = 2/3; max = 2; ARI = (0 - 2/3) / (2 - 2/3) = -1/2.
  EXPECT_NEAR(adjusted_rand_index({0, 0, 1, 1}, {0, 1, 0, 1}), -0.5, 1e-15);
}

TEST(AdjustedRandIndex, MatchesPairCountingOnRandomLabelings) {
  std::mt19937_64 engine(11);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = 50 + 20 * static_cast<std::size_t>(trial);
    const int parts = 1 + trial % 7;
    std::vector<int> a = random_labels(n, -1, parts, engine);
    std::vector<int> b = random_labels(n, -1, parts + 2, engine);
    // Correlate b with a in most trials, so that values away from 0 are tested too.
    std::uniform_real_distribution<double> u(0, 1);
    const double keep = (trial % 3) / 2.0;  // 0, 0.5, 1
    for (std::size_t i = 0; i < n; ++i)
      if (u(engine) < keep) b[i] = a[i] + 100;
    const double got = adjusted_rand_index(a, b), expected = reference_ari(a, b);
    EXPECT_NEAR(got, expected, 1e-12) << "trial " << trial;
    EXPECT_NEAR(adjusted_rand_index(b, a), got, 1e-15) << "symmetry, trial " << trial;
  }
}

TEST(AdjustedRandIndex, Symmetric) {
  const std::vector<int> a = {0, 0, 0, 1, 1, 2, 2, 2, 2, -1}, b = {1, 1, 2, 2, 2, 2, 0, 0, 3, 3};
  EXPECT_EQ(adjusted_rand_index(a, b), adjusted_rand_index(b, a));
  EXPECT_NEAR(adjusted_rand_index(a, b), reference_ari(a, b), 1e-14);
}

TEST(AdjustedRandIndex, TrivialPartitions) {
  const std::vector<int> one(10, 4), distinct = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_DOUBLE_EQ(adjusted_rand_index(one, one), 1.0);
  EXPECT_DOUBLE_EQ(adjusted_rand_index(distinct, distinct), 1.0);
  // One part against all singletons: no agreement beyond chance.
  EXPECT_NEAR(adjusted_rand_index(one, distinct), 0.0, 1e-15);
}

TEST(AdjustedRandIndex, LargeLabelsAndNegativeValues) {
  // Labels far apart (and negative) must not collide in the contingency keys.
  const std::vector<int> a = {0, 0, 1, 1, 2, 2}, b = {-5, -5, 2000000000, 2000000000, -2000000000, -2000000000};
  EXPECT_NEAR(adjusted_rand_index(a, b), 1.0, 1e-15);
}

TEST(AdjustedRandIndex, SizeMismatchThrows) {
  EXPECT_THROW(adjusted_rand_index({0, 1, 2}, {0, 1}), std::invalid_argument);
}

TEST(SegmentCount, CountsDistinctLabelsOtherThanMinusOne) {
  EXPECT_EQ(segment_count({}), 0u);
  EXPECT_EQ(segment_count({-1, -1}), 0u);
  EXPECT_EQ(segment_count({3, 3, -1, 7, 0, 7}), 3u);
}
