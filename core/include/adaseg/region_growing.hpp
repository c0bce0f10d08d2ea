// Region growing from the ranked seeds (Algorithm 2) and what becomes of tiny segments.
#pragma once

#include "adaseg/connectivity.hpp"
#include "adaseg/neighbours.hpp"

#include <cstdint>
#include <vector>

namespace adaseg {

// Whose normal a candidate is compared with.
enum class NormalReference {
  CurrentSeed,  // the seed being expanded, as Algorithm 2 reads
  SegmentSeed,  // the seed that started the segment
};

struct Segments {
  std::vector<int> labels;                 // per point; -1 unassigned
  std::vector<std::uint32_t> segment_seeds;  // segment_seeds[k]: the point that started k
};

// Seeds are taken in seed_order; an unlabelled seed starts a segment. From the current seed
// c, every unlabelled q in FDN(c) with 1 - |n_q . n_ref| < sigma joins, and becomes a
// further seed of the segment when c and q are connected. Segments are numbered in the
// order they start.
Segments grow_regions(const Neighbourhoods& neighbourhoods, const Normals& normals,
                      const Connectivity& connectivity,
                      const std::vector<std::uint32_t>& seed_order, double sigma,
                      NormalReference reference);

enum class SmallSegmentPolicy {
  Merge,     // into the segment it shares most neighbour pairs with; an isolated one (no
             // neighbour pair with another segment) stays if it has min_isolated_size points,
             // else it is unassigned
  Unassign,  // label -1
  Keep,      // as grown
};

// Segments of fewer than min_size points, smallest first, are dealt with by policy; the
// rest are renumbered 0..k-1 keeping their order.
void resolve_small_segments(Segments& segments, const Neighbourhoods& neighbourhoods,
                            std::size_t min_size, std::size_t min_isolated_size,
                            SmallSegmentPolicy policy);

}  // namespace adaseg
