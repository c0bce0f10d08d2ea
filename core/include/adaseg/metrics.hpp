// Agreement between a segmentation and a ground truth.
//
// Besides the adjusted Rand index, the measures of Chen, Golovinskiy & Funkhouser, "A benchmark
// for 3D mesh segmentation" (SIGGRAPH 2009), with the Princeton benchmark's conventions, and a
// one-to-one matching of segments to true parts for point clouds. Every measure is computed
// from the contingency table (the overlap of each true part with each segment), built in one
// O(N) pass and held sparsely: O(N + cells) time, no pair of elements is ever visited.
//
// Labels: every value is a part, -1 included (as in adjusted_rand_index), except in
// match_parts, where segment -1 means "unassigned" and is never matched to a part.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace adaseg {

// Hubert and Arabie's adjusted Rand index: 1 for identical partitions (up to relabelling),
// about 0 for a random one. Every label value is a part, -1 included.
double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& labels);

// Number of distinct labels other than -1.
std::size_t segment_count(const std::vector<int>& labels);

// The overlaps of two labellings of the same N elements. Parts (truth values) and segments
// (label values) are numbered 0.. in order of first appearance; part_value / segment_value
// give the original values back. Cells are the non-zero overlaps, sorted by (part, segment).
// weight: the total weight of each (unit weights when none are given).
struct Contingency {
  struct Cell {
    std::uint32_t part, segment;
    double count;   // elements in both
    double weight;  // their total weight
  };
  std::vector<int> part_value, segment_value;
  std::vector<Cell> cells;
  std::vector<double> part_count, segment_count, part_weight, segment_weight;
  double count = 0, weight = 0;
};
// Throws std::invalid_argument when the sizes differ, or a weight is negative or not finite.
Contingency contingency(const std::vector<int>& truth, const std::vector<int>& labels,
                        const std::vector<double>& weights = {});

// Rand index (Chen et al. Eq. 1): the fraction of the N(N-1)/2 pairs of elements on which the
// two partitions agree (together in both, or apart in both). The benchmark reports 1 - RI.
// 1 for fewer than two elements.
double rand_index(const std::vector<int>& truth, const std::vector<int>& labels);

// Hamming distance (Chen et al., after Huang & Dom). The directional distance
// D(A => B) = sum over the regions R of B of the weight of R outside the region of A that
// overlaps R most. With weights w (face areas on a mesh; 1 each when empty):
//   missing      Rm = D(labels => truth) / W  (of each true part, what its best segment misses)
//   false_alarm  Rf = D(truth => labels) / W  (of each segment, what lies outside its best part)
//   distance     (Rm + Rf) / 2.
// Ties between equally large overlaps do not change the value.
struct Hamming {
  double missing = 0, false_alarm = 0, distance = 0;
};
Hamming hamming_distance(const std::vector<int>& truth, const std::vector<int>& labels,
                         const std::vector<double>& weights = {});

// Global and local consistency error (Martin et al. 2001, as Chen et al. use them). With
// R(S, p) the region of S containing element p and E(A, B, p) = |R(A,p) \ R(B,p)| / |R(A,p)|:
//   GCE = min(sum_p E(T, L, p), sum_p E(L, T, p)) / N,  LCE = sum_p min(E(T,L,p), E(L,T,p)) / N.
// Both count elements. The benchmark's convention: both are 0 when either labelling has a single
// region or one element per region (the measures are then trivially 0 or meaningless).
struct ConsistencyError {
  double global = 0, local = 0;
};
ConsistencyError consistency_error(const std::vector<int>& truth, const std::vector<int>& labels);

// Point-cloud measures from a one-to-one matching of segments to true parts.
//   accuracy: the matching (each part to at most one segment and back, segment -1 never used)
//     that covers the most elements, found by the Hungarian algorithm on the contingency
//     table (O(k^2 l) for k <= l), as a fraction of all N elements.
//   part_segment[p]: the segment value matched to part p (in Contingency's part order, values
//     in part_value), or -1 when none is.
//   over_segmented: true parts split among two or more segments (other than -1) that each
//     hold at least `share` of the part's elements.
//   under_segmented: segments (other than -1) that hold at least `share` of the elements of
//     each of two or more true parts.
struct PartMatching {
  double accuracy = 0;
  std::vector<int> part_value, part_segment;
  std::size_t over_segmented = 0, under_segmented = 0;
};
PartMatching match_parts(const std::vector<int>& truth, const std::vector<int>& labels,
                         double share = 0.1);

// The Hungarian algorithm: an assignment of rows to distinct columns of a rows x cols matrix
// (row-major) with the largest total, every row assigned when rows <= cols and every column
// when cols < rows. Returns, per row, its column or -1. O(min^2 max).
std::vector<int> max_weight_assignment(const std::vector<double>& matrix, std::size_t rows,
                                       std::size_t cols);

}  // namespace adaseg
