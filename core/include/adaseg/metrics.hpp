// Agreement between a segmentation and a ground truth.
#pragma once

#include <cstddef>
#include <vector>

namespace adaseg {

// Hubert and Arabie's adjusted Rand index: 1 for identical partitions (up to relabelling),
// about 0 for a random one. Every label value is a part, -1 included.
double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& labels);

// Number of distinct labels other than -1.
std::size_t segment_count(const std::vector<int>& labels);

}  // namespace adaseg
