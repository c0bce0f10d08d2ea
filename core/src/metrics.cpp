#include "adaseg/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace adaseg {
namespace {

void check_sizes(const char* what, const std::vector<int>& truth, const std::vector<int>& labels) {
  if (truth.size() != labels.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(truth.size()) +
                                " true labels for " + std::to_string(labels.size()) + " labels");
}

double pairs(double c) { return c * (c - 1) / 2; }

// Values numbered 0.. in order of first appearance.
std::vector<std::uint32_t> number(const std::vector<int>& values, std::vector<int>& value_of) {
  std::unordered_map<int, std::uint32_t> id;
  std::vector<std::uint32_t> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    auto [it, added] = id.emplace(values[i], static_cast<std::uint32_t>(value_of.size()));
    if (added) value_of.push_back(values[i]);
    out[i] = it->second;
  }
  return out;
}

}  // namespace

double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& labels) {
  check_sizes("adjusted_rand_index", truth, labels);
  const Contingency c = contingency(truth, labels);
  double index = 0, a = 0, b = 0;
  for (const auto& cell : c.cells) index += pairs(cell.count);
  for (double r : c.part_count) a += pairs(r);
  for (double s : c.segment_count) b += pairs(s);
  const double n = c.count;
  const double expected = n > 1 ? a * b / pairs(n) : 0.0;
  const double maximum = (a + b) / 2;
  if (maximum == expected) return 1.0;  // both partitions trivial and equal
  return (index - expected) / (maximum - expected);
}

std::size_t segment_count(const std::vector<int>& labels) {
  std::unordered_set<int> distinct(labels.begin(), labels.end());
  distinct.erase(-1);
  return distinct.size();
}

Contingency contingency(const std::vector<int>& truth, const std::vector<int>& labels,
                        const std::vector<double>& weights) {
  check_sizes("contingency", truth, labels);
  if (!weights.empty() && weights.size() != truth.size())
    throw std::invalid_argument("contingency: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(truth.size()) + " labels");
  Contingency c;
  const std::vector<std::uint32_t> part = number(truth, c.part_value);
  const std::vector<std::uint32_t> segment = number(labels, c.segment_value);
  const std::size_t k = c.part_value.size(), l = c.segment_value.size();
  c.part_count.assign(k, 0);
  c.part_weight.assign(k, 0);
  c.segment_count.assign(l, 0);
  c.segment_weight.assign(l, 0);
  std::unordered_map<std::uint64_t, std::size_t> cell_of;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument("contingency: weight " + std::to_string(i) + " is " +
                                  std::to_string(w) + "; weights must be finite and >= 0");
    const std::uint64_t key = (static_cast<std::uint64_t>(part[i]) << 32) | segment[i];
    auto [it, added] = cell_of.emplace(key, c.cells.size());
    if (added) c.cells.push_back({part[i], segment[i], 0, 0});
    c.cells[it->second].count += 1;
    c.cells[it->second].weight += w;
    c.part_count[part[i]] += 1;
    c.part_weight[part[i]] += w;
    c.segment_count[segment[i]] += 1;
    c.segment_weight[segment[i]] += w;
    c.count += 1;
    c.weight += w;
  }
  std::sort(c.cells.begin(), c.cells.end(), [](const Contingency::Cell& a, const Contingency::Cell& b) {
    return a.part < b.part || (a.part == b.part && a.segment < b.segment);
  });
  return c;
}

double rand_index(const std::vector<int>& truth, const std::vector<int>& labels) {
  check_sizes("rand_index", truth, labels);
  const Contingency c = contingency(truth, labels);
  if (c.count < 2) return 1.0;
  // Disagreeing pairs: together in exactly one partition.
  double together_both = 0, together_truth = 0, together_labels = 0;
  for (const auto& cell : c.cells) together_both += pairs(cell.count);
  for (double r : c.part_count) together_truth += pairs(r);
  for (double s : c.segment_count) together_labels += pairs(s);
  const double disagree = together_truth + together_labels - 2 * together_both;
  return 1.0 - disagree / pairs(c.count);
}

Hamming hamming_distance(const std::vector<int>& truth, const std::vector<int>& labels,
                         const std::vector<double>& weights) {
  check_sizes("hamming_distance", truth, labels);
  const Contingency c = contingency(truth, labels, weights);
  Hamming h;
  if (!(c.weight > 0)) return h;
  std::vector<double> best_of_part(c.part_value.size(), 0), best_of_segment(c.segment_value.size(), 0);
  for (const auto& cell : c.cells) {
    best_of_part[cell.part] = std::max(best_of_part[cell.part], cell.weight);
    best_of_segment[cell.segment] = std::max(best_of_segment[cell.segment], cell.weight);
  }
  double missing = 0, false_alarm = 0;
  for (std::size_t p = 0; p < best_of_part.size(); ++p) missing += c.part_weight[p] - best_of_part[p];
  for (std::size_t s = 0; s < best_of_segment.size(); ++s)
    false_alarm += c.segment_weight[s] - best_of_segment[s];
  h.missing = missing / c.weight;
  h.false_alarm = false_alarm / c.weight;
  h.distance = (h.missing + h.false_alarm) / 2;
  return h;
}

ConsistencyError consistency_error(const std::vector<int>& truth, const std::vector<int>& labels) {
  check_sizes("consistency_error", truth, labels);
  const Contingency c = contingency(truth, labels);
  ConsistencyError e;
  const std::size_t k = c.part_value.size(), l = c.segment_value.size();
  const auto trivial = [&](std::size_t regions) { return regions <= 1 || regions == truth.size(); };
  if (trivial(k) || trivial(l)) return e;
  // Every element of a cell has the same E(T, L, p) = (r - n) / r and E(L, T, p) = (s - n) / s.
  double truth_in_labels = 0, labels_in_truth = 0, local = 0;
  for (const auto& cell : c.cells) {
    const double r = c.part_count[cell.part], s = c.segment_count[cell.segment];
    const double tl = (r - cell.count) / r, lt = (s - cell.count) / s;
    truth_in_labels += cell.count * tl;
    labels_in_truth += cell.count * lt;
    local += cell.count * std::min(tl, lt);
  }
  e.global = std::min(truth_in_labels, labels_in_truth) / c.count;
  e.local = local / c.count;
  return e;
}

std::vector<int> max_weight_assignment(const std::vector<double>& matrix, std::size_t rows,
                                       std::size_t cols) {
  if (matrix.size() != rows * cols)
    throw std::invalid_argument("max_weight_assignment: matrix of " + std::to_string(matrix.size()) +
                                " values is not " + std::to_string(rows) + " x " + std::to_string(cols));
  std::vector<int> result(rows, -1);
  if (rows == 0 || cols == 0) return result;
  // Shortest augmenting paths with row and column potentials, on costs -weight, the smaller
  // dimension as rows (n <= m): each of the n rows is added by one Dijkstra-like pass, O(n m).
  const bool transposed = rows > cols;
  const std::size_t n = transposed ? cols : rows, m = transposed ? rows : cols;
  auto cost = [&](std::size_t i, std::size_t j) {  // 1-based
    return transposed ? -matrix[(j - 1) * cols + (i - 1)] : -matrix[(i - 1) * cols + (j - 1)];
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0), minimum(m + 1);
  std::vector<std::size_t> row_of(m + 1, 0), previous(m + 1, 0);  // row_of[j]: 0 = free
  std::vector<char> visited(m + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    row_of[0] = i;
    std::size_t column = 0;
    std::fill(minimum.begin(), minimum.end(), inf);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[column] = 1;
      const std::size_t row = row_of[column];
      double step = inf;
      std::size_t next = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double reduced = cost(row, j) - u[row] - v[j];
        if (reduced < minimum[j]) {
          minimum[j] = reduced;
          previous[j] = column;
        }
        if (minimum[j] < step) {
          step = minimum[j];
          next = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (visited[j]) {
          u[row_of[j]] += step;
          v[j] -= step;
        } else {
          minimum[j] -= step;
        }
      }
      column = next;
    } while (row_of[column] != 0);
    // Flip the augmenting path back to the start.
    do {
      const std::size_t before = previous[column];
      row_of[column] = row_of[before];
      column = before;
    } while (column != 0);
  }
  for (std::size_t j = 1; j <= m; ++j) {
    if (row_of[j] == 0) continue;
    if (transposed)
      result[j - 1] = static_cast<int>(row_of[j] - 1);
    else
      result[row_of[j] - 1] = static_cast<int>(j - 1);
  }
  return result;
}

PartMatching match_parts(const std::vector<int>& truth, const std::vector<int>& labels, double share) {
  check_sizes("match_parts", truth, labels);
  if (!(share > 0 && share <= 1))
    throw std::invalid_argument("match_parts: share must be in (0, 1]; got " + std::to_string(share));
  const Contingency c = contingency(truth, labels);
  PartMatching result;
  result.part_value = c.part_value;
  const std::size_t k = c.part_value.size(), l = c.segment_value.size();
  result.part_segment.assign(k, -1);
  if (c.count == 0) return result;
  // Dense k x l' table over the assigned segments only.
  std::vector<int> column_of(l, -1), segment_of_column;
  for (std::size_t s = 0; s < l; ++s)
    if (c.segment_value[s] != -1) {
      column_of[s] = static_cast<int>(segment_of_column.size());
      segment_of_column.push_back(static_cast<int>(s));
    }
  const std::size_t columns = segment_of_column.size();
  std::vector<double> table(k * columns, 0);
  std::vector<std::size_t> big_segments_of_part(k, 0), big_parts_of_segment(l, 0);
  for (const auto& cell : c.cells) {
    if (column_of[cell.segment] < 0) continue;
    table[cell.part * columns + static_cast<std::size_t>(column_of[cell.segment])] = cell.count;
    if (cell.count >= share * c.part_count[cell.part]) ++big_segments_of_part[cell.part];
  }
  for (const auto& cell : c.cells)
    if (column_of[cell.segment] >= 0 && cell.count >= share * c.part_count[cell.part])
      ++big_parts_of_segment[cell.segment];
  for (std::size_t p = 0; p < k; ++p) result.over_segmented += big_segments_of_part[p] >= 2;
  for (std::size_t s = 0; s < l; ++s) result.under_segmented += big_parts_of_segment[s] >= 2;
  const std::vector<int> assignment = max_weight_assignment(table, k, columns);
  double matched = 0;
  for (std::size_t p = 0; p < k; ++p) {
    const int column = assignment[p];
    if (column < 0) continue;
    const double overlap = table[p * columns + static_cast<std::size_t>(column)];
    if (overlap <= 0) continue;  // a forced pairing with nothing in common is no match
    matched += overlap;
    result.part_segment[p] = c.segment_value[static_cast<std::size_t>(segment_of_column[static_cast<std::size_t>(column)])];
  }
  result.accuracy = matched / c.count;
  return result;
}

}  // namespace adaseg
