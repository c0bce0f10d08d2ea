// The whole pipeline, adaseg::segment: accuracy on synthetic scenes, invariances,
// determinism, non-finite input, errors, cancellation and progress.
#include "adaseg/segment.hpp"

#include "adaseg/metrics.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/synthetic.hpp"
#include "stage_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace adaseg;
using namespace adaseg_test;

namespace {

Params single_threaded(double sigma = *Params{}.sigma) {
  Params p;
  p.threads = 1;
  p.sigma = sigma;
  return p;
}

std::vector<int> permuted_labels(const std::vector<int>& labels, const std::vector<std::uint32_t>& perm) {
  // Result on the shuffled cloud, mapped back: out[perm[k]] = labels[k].
  std::vector<int> out(labels.size());
  for (std::size_t k = 0; k < perm.size(); ++k) out[perm[k]] = labels[k];
  return out;
}

// Every labelled value is in 0..k-1, k = segment_count = seeds.size(), and seed k has
// label k.
void expect_consistent(const Result& r) {
  ASSERT_EQ(r.seeds.size(), r.segment_count);
  EXPECT_EQ(segment_count(r.labels), r.segment_count);
  for (int l : r.labels) {
    ASSERT_GE(l, -1);
    ASSERT_LT(l, static_cast<int>(r.segment_count));
  }
  for (std::size_t k = 0; k < r.seeds.size(); ++k) {
    ASSERT_LT(r.seeds[k], r.labels.size());
    EXPECT_EQ(r.labels[r.seeds[k]], static_cast<int>(k)) << "seed " << k;
  }
}

// Distance to the crease line x = z = 0 of adaseg::crease.
double crease_distance(const Points& p, Eigen::Index i) { return std::hypot(p(i, 0), p(i, 2)); }

}  // namespace

// ---------------------------------------------------------------------------------------
// Accuracy

// sigma = 0.05 (normals within about 18 degrees): inside each plane the normals agree
// exactly (1 - |cos| = 0), across the crease they differ by 1 - cos 90 = 1, so any sigma
// well inside (0, 1) keeps the planes apart and whole; growth across the crease band is
// stopped by connectivity (the curvature ridge) rather than by sigma, and 0.01..0.1 all
// give two segments. What ARI loses is a band, a fraction of alpha wide, beside the crease
// that the first-grown plane takes; PCA blurs normals over alpha, so that band is wider
// with PCA normals (measured ARI 0.93..0.97 over seeds) than with robust ones (0.96..0.98).
TEST(Segment, NinetyDegreeCreaseGivesTwoSegments) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LabelledPoints c = crease(20000, 90, 0, seed);
    struct Reading {
      NormalMethod method;
      NoiseRelocation relocation;
      double min_ari;
    };
    for (const Reading& reading : {Reading{NormalMethod::Pca, NoiseRelocation::Off, 0.92},
                                   Reading{NormalMethod::Robust, NoiseRelocation::Off, 0.95},
                                   Reading{NormalMethod::Pca, NoiseRelocation::On, 0.92}}) {
      Params params = single_threaded(0.05);
      params.normal_method = reading.method;
      params.relocation = reading.relocation;
      const Result r = segment(c.points, params);
      expect_consistent(r);
      EXPECT_EQ(r.segment_count, 2u) << "seed " << seed;
      const double ari = adjusted_rand_index(c.labels, r.labels);
      EXPECT_GT(ari, reading.min_ari) << "seed " << seed << " relocation " << (reading.relocation == NoiseRelocation::On);
      // Mistakes only near the crease.
      std::map<int, std::map<int, int>> table;
      for (std::size_t i = 0; i < c.labels.size(); ++i) ++table[c.labels[i]][r.labels[i]];
      for (int t : {0, 1}) {
        int majority = -1, best = 0;
        for (const auto& [l, n] : table[t])
          if (n > best) best = n, majority = l;
        for (std::size_t i = 0; i < c.labels.size(); ++i)
          if (c.labels[i] == t && r.labels[i] != majority) {
            ASSERT_LT(crease_distance(c.points, static_cast<Eigen::Index>(i)), 1.5 * r.analysis.radius)
                << "seed " << seed << " point " << i;
          }
      }
    }
  }
}

TEST(Segment, PrimitivesSceneAtDefaults) {
  for (std::uint64_t seed : {1u, 2u}) {
    const LabelledPoints scene = primitives_scene(20000, 0, seed);
    const Result r = segment(scene.points);
    expect_consistent(r);
    EXPECT_GT(adjusted_rand_index(scene.labels, r.labels), 0.8) << "seed " << seed;
    // Ten parts; the defaults (chosen for plants and these scenes together, docs/algorithm.md)
    // split the curved parts a little: 14 and 16 segments were measured at 20k points.
    EXPECT_GE(r.segment_count, 8u);
    EXPECT_LE(r.segment_count, 24u);
  }
}

TEST(Segment, AnalyseThenGrowEqualsSegment) {
  const LabelledPoints scene = primitives_scene(8000, 0, 4);
  const Params params = single_threaded();
  const Analysis analysis = analyse(scene.points, params);
  EXPECT_EQ(analysis.point_count, 8000u);
  EXPECT_EQ(analysis.finite_points.size(), 8000u);
  EXPECT_GT(analysis.radius, 0);
  EXPECT_GT(analysis.initial_radius, 0);
  for (double sigma : {0.01, 0.02, 0.1}) {
    Params p = params;
    p.sigma = sigma;
    const Result a = grow(analysis, p), b = segment(scene.points, p);
    EXPECT_EQ(a.labels, b.labels) << "sigma " << sigma;
    EXPECT_EQ(a.seeds, b.seeds);
    EXPECT_EQ(a.sigma, sigma);
  }
  // Larger sigma: no more segments than a smaller one on this scene.
  Params small = params, large = params;
  small.sigma = 0.005;
  large.sigma = 0.5;
  EXPECT_GE(grow(analysis, small).segment_count, grow(analysis, large).segment_count);
}

// ---------------------------------------------------------------------------------------
// Invariance and determinism

class SegmentInvariance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new LabelledPoints(primitives_scene(12000, 0.001, 7));
    reference_ = new Result(segment(scene_->points, single_threaded()));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete reference_;
  }
  static void expect_same_segmentation(const std::vector<int>& labels, std::size_t count) {
    EXPECT_EQ(count, reference_->segment_count);
    EXPECT_GE(adjusted_rand_index(reference_->labels, labels), 0.999);
  }
  static LabelledPoints* scene_;
  static Result* reference_;
};
LabelledPoints* SegmentInvariance::scene_ = nullptr;
Result* SegmentInvariance::reference_ = nullptr;

TEST_F(SegmentInvariance, ScalingBy1000) {
  const Result r = segment(scene_->points * 1000.0, single_threaded());
  expect_same_segmentation(r.labels, r.segment_count);
  EXPECT_NEAR(r.analysis.radius, 1000 * reference_->analysis.radius, 1e-9 * r.analysis.radius);
}

// Growing must not depend on the order candidates are visited in (the Morton order of the
// coordinates, which a rotation changes): a member connected to any seed of its segment
// becomes a seed itself.
TEST_F(SegmentInvariance, RotationAndTranslation) {
  for (double offset : {3.0, 1e6}) {
    const Points moved = transformed(scene_->points, generic_rotation(), Eigen::Vector3d(offset, -2 * offset, 0.5 * offset));
    const Result r = segment(moved, single_threaded());
    expect_same_segmentation(r.labels, r.segment_count);
    EXPECT_NEAR(r.analysis.radius, reference_->analysis.radius, 1e-6 * r.analysis.radius) << "offset " << offset;
  }
}

TEST_F(SegmentInvariance, DuplicatedPointsChangeNothingMuch) {
  // Every point twice (a scan merged with itself): no error, both copies of a point get the
  // same label, and the parts are found as well. (Not the identical segmentation: Eq. 1's
  // alpha0 = diag / cbrt(N) shrinks by 2^(1/3) when N doubles.)
  const Eigen::Index n = scene_->points.rows();
  Points doubled(2 * n, 3);
  doubled << scene_->points, scene_->points;
  const Result r = segment(doubled, single_threaded());
  for (Eigen::Index i = 0; i < n; ++i) ASSERT_EQ(r.labels[i], r.labels[i + n]) << "point " << i;
  const std::vector<int> first(r.labels.begin(), r.labels.begin() + n);
  EXPECT_GE(adjusted_rand_index(scene_->labels, first),
            adjusted_rand_index(scene_->labels, reference_->labels) - 0.1);
}

TEST_F(SegmentInvariance, ShufflingThePointOrder) {
  const std::vector<std::uint32_t> perm = random_permutation(scene_->points.rows(), 99);
  const Result r = segment(permuted_rows(scene_->points, perm), single_threaded());
  const std::vector<int> back = permuted_labels(r.labels, perm);
  expect_same_segmentation(back, r.segment_count);
  // The seeds are the same points.
  std::set<std::uint32_t> seeds_a, seeds_b;
  for (std::size_t s : reference_->seeds) seeds_a.insert(static_cast<std::uint32_t>(s));
  for (std::size_t s : r.seeds) seeds_b.insert(perm[s]);
  EXPECT_EQ(seeds_a, seeds_b);
}

TEST_F(SegmentInvariance, DeterministicAcrossThreadsAndRuns) {
  Params two = single_threaded();
  two.threads = 2;
  const Result a = segment(scene_->points, two), b = segment(scene_->points, two);
  EXPECT_EQ(a.labels, reference_->labels);
  EXPECT_EQ(a.seeds, reference_->seeds);
  EXPECT_EQ(b.labels, a.labels);
  const Result c = segment(scene_->points, single_threaded());
  EXPECT_EQ(c.labels, reference_->labels);
  // The analysis arrays too, bit for bit.
  EXPECT_TRUE(a.analysis.density.cwiseEqual(reference_->analysis.density).all());
  EXPECT_TRUE(a.analysis.curvature.cwiseEqual(reference_->analysis.curvature).all());
}

// ---------------------------------------------------------------------------------------
// Non-finite input

TEST(Segment, NonFinitePointsGetMinusOneAndDoNotChangeTheRest) {
  const LabelledPoints scene = primitives_scene(6000, 0, 8);
  const Result clean = segment(scene.points, single_threaded());
  // Insert NaN and infinite rows at various places.
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Eigen::RowVector3d> bad = {
      {nan, 0, 0}, {0, inf, 0}, {0, 0, -inf}, {nan, nan, nan}, {inf, -inf, nan}, {1, 2, nan}};
  const std::vector<std::size_t> where = {0, 10, 500, 2999, 4000, 6005};  // rows of the new cloud
  Points dirty(scene.points.rows() + static_cast<Eigen::Index>(bad.size()), 3);
  std::vector<bool> is_bad(dirty.rows(), false);
  std::vector<std::size_t> source(dirty.rows(), 0);  // row of the clean cloud
  std::size_t next_good = 0, next_bad = 0;
  for (Eigen::Index i = 0; i < dirty.rows(); ++i) {
    if (next_bad < bad.size() && static_cast<std::size_t>(i) == where[next_bad]) {
      dirty.row(i) = bad[next_bad++];
      is_bad[i] = true;
    } else {
      source[i] = next_good;
      dirty.row(i) = scene.points.row(static_cast<Eigen::Index>(next_good++));
    }
  }
  ASSERT_EQ(next_bad, bad.size());
  ASSERT_EQ(next_good, static_cast<std::size_t>(scene.points.rows()));
  const Result r = segment(dirty, single_threaded());
  expect_consistent(r);
  EXPECT_EQ(r.analysis.finite_points.size(), static_cast<std::size_t>(scene.points.rows()));
  EXPECT_EQ(r.segment_count, clean.segment_count);
  for (Eigen::Index i = 0; i < dirty.rows(); ++i) {
    if (is_bad[i]) {
      EXPECT_EQ(r.labels[i], -1) << "row " << i;
      EXPECT_TRUE(std::isnan(r.analysis.density[i]));
      EXPECT_TRUE(std::isnan(r.analysis.normals(i, 0)));
    } else {
      ASSERT_EQ(r.labels[i], clean.labels[source[i]]) << "row " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Errors

TEST(Segment, TooFewFinitePointsThrow) {
  const Points few = uniform_box(min_point_count - 1, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 1);
  EXPECT_THROW(segment(few), std::invalid_argument);
  EXPECT_THROW(segment(Points(0, 3)), std::invalid_argument);
  // Enough rows, but too few of them finite.
  Points mostly_nan = Points::Constant(100, 3, std::numeric_limits<double>::quiet_NaN());
  mostly_nan.topRows(min_point_count - 1) = few;
  EXPECT_THROW(segment(mostly_nan), std::invalid_argument);
  // Exactly the minimum works.
  const Points enough = uniform_box(min_point_count, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 2);
  const Result r = segment(enough, single_threaded());
  expect_consistent(r);
  EXPECT_EQ(r.labels.size(), min_point_count);
}

TEST(Segment, DegenerateCloudsThrow) {
  const Points same = Points::Constant(200, 3, 1.5);
  EXPECT_THROW(segment(same), std::invalid_argument);
  Points line(200, 3);
  for (Eigen::Index i = 0; i < line.rows(); ++i) line.row(i) = Eigen::RowVector3d(1, 2, -3) * (0.01 * i) + Eigen::RowVector3d(5, 5, 5);
  EXPECT_THROW(segment(line), std::invalid_argument);
  // The same line far from the origin.
  EXPECT_THROW(segment(line.rowwise() + Eigen::RowVector3d(1e6, -1e6, 1e6)), std::invalid_argument);
}

TEST(Segment, ExtentsBeyond1e100OrBelow1eMinus100AreRefusedBetweenScaleFree) {
  // 1e300 (finite, but squared distances are not) used to hang in the radius stage (found by
  // the hostile-input table).
  const Points p = primitives_scene(1000, 0, 1).points;
  for (double scale : {1e300, 1e200, 1e101}) {
    try {
      segment(p * scale, single_threaded());
      FAIL() << "no error at scale " << scale;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("rescale the cloud"), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find("inf"), std::string::npos) << "the span is finite: " << e.what();
    }
  }
  // Far apart, finite points whose differences overflow.
  Points far = p;
  far.row(0) << 1.7e308, 0, 0;
  far.row(1) << -1.7e308, 0, 0;
  EXPECT_THROW(segment(far, single_threaded()), std::invalid_argument);
  // Nor those too small for their squares (and cubes) to stay normal numbers.
  try {
    segment(p * 1e-101, single_threaded());
    FAIL() << "no error at scale 1e-101";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("less than the 1e-100 allowed")) << e.what();
  }
  // Between the limits the result does not depend on the scale: not even a cloud 1e-13 across
  // is "all identical" (that is judged against the coordinates' magnitude, not absolutely).
  const Result one = segment(p, single_threaded());
  for (double scale : {1e90, 1e-13, 1e-90}) {
    const Result scaled = segment(p * scale, single_threaded());
    EXPECT_EQ(scaled.labels, one.labels) << "scale " << scale;
    EXPECT_NEAR(scaled.analysis.radius, scale * one.analysis.radius, 1e-9 * scaled.analysis.radius);
  }
  // The same 1e-13 differences 1e6 from the origin are rounding: one point.
  Points offset = p * 1e-13;
  offset.rowwise() += Eigen::RowVector3d(1e6, 0, 0);
  EXPECT_THROW(segment(offset, single_threaded()), std::invalid_argument);
}

TEST(Segment, InvalidParametersThrow) {
  const Points p = primitives_scene(1000, 0, 1).points;
  for (double sigma : {0.0, -0.1, 1.0000001, 2.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
    Params params;
    params.sigma = sigma;
    EXPECT_THROW(segment(p, params), std::invalid_argument) << "sigma " << sigma;
    EXPECT_THROW(validate(params), std::invalid_argument) << "sigma " << sigma;
  }
  Params one;
  one.sigma = 1.0;  // the closed end is allowed
  EXPECT_NO_THROW(validate(one));
  Params threads;
  threads.threads = -1;
  EXPECT_THROW(validate(threads), std::invalid_argument);
  Params scale;
  scale.robust_normals.residual_scale = 0;
  EXPECT_THROW(validate(scale), std::invalid_argument);
  Params minimum;
  minimum.min_segment_neighbourhoods = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(minimum), std::invalid_argument);
  // grow() validates too.
  const Analysis analysis = analyse(p, single_threaded());
  Params bad = single_threaded();
  bad.sigma = 0;
  EXPECT_THROW(grow(analysis, bad), std::invalid_argument);
  EXPECT_THROW(grow(Analysis{}, single_threaded()), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Cancellation and progress

TEST(Segment, CancellingAtOnceThrowsCancelled) {
  const Points p = primitives_scene(4000, 0, 2).points;
  int calls = 0;
  EXPECT_THROW(segment(p, single_threaded(),
                       [&](const std::string&, double) {
                         ++calls;
                         return false;
                       }),
               Cancelled);
  EXPECT_EQ(calls, 1);
}

// Cancelling inside each stage: at its first report after the opening 0 (from inside a
// parallel loop where the stage has one, else its closing 1), with two threads. segment()
// must throw Cancelled and not call the callback again.
class SegmentCancelIn : public ::testing::TestWithParam<std::string> {};

TEST_P(SegmentCancelIn, ThrowsCancelledAndStopsReporting) {
  static const Points p = primitives_scene(4000, 0, 2).points;
  const std::string stage = GetParam();
  Params params = single_threaded();
  params.threads = 2;
  int calls_after = 0;
  bool cancelled = false, reached = false;
  bool threw = false;
  try {
    segment(p, params, [&](const std::string& s, double fraction) {
      if (cancelled) ++calls_after;
      if (s == stage && fraction > 0) cancelled = reached = true;
      return !cancelled;
    });
  } catch (const Cancelled&) {
    threw = true;
  }
  ASSERT_TRUE(reached) << "stage " << stage << " never reported past 0";
  EXPECT_TRUE(threw) << "cancelled in " << stage << " but segment() returned normally";
  EXPECT_EQ(calls_after, 0) << "cancelled in " << stage << " but the callback was called " << calls_after
                            << " more times";
}

INSTANTIATE_TEST_SUITE_P(Stages, SegmentCancelIn,
                         ::testing::Values("spatial order", "neighbourhood radius", "neighbours", "density",
                                           "diversity", "moments", "relocation", "curvature", "growing"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), ' ', '_');
                           return name;
                         });

TEST(Segment, ProgressSeesEveryStageWithFractionsInZeroOne) {
  const Points p = primitives_scene(12000, 0, 3).points;
  std::vector<std::pair<std::string, double>> calls;
  std::set<std::thread::id> threads;
  Params params = single_threaded();
  params.threads = 2;
  const Result r = segment(p, params, [&](const std::string& stage, double fraction) {
    calls.emplace_back(stage, fraction);
    threads.insert(std::this_thread::get_id());
    return true;
  });
  expect_consistent(r);
  // Stages in order, each opened at 0 and closed at 1, fractions in [0, 1] and not
  // decreasing within a stage.
  const std::vector<std::string> expected = {"spatial order", "neighbourhood radius", "neighbours", "density",
                                             "diversity",     "moments",              "relocation", "curvature",
                                             "growing"};
  std::vector<std::string> seen;
  for (std::size_t k = 0; k < calls.size(); ++k) {
    const auto& [stage, fraction] = calls[k];
    ASSERT_GE(fraction, 0.0) << stage;
    ASSERT_LE(fraction, 1.0) << stage;
    if (seen.empty() || seen.back() != stage) {
      seen.push_back(stage);
      EXPECT_EQ(fraction, 0.0) << stage << " opens at 0";
      if (k > 0) {
        EXPECT_EQ(calls[k - 1].second, 1.0) << calls[k - 1].first << " closes at 1";
      }
    } else {
      EXPECT_GE(fraction, calls[k - 1].second) << stage;
    }
  }
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(calls.back().second, 1.0);
  // Reported from the calling thread only (callbacks need not be thread-safe).
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
  // Timings: one per stage, in order.
  ASSERT_EQ(r.timings.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(r.timings[k].stage, expected[k]);
    EXPECT_GE(r.timings[k].seconds, 0.0);
  }
}

// ---------------------------------------------------------------------------------------
// What -1 means

TEST(Segment, MinusOneOnlyForNonFiniteOrIsolatedSmallClusters) {
  // A noisy scene plus far, isolated outliers, three tight far clusters of 4 points (each
  // a small segment with no neighbour outside itself), a loose sprinkle of points just
  // off the ground (small segments that touch the ground: merged, never -1) and NaN rows.
  const LabelledPoints scene = primitives_scene(15000, 0.002, 5);
  const Eigen::Index n = scene.points.rows();
  const Points sprinkle = uniform_box(40, Eigen::Vector3d(-0.9, -0.2, 0.02), Eigen::Vector3d(-0.5, 0.2, 0.06), 17);
  Points p(n + 5 + 12 + sprinkle.rows() + 2, 3);
  p.topRows(n) = scene.points;
  p.row(n + 0) << 1.8, 1.8, 1.8;
  p.row(n + 1) << -1.8, 1.8, 1.5;
  p.row(n + 2) << 1.8, -1.8, 1.2;
  p.row(n + 3) << 0.0, 0.0, 2.5;
  p.row(n + 4) << 1.8, 0.0, -0.9;
  const Eigen::Vector3d cluster_centres[3] = {{-1.8, -1.8, 0.5}, {0, 1.8, 1.8}, {1.8, 1.0, 0.3}};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 4; ++k)
      p.row(n + 5 + 4 * c + k) = (cluster_centres[c] + 0.01 * Eigen::Vector3d(k % 2, k / 2, 0)).transpose();
  p.middleRows(n + 17, sprinkle.rows()) = sprinkle;
  const Eigen::Index finite_rows = n + 17 + sprinkle.rows();
  p.row(finite_rows) << std::numeric_limits<double>::quiet_NaN(), 0, 0;
  p.row(finite_rows + 1) << 0, std::numeric_limits<double>::infinity(), 0;
  for (SmallSegmentPolicy policy : {SmallSegmentPolicy::Merge, SmallSegmentPolicy::Unassign, SmallSegmentPolicy::Keep}) {
    Params params = single_threaded();
    params.small_segments = policy;
    const Result r = segment(p, params);
    expect_consistent(r);
    EXPECT_EQ(r.labels[finite_rows], -1);
    EXPECT_EQ(r.labels[finite_rows + 1], -1);
    if (policy == SmallSegmentPolicy::Keep) {
      for (Eigen::Index i = 0; i < p.rows(); ++i)
        if (p.row(i).allFinite()) {
          EXPECT_GE(r.labels[i], 0) << "row " << i;
        }
      continue;
    }
    // Far outliers and far tight clusters are isolated small segments: unassigned.
    for (int k = 0; k < 17; ++k) EXPECT_EQ(r.labels[n + k], -1) << "outlier " << k;
    if (policy != SmallSegmentPolicy::Merge) continue;
    // Merge: a finite point is -1 only if its whole cluster is: no point of the cluster of
    // -1 points (connected through FDN) has a labelled neighbour, and the cluster is
    // smaller than the small-segment size.
    const std::size_t min_size = static_cast<std::size_t>(std::lround(r.analysis.mean_neighbours));
    const Points finite = p.topRows(finite_rows);  // the non-finite rows are last
    const NeighbourIndex finite_index(finite);
    std::vector<std::uint32_t> around;
    std::vector<int> cluster(finite.rows(), -1);
    int clusters = 0;
    for (Eigen::Index i = 0; i < finite.rows(); ++i) {
      if (r.labels[i] != -1 || cluster[i] >= 0) continue;
      std::vector<Eigen::Index> stack = {i}, members;
      cluster[i] = clusters;
      while (!stack.empty()) {
        const Eigen::Index a = stack.back();
        stack.pop_back();
        members.push_back(a);
        finite_index.within(finite.row(a).data(), r.analysis.radius, around);
        for (std::uint32_t b : around) {
          ASSERT_EQ(r.labels[b], -1) << "unassigned point " << a << " has neighbour " << b << " in segment "
                                     << r.labels[b];
          if (cluster[b] < 0) cluster[b] = clusters, stack.push_back(b);
        }
      }
      EXPECT_LT(members.size(), min_size) << "cluster of " << members.size() << " unassigned points";
      ++clusters;
    }
    EXPECT_GE(clusters, 8);  // at least the outliers and the far clusters
    for (Eigen::Index k = 0; k < sprinkle.rows(); ++k) EXPECT_GE(r.labels[n + 17 + k], 0) << "sprinkle " << k;
  }
}

TEST(Segment, RefusesNeighbourListsBeyondTheMemoryLimit) {
  const LabelledPoints scene = primitives_scene(5000, 0, 2);
  Params params = single_threaded();
  params.max_neighbour_bytes = 100000;  // 5000 points x ~100 neighbours x 4 bytes is more
  try {
    segment(scene.points, params);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("neighbour lists would need"), std::string::npos) << e.what();
  }
  params.max_neighbour_bytes = 100 * 1000 * 1000;
  EXPECT_NO_THROW(segment(scene.points, params));
}

TEST(Segment, RefusesBeforeTheRadiusStageWhenAlpha0AlreadyHoldsTooMany) {
  // A dense clump with a few far outliers: Eq. 1's alpha0 (the diagonal over cbrt(N)) covers
  // the whole clump, so every neighbourhood holds the whole cloud. The radius stage costs
  // N x |FDN| as well, so the memory check runs before it (at alpha0, a lower bound of alpha).
  Points p = uniform_box(20000, Eigen::Vector3d(-1e-3, -1e-3, -1e-3), Eigen::Vector3d(1e-3, 1e-3, 1e-3), 4);
  for (Eigen::Index k = 0; k < 10; ++k) p.row(k) << 1000.0 * (k % 2 ? 1 : -1), 100.0 * k, -50.0 * k;
  Params params = single_threaded();
  params.max_neighbour_bytes = 1000u * 1000u * 1000u;  // the lists need about 1.8 GB
  std::vector<std::string> stages;
  try {
    segment(p, params, [&](const std::string& stage, double) {
      if (stages.empty() || stages.back() != stage) stages.push_back(stage);
      return true;
    });
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("initial radius alpha0"), std::string::npos) << e.what();
  }
  EXPECT_EQ(stages.back(), "neighbourhood radius");
}
