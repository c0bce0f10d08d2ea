// Step 1 (Eqs. 1-3): bounding-box diagonal, initial radius, geometric median and the
// adaptive neighbourhood radius.
#include "adaseg/scale.hpp"

#include "adaseg/neighbours.hpp"
#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace adaseg;
using namespace adaseg_test;

namespace {

double sum_of_distances(const Points& points, const Eigen::Vector3d& m) {
  double s = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) s += (points.row(i).transpose() - m).norm();
  return s;
}

// Reference minimiser of sum_i ||m - p_i||: compass search over the 26 directions of the
// unit cube's neighbours, halving the step whenever no direction improves. The objective
// is convex and, for points in general position, smooth near its minimum, so this converges
// to the same point as any correct method, just slowly.
Eigen::Vector3d brute_force_median(const Points& points) {
  Eigen::Vector3d m = points.colwise().mean().transpose();
  double best = sum_of_distances(points, m);
  double step = (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm() / 4;
  const double stop = step * 1e-13;
  while (step > stop) {
    bool improved = false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Eigen::Vector3d candidate = m + step * Eigen::Vector3d(dx, dy, dz).normalized();
          const double value = sum_of_distances(points, candidate);
          if (value < best) {
            best = value;
            m = candidate;
            improved = true;
          }
        }
    if (!improved) step /= 2;
  }
  return m;
}

// Norm of the resultant of the unit vectors from data point k to all others: k is the
// geometric median exactly when it is <= 1 (the subgradient condition).
double resultant_at_data_point(const Points& points, Eigen::Index k) {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (i != k) r += (points.row(i) - points.row(k)).transpose().normalized();
  return r.norm();
}

// The axis-aligned box diagonal, for contrast with the PCA-aligned one.
double axis_aligned_diagonal(const Points& points) {
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// bounding_box_diagonal and initial_radius (Eq. 1)

TEST(BoundingBoxDiagonal, RegularBoxOfPointsGivesTheBoxDiagonal) {
  // A 9 x 7 x 5 lattice of spacing 0.5: sides 4, 3, 2 (distinct, so the principal axes are
  // the box axes by symmetry), diagonal sqrt(16 + 9 + 4) = sqrt(29).
  const Points box = grid(9, 7, 5, 0.5);
  EXPECT_NEAR(bounding_box_diagonal(box), std::sqrt(29.0), 1e-12);
}

TEST(BoundingBoxDiagonal, UnchangedByRotationUnlikeTheAxisAlignedBox) {
  const Points box = grid(9, 7, 5, 0.5);
  const Points moved = transformed(box, generic_rotation(), Eigen::Vector3d(10, -20, 30));
  EXPECT_NEAR(bounding_box_diagonal(moved), std::sqrt(29.0), 1e-9);
  // The axis-aligned box of the rotated lattice is clearly larger: the PCA box is not it.
  EXPECT_GT(axis_aligned_diagonal(moved), 1.1 * std::sqrt(29.0));
}

TEST(BoundingBoxDiagonal, RandomPointsInARotatedSlab) {
  // Uniform points in a 4 x 2 x 0.2 slab, then rotated: the PCA box hugs the slab, so its
  // diagonal is at most the slab's and nearly equal to it.
  const Points slab = uniform_box(4000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 2, 0.2), 7);
  const double slab_diagonal = std::sqrt(16 + 4 + 0.04);
  const double straight = bounding_box_diagonal(slab);
  const double rotated = bounding_box_diagonal(transformed(slab, generic_rotation(), Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(straight, rotated, 1e-9 * straight);
  // Random points: the principal axes are the slab's only up to sampling error, so the box
  // is the slab's to within a percent.
  EXPECT_NEAR(straight, slab_diagonal, 0.01 * slab_diagonal);
}

TEST(BoundingBoxDiagonal, EmptyCloudIsZero) {
  EXPECT_EQ(bounding_box_diagonal(Points(0, 3)), 0.0);
}

TEST(InitialRadius, RegularGridByHand) {
  // 20 x 10 x 5 lattice, spacing 1: extents 19, 9, 4, N = 1000, cbrt(N) = 10, so
  // alpha0 = sqrt(19^2 + 9^2 + 4^2) / 10 = sqrt(458) / 10 = 2.1400934559...
  const Points g = grid(20, 10, 5, 1.0);
  EXPECT_NEAR(initial_radius(g), 2.1400934559032696, 1e-12);
}

TEST(InitialRadius, PlanarGridByHand) {
  // 41 x 31 x 1 lattice, spacing 0.1: extents 4 and 3, diagonal 5, N = 1271:
  // alpha0 = 5 / cbrt(1271).
  const Points g = grid(41, 31, 1, 0.1);
  EXPECT_NEAR(initial_radius(g), 5.0 / std::cbrt(1271.0), 1e-12);
}

// ---------------------------------------------------------------------------------------
// geometric_median (Weiszfeld)

TEST(GeometricMedian, SymmetricCrossIsItsCentre) {
  // Six arms of a cross around c with different (but pairwise equal) lengths.
  const Eigen::Vector3d c(3, -2, 5);
  Points p(6, 3);
  p << c.x() + 1, c.y(), c.z(), c.x() - 1, c.y(), c.z(), c.x(), c.y() + 2, c.z(), c.x(),
      c.y() - 2, c.z(), c.x(), c.y(), c.z() + 0.5, c.x(), c.y(), c.z() - 0.5;
  EXPECT_LT((geometric_median(p) - c).norm(), 1e-9);
}

TEST(GeometricMedian, SquareCornersAndCentreIsTheCentre) {
  Points p(5, 3);
  p << 0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1, 1, 1, 1;
  EXPECT_LT((geometric_median(p) - Eigen::Vector3d(1, 1, 1)).norm(), 1e-9);
}

TEST(GeometricMedian, SquareCornersWithoutCentreIsTheCentre) {
  // No data point at the answer; the start (the mean) is already the answer.
  Points p(4, 3);
  p << 0, 0, 1, 2, 0, 1, 2, 2, 1, 0, 2, 1;
  EXPECT_LT((geometric_median(p) - Eigen::Vector3d(1, 1, 1)).norm(), 1e-9);
}

TEST(GeometricMedian, UnevenCollinearishSetHasItsMiddlePointAsMedian) {
  // Five points nearly on a line through c in direction d, at t = -3, -1, 0, 2, 7, the outer
  // ones pushed slightly off the line. The mean (t = 1 on average) is not the median; the
  // middle point c is (its resultant of unit vectors has norm < 1, checked below).
  const Eigen::Vector3d c(1, 2, 3), d = Eigen::Vector3d(1, 2, 2) / 3.0;
  const Eigen::Vector3d e = Eigen::Vector3d(2, -1, 0).normalized();  // perpendicular to d
  const double t[5] = {-3, -1, 0, 2, 7};
  const double off[5] = {0.05, -0.03, 0, 0.02, -0.1};
  Points p(5, 3);
  for (int i = 0; i < 5; ++i) p.row(i) = (c + t[i] * d + off[i] * e).transpose();
  ASSERT_LT(resultant_at_data_point(p, 2), 1.0);
  const Eigen::Vector3d m = geometric_median(p);
  EXPECT_LT((m - c).norm(), 1e-8) << "median " << m.transpose();
}

TEST(GeometricMedian, DataPointMedianWithSmallResultant) {
  // An irregular quadrilateral around a data point c whose unit vectors nearly cancel: c is
  // the median (resultant norm < 1), Weiszfeld converges to it fast, from the mean.
  Points p(5, 3);
  p << 1, 0, 0,  //
      0, 1.3, 0,   //
      -0.8, 0, 0,  //
      0, -1, 0.1,  //
      0.05, 0.02, 0;
  ASSERT_LT(resultant_at_data_point(p, 4), 1.0);
  const Eigen::Vector3d m = geometric_median(p);
  EXPECT_LT((m - p.row(4).transpose()).norm(), 1e-8) << "median " << m.transpose();
}

// Fermat-Torricelli: when a triangle's angle at a vertex is >= 120 degrees, that vertex is
// the geometric median (the two unit vectors from it sum to a norm 2 cos(angle / 2) <= 1).
// Legs 1 and `far` from the vertex at the origin. Near the vertex Weiszfeld's error shrinks
// by about that norm per iteration, so angles close to 120 degrees converge too slowly for
// 200 iterations (a property of the plain iteration, not tested); 130 degrees and up do.
static void expect_vertex_median(double angle, double far) {
  const double a = angle * M_PI / 180;
  Points p(3, 3);
  p << -1, 0, 0,  //
      0, 0, 0,    //
      -far * std::cos(a), far * std::sin(a), 0;
  ASSERT_LE(resultant_at_data_point(p, 1), 1.0);
  const Eigen::Vector3d m = geometric_median(p);
  EXPECT_LT(m.norm(), 1e-8) << "angle " << angle << " far " << far << ": median "
                            << m.transpose() << ", objective excess "
                            << sum_of_distances(p, m) - sum_of_distances(p, Eigen::Vector3d::Zero());
}

TEST(GeometricMedian, ObtuseTriangleHasItsObtuseVertexAsMedian) {
  for (double angle : {130.0, 150.0, 170.0, 179.0})
    for (double far : {1.0, 2.0, 5.0}) expect_vertex_median(angle, far);
}

// Known failure (core bug, see the report): when the median is a data point whose unit
// vectors nearly cancel (angle close to 180 degrees), the iterate lands within `tiny` of it,
// the guard drops that point from the weights and the next iterate jumps to the weighted
// mean of the others, |R| / sum(1/d) away, instead of stopping there (the Vardi-Zhang test
// ||R|| <= 1). The iteration then cycles and returns a point up to ~1e-3 away.
TEST(GeometricMedian, NearlyStraightAngleVertexIsTheMedian) {
  for (double angle : {179.9, 179.95, 179.99})
    for (double far : {1.0, 2.0, 5.0}) expect_vertex_median(angle, far);
  // Same flaw in 3D: collinear-ish points t = -1, 0, 5 with the far one 0.005 off the line.
  Points p(3, 3);
  p << -1, 0, 0, 0, 0, 0, 5, 0.005, 0;
  ASSERT_LT(resultant_at_data_point(p, 1), 0.01);
  EXPECT_LT(geometric_median(p).norm(), 1e-8) << geometric_median(p).transpose();
}

TEST(GeometricMedian, MatchesBruteForceMinimisationOnRandomPoints) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    // Skewed cloud: a dense cluster plus a sparse far-away group pulls the mean away.
    Points p(300, 3);
    p.topRows(200) = uniform_box(200, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 1), seed);
    p.bottomRows(100) = uniform_box(100, Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(9, 6, 8), seed + 100);
    const Eigen::Vector3d m = geometric_median(p);
    const Eigen::Vector3d reference = brute_force_median(p);
    const double fm = sum_of_distances(p, m), fr = sum_of_distances(p, reference);
    EXPECT_LE(std::fabs(fm - fr), 1e-6 * fr) << "seed " << seed;
    // And it really is better than the mean, which the skew makes a poor answer.
    EXPECT_LT(fm, sum_of_distances(p, p.colwise().mean().transpose()) * (1 - 1e-3));
  }
}

// ---------------------------------------------------------------------------------------
// neighbourhood_radius (Eqs. 2-3)

TEST(NeighbourhoodRadius, RegularPlanarGrid) {
  // 61 x 41 lattice of spacing 1: every normal is the plane's, so phi = 1 and each step
  // adds (1/K) x (a theta-weighted mean distance < alpha): alpha moves a few percent at most.
  const Points g = grid(61, 41, 1, 1.0);
  const NeighbourIndex index(g);
  const NeighbourhoodRadius r = neighbourhood_radius(index, {}, serial());
  EXPECT_NEAR(r.initial, initial_radius(g), 1e-12);  // enough neighbours: no doubling
  EXPECT_GT(r.radius, r.initial);
  EXPECT_LT(r.radius, 1.03 * r.initial);
  EXPECT_GE(r.iterations, 1);
  // The geometric median of the symmetric lattice is its centre point (30, 20).
  EXPECT_DOUBLE_EQ(g(r.median_point, 0), 30.0);
  EXPECT_DOUBLE_EQ(g(r.median_point, 1), 20.0);
  // K is |FDN(mp)| at the final alpha, by brute force.
  EXPECT_EQ(r.median_neighbours, brute_within(g, g.row(r.median_point).data(), r.radius).size());
}

TEST(NeighbourhoodRadius, FirstStepByHand) {
  // A lattice where alpha0's FDN(mp) is a known lattice disc, so dL can be computed from
  // its definition: dL = (1/K) sum w r / sum w, w = exp(-r^2 / (alpha/2)^2) (phi = 1).
  const Points g = grid(61, 41, 1, 1.0);
  const NeighbourIndex index(g);
  NeighbourhoodRadiusParams one_step;
  one_step.max_iterations = 1;
  const NeighbourhoodRadius r = neighbourhood_radius(index, one_step, serial());
  const double a0 = r.initial;
  double wr = 0, w = 0;
  std::size_t k = 0;
  const int reach = static_cast<int>(std::ceil(a0));
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j) {
      const double d = std::sqrt(double(i * i + j * j));
      if (d >= a0) continue;
      ++k;
      const double weight = std::exp(-d * d / (a0 * a0 / 4));
      wr += weight * d;
      w += weight;
    }
  EXPECT_NEAR(r.radius, a0 + wr / w / static_cast<double>(k), 1e-12);
  EXPECT_EQ(r.iterations, 1);
}

TEST(NeighbourhoodRadius, ScalesWithTheCloud) {
  // A noisy, curved sheet (not a lattice), and the same sheet times 1000.
  Points p = uniform_box(3000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 2, 0.01), 11);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 2) += 0.2 * std::sin(p(i, 0)) * std::cos(p(i, 1));
  const Points big = p * 1000.0;
  const NeighbourIndex small_index(p), big_index(big);
  const NeighbourhoodRadius a = neighbourhood_radius(small_index, {}, serial());
  const NeighbourhoodRadius b = neighbourhood_radius(big_index, {}, serial());
  EXPECT_NEAR(b.radius, 1000.0 * a.radius, 1e-9 * b.radius);
  EXPECT_NEAR(b.initial, 1000.0 * a.initial, 1e-9 * b.initial);
  EXPECT_EQ(a.median_point, b.median_point);
  EXPECT_EQ(a.median_neighbours, b.median_neighbours);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(NeighbourhoodRadius, GridScaledBy1000) {
  const Points g = grid(61, 41, 1, 1.0);
  const Points big = g * 1000.0;
  const NeighbourIndex a_index(g), b_index(big);
  const NeighbourhoodRadius a = neighbourhood_radius(a_index, {}, serial()), b = neighbourhood_radius(b_index, {}, serial());
  EXPECT_NEAR(b.radius, 1000.0 * a.radius, 1e-9 * b.radius);
  EXPECT_EQ(a.median_neighbours, b.median_neighbours);
}

TEST(NeighbourhoodRadius, SparseMedianNeighbourhoodDoublesAlpha0) {
  // Four dense clusters around a lone centre point, symmetric under p -> -p so that the
  // geometric median is the centre: FDN(mp) at alpha0 holds only mp, so alpha0 must be
  // doubled until min_neighbours is met.
  const Points c = uniform_box(200, Eigen::Vector3d(9.5, -0.5, -0.5), Eigen::Vector3d(10.5, 0.5, 0.5), 3);
  Eigen::Matrix3d quarter;
  quarter << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Points p(801, 3);
  p.topRows(200) = c;
  p.middleRows(200, 200) = -c;
  p.middleRows(400, 200) = c * quarter.transpose();
  p.middleRows(600, 200) = -(c * quarter.transpose());
  p.row(800) << 0, 0, 0;
  const NeighbourIndex index(p);
  NeighbourhoodRadiusParams params;
  const NeighbourhoodRadius r = neighbourhood_radius(index, params, serial());
  ASSERT_EQ(r.median_point, 800);
  EXPECT_GT(r.initial, initial_radius(p));
  EXPECT_GE(index.count_within(p.row(r.median_point).data(), r.initial), params.min_neighbours);
  // Doubling: the reported alpha0 is a power of two times Eq. 1's, and half of it was too
  // small.
  const double ratio = r.initial / initial_radius(p);
  EXPECT_NEAR(std::log2(ratio), std::round(std::log2(ratio)), 1e-9);
  EXPECT_LT(index.count_within(p.row(r.median_point).data(), r.initial / 2), params.min_neighbours);
}

TEST(NeighbourhoodRadius, OverflowingSquaredDistancesThrowInsteadOfDoublingForEver) {
  // At 1e300 every squared distance is infinite: no radius finds a neighbour, and alpha0
  // used to be doubled for ever (to infinity, and on).
  const Points p = uniform_box(500, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.1), 5) * 1e300;
  const NeighbourIndex index(p);
  EXPECT_THROW(neighbourhood_radius(index, {}, serial()), std::invalid_argument);
}

TEST(NeighbourhoodRadius, ReportsAndStopsWhenCancelledMidStage) {
  // A clump inside alpha0 and a few far points: FDN(mp) holds the clump, so the stage
  // computes a normal for each of its points (N^2 work in all); it must poll between them.
  Points p = uniform_box(3000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.1), 8) * 1e-3;
  p.conservativeResize(3010, 3);
  for (int i = 0; i < 10; ++i) p.row(3000 + i) << 1000.0 * (i + 1), 0, 0;
  const NeighbourIndex index(p);
  int calls = 0;
  Execution execution(1, [&](const std::string&, double fraction) {
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    return ++calls < 3;
  });
  execution.begin_stage("neighbourhood radius");
  EXPECT_THROW(neighbourhood_radius(index, {}, execution), Cancelled);
  EXPECT_EQ(calls, 3) << "no report after the one that cancelled";
}
