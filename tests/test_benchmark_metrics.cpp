// The Princeton benchmark's measures and the part matching: hand-made cases worked out in
// the comments, and agreement with definitions computed element by element (O(N^2) pair
// counting for the Rand index) on random segmentations.
#include "adaseg/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

using namespace adaseg;

namespace {

// Rand index by its definition: over all pairs i < j, agreement of "same region".
double reference_rand_index(const std::vector<int>& a, const std::vector<int>& b) {
  double agree = 0, total = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      agree += ((a[i] == a[j]) == (b[i] == b[j]));
      total += 1;
    }
  return total > 0 ? agree / total : 1.0;
}

// D(A => B): for each region R of B, the weight of R outside the region of A overlapping it
// most, found by scanning all elements per (region of B, region of A).
double reference_directional_hamming(const std::vector<int>& a, const std::vector<int>& b,
                                     const std::vector<double>& w) {
  std::set<int> regions_a(a.begin(), a.end()), regions_b(b.begin(), b.end());
  double distance = 0;
  for (int rb : regions_b) {
    double best = 0, size = 0;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (b[i] == rb) size += w[i];
    for (int ra : regions_a) {
      double overlap = 0;
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b[i] == rb && a[i] == ra) overlap += w[i];
      best = std::max(best, overlap);
    }
    distance += size - best;
  }
  return distance;
}

// E(A, B, p) for every element p, by counting over all elements.
std::vector<double> reference_refinement_error(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<double> e(a.size());
  for (std::size_t p = 0; p < a.size(); ++p) {
    double in_a = 0, in_a_not_b = 0;
    for (std::size_t q = 0; q < a.size(); ++q)
      if (a[q] == a[p]) {
        in_a += 1;
        in_a_not_b += b[q] != b[p];
      }
    e[p] = in_a_not_b / in_a;
  }
  return e;
}

std::vector<int> random_labels(std::mt19937& rng, std::size_t n, int values) {
  std::uniform_int_distribution<int> pick(-1, values - 2);
  std::vector<int> out(n);
  for (auto& v : out) v = pick(rng);
  return out;
}

// Best one-to-one matching by trying every injection (tiny tables only).
double brute_force_matching(const std::vector<std::vector<double>>& table, std::size_t row,
                            std::vector<char>& used) {
  if (row == table.size()) return 0;
  double best = brute_force_matching(table, row + 1, used);  // row left unmatched
  for (std::size_t j = 0; j < table[row].size(); ++j)
    if (!used[j]) {
      used[j] = 1;
      best = std::max(best, table[row][j] + brute_force_matching(table, row + 1, used));
      used[j] = 0;
    }
  return best;
}

}  // namespace

TEST(RandIndex, HandMade) {
  // truth {0,0,1,1}, labels {0,0,0,1}: of the 6 pairs, (0,1) together in both; (2,3) together
  // in truth only; (0,2), (1,2) together in labels only; (0,3), (1,3) apart in both.
  // Agreements 1 + 2 = 3 of 6: RI = 0.5.
  EXPECT_DOUBLE_EQ(rand_index({0, 0, 1, 1}, {0, 0, 0, 1}), 0.5);
  EXPECT_DOUBLE_EQ(rand_index({3, 3, 5, 5}, {1, 1, 0, 0}), 1.0);  // the same up to renaming
  EXPECT_DOUBLE_EQ(rand_index({7}, {2}), 1.0);
  EXPECT_THROW(rand_index({0, 1}, {0}), std::invalid_argument);
}

TEST(Hamming, HandMade) {
  // truth {0,0,0,1}, labels {0,0,1,1}. Missing: part 0 = {0,1,2} best segment 0 holds 2,
  // misses 1; part 1 = {3} lies in segment 1, misses 0: Rm = 1/4. False alarm: segment 0 =
  // {0,1} inside part 0: 0; segment 1 = {2,3} best part holds 1: 1. Rf = 1/4. Mean 1/4.
  const Hamming h = hamming_distance({0, 0, 0, 1}, {0, 0, 1, 1});
  EXPECT_DOUBLE_EQ(h.missing, 0.25);
  EXPECT_DOUBLE_EQ(h.false_alarm, 0.25);
  EXPECT_DOUBLE_EQ(h.distance, 0.25);
  // Weights 1,1,6,2 (W = 10). Part 0 (weights 1,1,6): in segment 0 weight 2, in segment 1
  // weight 6 -> misses 2. Part 1: 0. Rm = 0.2. Segment 0 (1,1): 0. Segment 1 (6 from part 0,
  // 2 from part 1): best 6, so 2 outside. Rf = 0.2.
  const Hamming w = hamming_distance({0, 0, 0, 1}, {0, 0, 1, 1}, {1, 1, 6, 2});
  EXPECT_DOUBLE_EQ(w.missing, 0.2);
  EXPECT_DOUBLE_EQ(w.false_alarm, 0.2);
  EXPECT_THROW(hamming_distance({0, 0}, {0, 0}, {1, -1}), std::invalid_argument);
  EXPECT_THROW(hamming_distance({0, 0}, {0, 0}, {1}), std::invalid_argument);
}

TEST(ConsistencyError, HandMade) {
  // truth {0,0,0,1,1,1}, labels {0,0,1,1,2,2}.
  // E(T,L,p): p in {0,1}: region {0,1,2}, labels region {0,1}: 1 of 3 outside -> 1/3;
  //   p=2: labels {2,3}: {0,1} outside -> 2/3; p=3: truth {3,4,5}, labels {2,3}: 2/3;
  //   p in {4,5}: labels {4,5}: 1/3.  Sum = 1/3+1/3+2/3+2/3+1/3+1/3 = 8/3.
  // E(L,T,p): labels {0,1} inside truth 0: 0, 0; {2,3} straddles: 1/2, 1/2; {4,5}: 0, 0.
  //   Sum = 1.
  // GCE = min(8/3, 1) / 6 = 1/6. LCE = (0+0+1/2+1/2+0+0) / 6 = 1/6.
  const ConsistencyError e = consistency_error({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2});
  EXPECT_NEAR(e.global, 1.0 / 6, 1e-15);
  EXPECT_NEAR(e.local, 1.0 / 6, 1e-15);
  // The benchmark's conventions: 0 for a single region or one element per region.
  EXPECT_EQ(consistency_error({0, 0, 1, 1}, {5, 5, 5, 5}).global, 0);
  EXPECT_EQ(consistency_error({0, 0, 1, 1}, {0, 1, 2, 3}).local, 0);
}

TEST(MatchParts, HandMade) {
  // Parts: A = 10 points, B = 10 points. Segments: s0 = 6 of A, s1 = 4 of A + 1 of B,
  // s2 = 9 of B. Best matching A-s0, B-s2: 15 of 20 = 0.75.
  // Share 10%: at least 1 point of a 10-point part. A is split 6 + 4: over-segmented; B is
  // split 9 + 1: over-segmented too. s1 holds 4 of A and 1 of B (both >= 1): under-segmented.
  std::vector<int> truth, labels;
  for (int i = 0; i < 6; ++i) truth.push_back(0), labels.push_back(0);
  for (int i = 0; i < 4; ++i) truth.push_back(0), labels.push_back(1);
  truth.push_back(1), labels.push_back(1);
  for (int i = 0; i < 9; ++i) truth.push_back(1), labels.push_back(2);
  PartMatching m = match_parts(truth, labels);
  EXPECT_DOUBLE_EQ(m.accuracy, 0.75);
  EXPECT_EQ(m.over_segmented, 2u);
  EXPECT_EQ(m.under_segmented, 1u);
  EXPECT_EQ(m.part_segment, (std::vector<int>{0, 2}));
  // With share 0.2 (at least 2 of 10), B's one stray point no longer counts.
  m = match_parts(truth, labels, 0.2);
  EXPECT_EQ(m.over_segmented, 1u);
  EXPECT_EQ(m.under_segmented, 0u);
  // Unassigned points (-1) are never matched.
  m = match_parts({0, 0, 1, 1}, {-1, -1, -1, 3});
  EXPECT_DOUBLE_EQ(m.accuracy, 0.25);
  EXPECT_EQ(m.part_segment, (std::vector<int>{-1, 3}));
}

TEST(Hungarian, HandMade) {
  // Greedy takes 9 (row 0, col 0) and then 1; the best is 8 + 7 = 15.
  EXPECT_EQ(max_weight_assignment({9, 8, 7, 1}, 2, 2), (std::vector<int>{1, 0}));
  // 3 rows, 2 columns: one row is left out.
  EXPECT_EQ(max_weight_assignment({1, 0, 5, 0, 0, 4}, 3, 2), (std::vector<int>{-1, 0, 1}));
}

TEST(Hungarian, AgreesWithBruteForce) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> value(0, 20);
  for (std::size_t rows = 1; rows <= 5; ++rows)
    for (std::size_t cols = 1; cols <= 5; ++cols)
      for (int trial = 0; trial < 10; ++trial) {
        std::vector<double> matrix(rows * cols);
        std::vector<std::vector<double>> table(rows, std::vector<double>(cols));
        for (std::size_t i = 0; i < rows; ++i)
          for (std::size_t j = 0; j < cols; ++j) matrix[i * cols + j] = table[i][j] = value(rng);
        const std::vector<int> a = max_weight_assignment(matrix, rows, cols);
        double total = 0;
        std::set<int> columns;
        for (std::size_t i = 0; i < rows; ++i)
          if (a[i] >= 0) {
            total += table[i][static_cast<std::size_t>(a[i])];
            EXPECT_TRUE(columns.insert(a[i]).second);
          }
        std::vector<char> used(cols, 0);
        EXPECT_DOUBLE_EQ(total, brute_force_matching(table, 0, used)) << rows << "x" << cols;
      }
}

TEST(BenchmarkMetrics, AgreeWithDefinitionsOnRandomSegmentations) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> area(0.01, 3.0);
  for (std::size_t n : {2u, 7u, 60u, 300u})
    for (int values : {1, 2, 5, 30})
      for (int trial = 0; trial < 3; ++trial) {
        const std::vector<int> truth = random_labels(rng, n, values);
        const std::vector<int> labels = random_labels(rng, n, values + trial);
        std::vector<double> weights(n);
        for (auto& w : weights) w = area(rng);
        SCOPED_TRACE(testing::Message() << "n " << n << " values " << values << " trial " << trial);

        EXPECT_NEAR(rand_index(truth, labels), reference_rand_index(truth, labels), 1e-9);

        double total = 0;
        for (double w : weights) total += w;
        const Hamming h = hamming_distance(truth, labels, weights);
        EXPECT_NEAR(h.missing, reference_directional_hamming(labels, truth, weights) / total, 1e-9);
        EXPECT_NEAR(h.false_alarm, reference_directional_hamming(truth, labels, weights) / total, 1e-9);
        EXPECT_NEAR(h.distance, (h.missing + h.false_alarm) / 2, 1e-12);
        const std::vector<double> ones(n, 1.0);
        EXPECT_NEAR(hamming_distance(truth, labels).missing,
                    reference_directional_hamming(labels, truth, ones) / n, 1e-9);

        const std::set<int> tr(truth.begin(), truth.end()), lr(labels.begin(), labels.end());
        const bool trivial = tr.size() <= 1 || lr.size() <= 1 || tr.size() == n || lr.size() == n;
        const std::vector<double> tl = reference_refinement_error(truth, labels);
        const std::vector<double> lt = reference_refinement_error(labels, truth);
        double sum_tl = 0, sum_lt = 0, local = 0;
        for (std::size_t p = 0; p < n; ++p) {
          sum_tl += tl[p];
          sum_lt += lt[p];
          local += std::min(tl[p], lt[p]);
        }
        const ConsistencyError e = consistency_error(truth, labels);
        EXPECT_NEAR(e.global, trivial ? 0.0 : std::min(sum_tl, sum_lt) / n, 1e-9);
        EXPECT_NEAR(e.local, trivial ? 0.0 : local / n, 1e-9);

        // Matching: brute force on small label sets, over the assigned segments only.
        if (tr.size() <= 5 && lr.size() <= 6) {
          std::map<int, std::size_t> row, col;
          for (int t : tr) row.emplace(t, row.size());
          for (int s : lr)
            if (s != -1) col.emplace(s, col.size());
          std::vector<std::vector<double>> table(row.size(), std::vector<double>(col.size(), 0));
          for (std::size_t i = 0; i < n; ++i)
            if (labels[i] != -1) table[row[truth[i]]][col[labels[i]]] += 1;
          std::vector<char> used(col.size(), 0);
          EXPECT_NEAR(match_parts(truth, labels).accuracy, brute_force_matching(table, 0, used) / n, 1e-12);
        }
      }
}
