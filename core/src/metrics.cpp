#include "adaseg/metrics.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace adaseg {

double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& labels) {
  if (truth.size() != labels.size())
    throw std::invalid_argument("adjusted_rand_index: " + std::to_string(truth.size()) +
                                " true labels for " + std::to_string(labels.size()) + " labels");
  const double n = static_cast<double>(truth.size());
  auto pairs = [](double c) { return c * (c - 1) / 2; };
  std::unordered_map<std::uint64_t, double> joint;
  std::unordered_map<int, double> rows, cols;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(truth[i])) << 32) |
                              static_cast<std::uint32_t>(labels[i]);
    joint[key] += 1;
    rows[truth[i]] += 1;
    cols[labels[i]] += 1;
  }
  double index = 0, a = 0, b = 0;
  for (const auto& [key, c] : joint) index += pairs(c);
  for (const auto& [key, c] : rows) a += pairs(c);
  for (const auto& [key, c] : cols) b += pairs(c);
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

}  // namespace adaseg
