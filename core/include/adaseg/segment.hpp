// The whole method (Algorithms 1 and 2): adaseg::segment(points, params, progress).
//
// Everything but the last stage is independent of sigma, so it is split in two: analyse()
// runs Eqs. 1-12 once, grow() runs Algorithm 2 for one sigma. segment() is both.
#pragma once

#include "adaseg/curvature.hpp"
#include "adaseg/connectivity.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/normals.hpp"
#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"
#include "adaseg/region_growing.hpp"
#include "adaseg/scale.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace adaseg {

enum class NoiseRelocation { Off, On };

// Every field has a documented, measured default (docs/algorithm.md); sigma is the one a
// user is expected to set.
struct Params {
  // Normal threshold of Algorithm 2 on the 1 - |cos| scale, in (0, 1]: a candidate joins when
  // 1 - |n_q . n_c| < sigma. Small: more segments; 1: one segment per connected part.
  // Unset: automatic, sigma_factor times the cloud's own normal spread (Analysis); measured
  // worse than the fixed default on held-out data, so an option (docs/algorithm.md).
  std::optional<double> sigma = 0.005;
  double sigma_factor = 2.0;
  int threads = 0;  // 0: OpenMP's default
  // The neighbour lists (4 bytes per neighbour pair) may use at most this much memory; a
  // cloud that would need more is refused before the search. 0: half the physical memory.
  std::size_t max_neighbour_bytes = 0;

  // Advanced options: the readings of the paper where it is ambiguous.
  // With relocation on, normals come from Eq. 9's plane fit and normal_method is not used.
  NormalMethod normal_method = NormalMethod::Pca;
  RobustNormalParams robust_normals;
  NoiseRelocation relocation = NoiseRelocation::On;
  CurvatureGain curvature_gain = CurvatureGain::One;
  ConnectivityRule connectivity = ConnectivityRule::Mutual;
  NormalReference normal_reference = NormalReference::CurrentSeed;
  SmallSegmentPolicy small_segments = SmallSegmentPolicy::Merge;
  // Segments smaller than this many mean neighbourhoods (mean |FDN|) are small.
  double min_segment_neighbourhoods = 2.0;
  // A small segment with no neighbour in another segment stays a segment when it has at least
  // this many mean neighbourhoods of points; smaller, it is noise (label -1).
  double min_isolated_neighbourhoods = 1.0;
  NeighbourhoodRadiusParams radius;
};

// Throws std::invalid_argument naming the parameter when a value is out of range.
void validate(const Params& params);

struct StageTiming {
  std::string stage;
  double seconds;
};

// The sigma-independent part. Arrays are per point in the input order; points with a
// non-finite coordinate are left out of every stage (their entries are NaN).
struct Analysis {
  std::size_t point_count = 0;
  std::vector<std::uint32_t> finite_points;  // input indices of the points used
  double initial_radius = 0;                 // alpha0 (Eq. 1)
  double radius = 0;                         // alpha (Eq. 3)
  double mean_neighbours = 0;                // mean |FDN(p)|
  double normal_spread = 0;                  // median over p of mean 1 - |n_p . n_q|, q in FDN(p)
  Eigen::VectorXd density, diversity, score, curvature;
  Normals normals;
  Points relocated;  // p~ (Eq. 9) where relocation ran; else empty
  std::vector<StageTiming> timings;

  // Internal, in the spatial order the stages ran in; used by grow().
  struct Work;
  std::shared_ptr<const Work> work;
};

struct Result {
  std::vector<int> labels;  // per input point; -1 for non-finite points and unassigned noise
  std::vector<std::size_t> seeds;  // seeds[k]: input index of the point that started segment k
  std::size_t segment_count = 0;
  double sigma = 0;  // the threshold used (automatic or given)
  Analysis analysis;
  std::vector<StageTiming> timings;  // analysis stages then growing
};

// The points segment() reads: an adaseg::Points, or any N x 3 block of doubles whose rows are
// each contiguous (an Eigen::Map of a C-ordered NumPy float64 array, say), without a copy.
using PointsView = Eigen::Ref<const Points>;

// Throws std::invalid_argument for unusable points (too few finite ones, all identical, all
// on one line), Cancelled when progress asked to stop.
Analysis analyse(const PointsView& points, const Params& params = {},
                 const ProgressCallback& progress = {});
Result grow(const Analysis& analysis, const Params& params,
            const ProgressCallback& progress = {});
Result segment(const PointsView& points, const Params& params = {},
               const ProgressCallback& progress = {});

// Smallest number of finite points segment() accepts.
constexpr std::size_t min_point_count = 16;

}  // namespace adaseg
