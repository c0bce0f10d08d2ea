// Moment-based curvature (Eq. 12) and point connectivity (Sect. 4.2).
#include "adaseg/curvature.hpp"
#include "adaseg/connectivity.hpp"

#include "adaseg/moments.hpp"
#include "adaseg/neighbours.hpp"
#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace adaseg;
using namespace adaseg_test;

namespace {

// n quasi-uniform points on a sphere (Fibonacci lattice): locally regular, so the centroid
// of a neighbourhood carries little in-plane sampling noise.
Points fibonacci_sphere(int n, double radius, const Eigen::Vector3d& centre) {
  Points p(n, 3);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = i * golden;
    p.row(i) = (centre + radius * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z)).transpose();
  }
  return p;
}

struct Curvatures {
  Neighbourhoods fdn;
  LocalMoments moments;
  Eigen::VectorXd one, printed;
};

Curvatures curvatures(const Points& p, double alpha) {
  Curvatures c;
  const NeighbourIndex index(p);
  Execution execution(1);
  c.fdn = radius_neighbourhoods(index, alpha, execution);
  c.moments = local_moments(p, c.fdn, execution);
  c.one = moment_curvature(p, c.fdn, c.moments, alpha, CurvatureGain::One);
  c.printed = moment_curvature(p, c.fdn, c.moments, alpha, CurvatureGain::Printed);
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double median_of(const Eigen::VectorXd& v) { return median(std::vector<double>(v.data(), v.data() + v.size())); }

// Eq. 12 with G = 1 on a sphere of radius R, FDN of radius alpha, for uniform sampling.
// FDN(p) is a spherical cap of height h = alpha^2 / (2R) (chord alpha); area is uniform in
// the height z in [0, h], so: ||M0 - p|| = E z = h/2; lambda_min = Var z = h^2/12; in the
// tangent plane rho^2 = 2Rz - z^2, so lambda_max = E[rho^2]/2 = (Rh - h^2/3)/2. Hence
//   varsigma = (h/2)(h^2/12) / (alpha (Rh - h^2/3)/2) = h^2 / (12 alpha (R - h/3)),
// which is (alpha/R)^3 / 48 to leading order: scale-free and cubic in alpha/R.
double sphere_curvature(double radius, double alpha) {
  const double h = alpha * alpha / (2 * radius);
  return h * h / (12 * alpha * (radius - h / 3));
}


}  // namespace

// ---------------------------------------------------------------------------------------
// moment_curvature

TEST(MomentCurvature, ZeroOnAPlane) {
  const Eigen::Matrix3d r = generic_rotation();
  Points flat = uniform_box(3000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 0), 1);
  const Points p = transformed(flat, r, Eigen::Vector3d(100, -50, 25));
  const Curvatures c = curvatures(p, 0.15);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    ASSERT_GE(c.one[i], 0.0);
    ASSERT_LT(c.one[i], 1e-9) << "point " << i;
  }
  // Not because the centroid shift is zero: off-centre (border) points have a large one.
  double largest_shift = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    largest_shift = std::max(largest_shift, (c.moments.centroid.row(i) - p.row(i)).norm());
  EXPECT_GT(largest_shift, 0.03);
}

TEST(MomentCurvature, SphereMatchesTheCapFormula) {
  const double alpha = 0.3;
  for (double radius : {1.0, 2.0}) {
    // Same density per area: |FDN| ~ 90 on both (measured within ~6% of the formula).
    const Points p = fibonacci_sphere(static_cast<int>(4000 * radius * radius), radius, Eigen::Vector3d(1, 2, 3));
    const Curvatures c = curvatures(p, alpha);
    EXPECT_GT(c.one.minCoeff(), 0.0);
    EXPECT_NEAR(median_of(c.one), sphere_curvature(radius, alpha), 0.10 * sphere_curvature(radius, alpha))
        << "radius " << radius;
  }
}

TEST(MomentCurvature, GrowsWithAlphaOverRadius) {
  // Fixed alpha, spheres of decreasing radius (same density per area): curvature must grow
  // strictly, and the ratio between R = 2 and R = 1 must be near the formula's 8.09
  // (nearly (2/1)^3): clearly more than the 2 or 4 a linear or quadratic law would give.
  const double alpha = 0.3;
  const std::vector<double> radii = {3.0, 2.0, 1.5, 1.0, 0.75};
  std::vector<double> medians;
  for (double radius : radii) {
    const Points p = fibonacci_sphere(static_cast<int>(2500 * radius * radius), radius, Eigen::Vector3d::Zero());
    medians.push_back(median_of(curvatures(p, alpha).one));
  }
  for (std::size_t k = 1; k < medians.size(); ++k)
    EXPECT_GT(medians[k], medians[k - 1]) << "radius " << radii[k];
  const double predicted = sphere_curvature(1.0, alpha) / sphere_curvature(2.0, alpha);
  EXPECT_NEAR(predicted, 8.09, 0.01);
  const double measured = medians[3] / medians[1];
  EXPECT_NEAR(measured, predicted, 0.15 * predicted);
  EXPECT_GT(measured, 6.0);
}

TEST(MomentCurvature, SameForTheSameAlphaOverRadius) {
  // Scale-free: a sphere of radius 1 with alpha 0.3 and one of radius 2 with alpha 0.6
  // (and the same number of points) have the same curvature.
  const Points a = fibonacci_sphere(3000, 1.0, Eigen::Vector3d::Zero());
  const Points b = fibonacci_sphere(3000, 2.0, Eigen::Vector3d(5, 5, 5));
  const Curvatures ca = curvatures(a, 0.3), cb = curvatures(b, 0.6);
  for (Eigen::Index i = 0; i < a.rows(); ++i) ASSERT_NEAR(ca.one[i], cb.one[i], 1e-9 * ca.one[i]);
}

TEST(MomentCurvature, InvariantToScalingWithGainOne) {
  // Noisy, irregular points; same neighbourhood lists, points and alpha times 1000.
  Points p = uniform_box(3000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 2, 0.02), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 2) += 0.3 * std::sin(2 * p(i, 0)) * p(i, 1);
  const double alpha = 0.12;
  const Curvatures c = curvatures(p, alpha);
  const Points big = p * 1000.0;
  Execution execution(1);
  const LocalMoments big_moments = local_moments(big, c.fdn, execution);
  const Eigen::VectorXd scaled = moment_curvature(big, c.fdn, big_moments, 1000 * alpha, CurvatureGain::One);
  ASSERT_GT(c.one.maxCoeff(), 1e-4);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    ASSERT_NEAR(scaled[i], c.one[i], 1e-9 * c.one[i] + 1e-15) << "point " << i;
  // The printed gain is not scale-free: 1 / (alpha + K^2) changes with alpha.
  const Eigen::VectorXd printed_big = moment_curvature(big, c.fdn, big_moments, 1000 * alpha, CurvatureGain::Printed);
  EXPECT_GT(std::fabs(printed_big.sum() - c.printed.sum()), 1e-3 * c.printed.sum());
}

TEST(MomentCurvature, PrintedGainIsOneTimesOneOverAlphaPlusKSquared) {
  const Points p = fibonacci_sphere(2000, 1.0, Eigen::Vector3d::Zero());
  for (double alpha : {0.2, 0.35}) {
    const Curvatures c = curvatures(p, alpha);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      const double k = static_cast<double>(c.fdn.size(static_cast<std::size_t>(i)));
      ASSERT_NEAR(c.printed[i], c.one[i] / (alpha + k * k), 1e-15 * c.one[i]) << "point " << i;
    }
  }
}

TEST(MomentCurvature, ByHandOnOneNeighbourhood) {
  // FDN(0) = {0, 1, 2, 3} with p0 = (0,0,0), p1 = (2,0,0), p2 = (0,1,0), p3 = (0,0,0.4):
  // M0 = (0.5, 0.25, 0.1). M1 (population covariance about M0) is formed here by hand and
  // its eigenvalues taken, to check Eq. 12's assembly ||M0 - p|| lambda_min / (alpha lambda_max).
  Points p(4, 3);
  p << 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0, 0.4;
  const Neighbourhoods n = hand_neighbourhoods({{0, 1, 2, 3}, {0, 1}, {0, 2}, {0, 3}});
  Execution execution(1);
  const LocalMoments m = local_moments(p, n, execution);
  const Eigen::Vector3d centroid(0.5, 0.25, 0.1);
  EXPECT_LT((m.centroid.row(0).transpose() - centroid).norm(), 1e-15);
  // Covariance by hand (population, about the centroid), and its eigenvalues.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d o = p.row(j).transpose() - centroid;
    cov += o * o.transpose() / 4;
  }
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  const double alpha = 2.5;
  const Eigen::VectorXd curvature = moment_curvature(p, n, m, alpha, CurvatureGain::One);
  EXPECT_NEAR(curvature[0], centroid.norm() * ev[0] / (alpha * ev[2]), 1e-14);
  // Point 1's FDN {0, 1} is a segment: lambda_min = 0, curvature 0.
  EXPECT_NEAR(curvature[1], 0.0, 1e-15);
}

TEST(MomentCurvature, IsolatedPointHasZeroCurvature) {
  Points p(2, 3);
  p << 0, 0, 0, 5, 5, 5;
  const Neighbourhoods n = hand_neighbourhoods({{0}, {1}});
  Execution execution(1);
  const LocalMoments m = local_moments(p, n, execution);
  const Eigen::VectorXd c = moment_curvature(p, n, m, 1.0, CurvatureGain::One);
  EXPECT_EQ(c[0], 0.0);
  EXPECT_EQ(c[1], 0.0);
}

// ---------------------------------------------------------------------------------------
// Connectivity

// A chain of five points, FDN(i) = {i-1, i, i+1} (so symmetric, self included), and
// curvatures c = (0, 1, 5, 1, 0.5). Neighbourhood means (by hand):
//   m0 = (0 + 1) / 2 = 0.5
//   m1 = (0 + 1 + 5) / 3 = 2
//   m2 = (1 + 5 + 1) / 3 = 7/3
//   m3 = (5 + 1 + 0.5) / 3 = 13/6
//   m4 = (1 + 0.5) / 2 = 0.75
// Mutual: SA_ij = c_j <= m_i && c_i <= m_j.
//   (0,1): 1 <= 0.5? no                         -> false
//   (1,2): 5 <= 2? no                           -> false
//   (2,3): 1 <= 7/3 and 5 <= 13/6? no           -> false
//   (3,4): 0.5 <= 13/6 and 1 <= 0.75? no        -> false
//   self (1,1): 1 <= 2                          -> true; (2,2): 5 <= 7/3 no -> false
// Own: SA_ij = c_i <= m_i && c_j <= m_j; c_i <= m_i holds for 0 (0 <= .5), 1 (1 <= 2),
// 3 (1 <= 13/6), 4 (.5 <= .75), not for 2 (5 > 7/3).
//   (0,1): true; (1,2): false; (2,3): false; (3,4): true.
class ConnectivityChain : public ::testing::Test {
 protected:
  Neighbourhoods n = hand_neighbourhoods({{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {3, 4}});
  Eigen::VectorXd curvature = (Eigen::VectorXd(5) << 0, 1, 5, 1, 0.5).finished();
};

TEST_F(ConnectivityChain, NeighbourhoodMeans) {
  const Connectivity c(n, curvature, ConnectivityRule::Mutual);
  const Eigen::VectorXd& m = c.neighbourhood_mean();
  ASSERT_EQ(m.size(), 5);
  EXPECT_DOUBLE_EQ(m[0], 0.5);
  EXPECT_DOUBLE_EQ(m[1], 2.0);
  EXPECT_DOUBLE_EQ(m[2], 7.0 / 3);
  EXPECT_DOUBLE_EQ(m[3], 13.0 / 6);
  EXPECT_DOUBLE_EQ(m[4], 0.75);
}

TEST_F(ConnectivityChain, MutualRule) {
  const Connectivity c(n, curvature, ConnectivityRule::Mutual);
  EXPECT_FALSE(c.connected(0, 1));
  EXPECT_FALSE(c.connected(1, 2));
  EXPECT_FALSE(c.connected(2, 3));
  EXPECT_FALSE(c.connected(3, 4));
  EXPECT_TRUE(c.connected(1, 1));
  EXPECT_FALSE(c.connected(2, 2));
}

TEST_F(ConnectivityChain, OwnRule) {
  const Connectivity c(n, curvature, ConnectivityRule::Own);
  EXPECT_TRUE(c.connected(0, 1));
  EXPECT_FALSE(c.connected(1, 2));
  EXPECT_FALSE(c.connected(2, 3));
  EXPECT_TRUE(c.connected(3, 4));
}

TEST_F(ConnectivityChain, RulesDifferWhereExpected) {
  // A second curvature set where Mutual holds and Own does not: c = (0, 3, 1, 10, 10).
  // m1 = 4/3, m2 = 14/3: Mutual (1,2): 1 <= 4/3 and 3 <= 14/3 -> true;
  // Own (1,2): 3 <= 4/3? no -> false.
  const Eigen::VectorXd c2 = (Eigen::VectorXd(5) << 0, 3, 1, 10, 10).finished();
  EXPECT_TRUE(Connectivity(n, c2, ConnectivityRule::Mutual).connected(1, 2));
  EXPECT_FALSE(Connectivity(n, c2, ConnectivityRule::Own).connected(1, 2));
}

TEST(Connectivity, SymmetricOnARealCloud) {
  Points p = uniform_box(2000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.05), 9);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, 2) += 0.2 * std::sin(6 * p(i, 0));
  const double alpha = 0.08;
  const Curvatures c = curvatures(p, alpha);
  for (ConnectivityRule rule : {ConnectivityRule::Mutual, ConnectivityRule::Own}) {
    const Connectivity sa(c.fdn, c.one, rule);
    std::size_t connected = 0, pairs = 0;
    for (std::size_t i = 0; i < c.fdn.point_count(); ++i)
      for (const std::uint32_t* j = c.fdn.begin(i); j != c.fdn.end(i); ++j) {
        ASSERT_EQ(sa.connected(i, *j), sa.connected(*j, i)) << i << " " << *j;
        // The definition, directly.
        const double ci = c.one[i], cj = c.one[*j];
        const double mi = sa.neighbourhood_mean()[i], mj = sa.neighbourhood_mean()[*j];
        const bool expected = rule == ConnectivityRule::Mutual ? (cj <= mi && ci <= mj) : (ci <= mi && cj <= mj);
        ASSERT_EQ(sa.connected(i, *j), expected);
        connected += expected;
        ++pairs;
      }
    // Neither everything nor nothing.
    EXPECT_GT(connected, pairs / 10);
    EXPECT_LT(connected, pairs);
  }
}
