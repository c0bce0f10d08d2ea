#include "adaseg/region_growing.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>

namespace adaseg {

Segments grow_regions(const Neighbourhoods& neighbourhoods, const Normals& normals,
                      const Connectivity& connectivity,
                      const std::vector<std::uint32_t>& seed_order, double sigma,
                      NormalReference reference) {
  const std::size_t n = neighbourhoods.point_count();
  Segments result;
  result.labels.assign(n, -1);
  std::deque<std::uint32_t> region_seeds;  // Sc
  // Points that have been region seeds. A point of the segment that joined through one seed
  // without being connected to it may still be connected to a later one: it becomes a seed
  // then, so the segment does not depend on the order its points are visited in.
  std::vector<char> seeded(n, 0);
  for (const std::uint32_t seed : seed_order) {
    if (result.labels[seed] >= 0) continue;
    const int label = static_cast<int>(result.segment_seeds.size());
    result.segment_seeds.push_back(seed);
    result.labels[seed] = label;
    seeded[seed] = 1;
    region_seeds.assign(1, seed);
    while (!region_seeds.empty()) {
      const std::uint32_t current = region_seeds.front();
      region_seeds.pop_front();
      const Eigen::RowVector3d ref =
          normals.row(reference == NormalReference::CurrentSeed ? current : seed);
      for (const std::uint32_t* q = neighbourhoods.begin(current); q != neighbourhoods.end(current); ++q) {
        const int existing = result.labels[*q];
        if ((existing >= 0 && existing != label) || seeded[*q]) continue;
        if (1.0 - std::fabs(normals.row(*q).dot(ref)) >= sigma) continue;
        result.labels[*q] = label;
        if (connectivity.connected(current, *q)) {
          seeded[*q] = 1;
          region_seeds.push_back(*q);
        }
      }
    }
  }
  return result;
}

namespace {
int find_root(std::vector<int>& parent, int s) {
  while (parent[s] != s) s = parent[s] = parent[parent[s]];
  return s;
}
}  // namespace

void resolve_small_segments(Segments& segments, const Neighbourhoods& neighbourhoods,
                            std::size_t min_size, std::size_t min_isolated_size,
                            SmallSegmentPolicy policy) {
  const int count = static_cast<int>(segments.segment_seeds.size());
  std::vector<std::size_t> size(count, 0);
  for (int l : segments.labels)
    if (l >= 0) ++size[l];
  std::vector<int> parent(count);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<bool> unassigned(count, false);

  if (policy != SmallSegmentPolicy::Keep) {
    std::vector<int> small;
    for (int s = 0; s < count; ++s)
      if (size[s] < min_size) small.push_back(s);
    std::stable_sort(small.begin(), small.end(), [&](int a, int b) { return size[a] < size[b]; });
    if (policy == SmallSegmentPolicy::Unassign) {
      for (int s : small) unassigned[s] = true;
    } else {
      // Members of each small segment, to count the neighbour pairs it shares with others.
      std::vector<std::vector<std::uint32_t>> members(count);
      for (std::size_t i = 0; i < segments.labels.size(); ++i) {
        const int l = segments.labels[i];
        if (l >= 0 && size[l] < min_size) members[l].push_back(static_cast<std::uint32_t>(i));
      }
      std::vector<std::size_t> root_size = size;
      std::vector<std::size_t> shared(count, 0);
      std::vector<int> touched;
      for (int s : small) {
        const int root = find_root(parent, s);
        if (root_size[root] >= min_size) continue;  // already grown by an earlier merge
        for (std::uint32_t i : members[s])
          for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j) {
            const int l = segments.labels[*j];
            if (l < 0) continue;
            const int other = find_root(parent, l);
            if (other == root || unassigned[other]) continue;
            if (shared[other]++ == 0) touched.push_back(other);
          }
        int target = -1;
        for (int t : touched)
          if (target < 0 || shared[t] > shared[target] || (shared[t] == shared[target] && t < target))
            target = t;
        for (int t : touched) shared[t] = 0;
        touched.clear();
        if (target < 0) {
          // Isolated: a part of its own (a separate leaf, an object), or noise when tiny.
          if (root_size[root] < min_isolated_size) unassigned[root] = true;
          continue;
        }
        parent[root] = target;
        root_size[target] += root_size[root];
        members[target].insert(members[target].end(), members[root].begin(), members[root].end());
      }
    }
  }

  // Renumber the surviving roots in their original (seed) order.
  std::vector<int> new_label(count, -1);
  std::vector<std::uint32_t> seeds;
  for (int s = 0; s < count; ++s)
    if (find_root(parent, s) == s && !unassigned[s]) {
      new_label[s] = static_cast<int>(seeds.size());
      seeds.push_back(segments.segment_seeds[s]);
    }
  for (int& l : segments.labels)
    if (l >= 0) {
      const int root = find_root(parent, l);
      l = unassigned[root] ? -1 : new_label[root];
    }
  segments.segment_seeds = std::move(seeds);
}

}  // namespace adaseg
