// The comparators: Rabbani et al.'s region growing (PCL's way) and Rodriguez & Laio's density
// peaks, on small scenes whose answer is known.
#include "adaseg/baselines/density_peaks.hpp"
#include "adaseg/baselines/region_growing_rabbani.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/synthetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

using namespace adaseg;

namespace {

// Two Gaussian blobs of 300 points each, standard deviation 1, centres 20 apart.
Points two_blobs(std::vector<int>& truth) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Points p(600, 3);
  truth.assign(600, 0);
  for (int i = 0; i < 600; ++i) {
    const double shift = i < 300 ? 0.0 : 20.0;
    p.row(i) << shift + g(rng), g(rng), g(rng);
    truth[static_cast<std::size_t>(i)] = i < 300 ? 0 : 1;
  }
  return p;
}

}  // namespace

TEST(DensityPeaks, TwoSeparatedBlobsGiveTwoClusters) {
  std::vector<int> truth;
  const Points p = two_blobs(truth);
  for (DensityKernel kernel : {DensityKernel::Gaussian, DensityKernel::Cutoff}) {
    DensityPeaksParams params;
    params.cutoff = 1.0;
    params.centres = 2;
    params.kernel = kernel;
    const DensityPeaksResult r = density_peaks(p, params);
    EXPECT_EQ(segment_count(r.labels), 2u);
    EXPECT_DOUBLE_EQ(adjusted_rand_index(truth, r.labels), 1.0);
    ASSERT_EQ(r.centres.size(), 2u);
    // One centre in each blob.
    EXPECT_NE(truth[r.centres[0]], truth[r.centres[1]]);
    // The nearest denser point is denser, and delta is its distance.
    for (std::size_t i = 0; i < p.rows(); ++i) {
      if (r.nearest_denser[i] < 0) continue;
      const auto j = static_cast<Eigen::Index>(r.nearest_denser[i]);
      EXPECT_GE(r.density[j], r.density[static_cast<Eigen::Index>(i)]);
      EXPECT_NEAR((p.row(j) - p.row(static_cast<Eigen::Index>(i))).norm(), r.delta[static_cast<Eigen::Index>(i)], 1e-12);
    }
  }
}

TEST(DensityPeaks, SameLabelsForAnyThreadCount) {
  std::vector<int> truth;
  const Points p = two_blobs(truth);
  DensityPeaksParams params;
  params.cutoff = 0.8;
  params.centres = 5;
  params.threads = 1;
  const DensityPeaksResult one = density_peaks(p, params);
  params.threads = 2;
  const DensityPeaksResult two = density_peaks(p, params);
  EXPECT_EQ(one.labels, two.labels);
  EXPECT_EQ(one.centres, two.centres);
}

TEST(DensityPeaks, Refusals) {
  std::vector<int> truth;
  const Points p = two_blobs(truth);
  DensityPeaksParams params;
  EXPECT_THROW(density_peaks(p, params), std::invalid_argument);  // cutoff 0
  params.cutoff = 1;
  params.centres = 0;
  EXPECT_THROW(density_peaks(p, params), std::invalid_argument);
}

TEST(RegionGrowingRabbani, TwoPlanesAtACreaseGiveTwoRegions) {
  const LabelledPoints scene = crease(4000, 60.0, 0.0, 3);
  const RabbaniResult r = region_growing_rabbani(scene.points);
  EXPECT_EQ(r.segment_count, 2u);
  EXPECT_GT(adjusted_rand_index(scene.labels, r.labels), 0.9);
  EXPECT_GT(match_parts(scene.labels, r.labels).accuracy, 0.95);
  // Curvature is l0 / (l0 + l1 + l2), in [0, 1/3]; flat away from the crease.
  EXPECT_GE(r.curvature.minCoeff(), 0.0);
  EXPECT_LE(r.curvature.maxCoeff(), 1.0 / 3 + 1e-12);
}

TEST(RegionGrowingRabbani, SmallRegionsAreUnassignedAndThreadsDoNotMatter) {
  const LabelledPoints scene = crease(3000, 45.0, 0.002, 4);
  RabbaniParams params;
  params.threads = 1;
  const RabbaniResult one = region_growing_rabbani(scene.points, params);
  params.threads = 2;
  const RabbaniResult two = region_growing_rabbani(scene.points, params);
  EXPECT_EQ(one.labels, two.labels);
  // Every region kept holds at least min_cluster_size points.
  std::vector<std::size_t> size(one.segment_count, 0);
  for (int l : one.labels)
    if (l >= 0) ++size[static_cast<std::size_t>(l)];
  for (std::size_t s : size) EXPECT_GE(s, params.min_cluster_size);
  params.min_cluster_size = 1;
  const RabbaniResult all = region_growing_rabbani(scene.points, params);
  for (int l : all.labels) EXPECT_GE(l, 0);
}

TEST(RegionGrowingRabbani, Refusals) {
  Points p(2, 3);
  p.setZero();
  EXPECT_THROW(region_growing_rabbani(p), std::invalid_argument);
  const LabelledPoints scene = crease(500, 45.0, 0.0, 1);
  RabbaniParams params;
  params.angle_degrees = 0;
  EXPECT_THROW(region_growing_rabbani(scene.points, params), std::invalid_argument);
}

TEST(NeighbourIndex, NearestKIsSortedAndIncludesTheQueryPoint) {
  std::vector<int> truth;
  const Points p = two_blobs(truth);
  const NeighbourIndex index(p);
  std::vector<std::uint32_t> out;
  index.nearest_k(p.row(7).data(), 10, out);
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[0], 7u);
  // Against a scan of every point.
  std::vector<double> d(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) d[static_cast<std::size_t>(i)] = (p.row(i) - p.row(7)).squaredNorm();
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(d[out[k]], sorted[k]);
  index.nearest_k(p.row(0).data(), 10000, out);
  EXPECT_EQ(out.size(), 600u);
}
