// libFuzzer target for adaseg::segment on small fuzzed clouds. The input is read as
//   byte 0: the options (normal method, relocation, curvature gain, connectivity, reference,
//           small-segment policy), byte 1: sigma = (byte + 1) / 256,
//   then 6 bytes per point: three int16 coordinates in units of 1/64 (scripts/fuzz gives at
//   most 200 points: degenerate geometry needs few points, and fewer run faster), so that duplicates,
//   lines, planes and grids are common.
// segment may refuse a cloud only with std::invalid_argument (too few points, all identical,
// all on one line, too much memory); a result must be a labelling: one label per point in
// [-1, segments), every segment non-empty, seeds[k] a point of segment k; and the same
// labelling with two threads as with one.
#include "adaseg/segment.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <vector>

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_segment: %s\n", what);
  std::abort();
}

adaseg::Params params_of(std::uint8_t options, std::uint8_t sigma) {
  adaseg::Params p;
  p.sigma = (sigma + 1) / 256.0;
  p.threads = 1;
  p.max_neighbour_bytes = std::size_t{64} << 20;
  p.normal_method = (options & 1) ? adaseg::NormalMethod::Robust : adaseg::NormalMethod::Pca;
  p.relocation = (options & 2) ? adaseg::NoiseRelocation::Off : adaseg::NoiseRelocation::On;
  p.curvature_gain = (options & 4) ? adaseg::CurvatureGain::Printed : adaseg::CurvatureGain::One;
  p.connectivity = (options & 8) ? adaseg::ConnectivityRule::Own : adaseg::ConnectivityRule::Mutual;
  p.normal_reference = (options & 16) ? adaseg::NormalReference::SegmentSeed : adaseg::NormalReference::CurrentSeed;
  const int policy = (options >> 5) % 3;
  p.small_segments = policy == 0 ? adaseg::SmallSegmentPolicy::Merge
                     : policy == 1 ? adaseg::SmallSegmentPolicy::Unassign
                                   : adaseg::SmallSegmentPolicy::Keep;
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const adaseg::Params params = params_of(data[0], data[1]);
  const std::size_t n = (size - 2) / 6;
  adaseg::Points points(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      std::int16_t v;
      std::memcpy(&v, data + 2 + 6 * i + 2 * a, 2);
      points(static_cast<Eigen::Index>(i), a) = v / 64.0;
    }
  adaseg::Result r;
  try {
    r = adaseg::segment(points, params);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_segment: not an invalid_argument: %s\n", e.what());
    std::abort();
  }
  if (r.labels.size() != n) bug("not one label per point");
  if (r.seeds.size() != r.segment_count) bug("not one seed per segment");
  std::vector<std::size_t> members(r.segment_count, 0);
  for (int label : r.labels) {
    if (label < -1 || label >= static_cast<int>(r.segment_count)) bug("a label out of range");
    if (label >= 0) ++members[static_cast<std::size_t>(label)];
  }
  for (std::size_t k = 0; k < r.segment_count; ++k) {
    if (members[k] == 0) bug("an empty segment");
    if (r.seeds[k] >= n || r.labels[r.seeds[k]] != static_cast<int>(k)) bug("a seed outside its segment");
  }
  adaseg::Params two_threads = params;
  two_threads.threads = 2;
  const adaseg::Result r2 = adaseg::segment(points, two_threads);
  if (r2.labels != r.labels || r2.seeds != r.seeds) bug("two threads gave another labelling than one");
  return 0;
}
