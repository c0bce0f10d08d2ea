// Normals: PCA (Eq. 11's smallest axis), robust Eq. 8 by reweighted PCA and by Ceres, and
// noise relocation (Eq. 9).
#include "adaseg/normals.hpp"

#include "adaseg/moments.hpp"
#include "adaseg/neighbours.hpp"
#include "adaseg/scale.hpp"
#include "adaseg/synthetic.hpp"
#include "stage_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>

using namespace adaseg;
using namespace adaseg_test;

namespace {

struct Stage {
  Points points;
  std::unique_ptr<NeighbourIndex> index;
  double alpha = 0;
  Neighbourhoods fdn;
  LocalMoments moments;
};

// alpha from Eq. 3 unless given.
std::unique_ptr<Stage> make_stage(Points points, double alpha = 0) {
  auto s = std::make_unique<Stage>();
  s->points = std::move(points);
  s->index = std::make_unique<NeighbourIndex>(s->points);
  s->alpha = alpha > 0 ? alpha : neighbourhood_radius(*s->index, {}, serial()).radius;
  Execution execution(1);
  s->fdn = radius_neighbourhoods(*s->index, s->alpha, execution);
  s->moments = local_moments(s->points, s->fdn, execution);
  return s;
}

Normals normals_of(const Stage& s, NormalMethod method, const RobustNormalParams& params = {}) {
  Execution execution(1);
  return estimate_normals(s.points, s.fdn, s.moments, s.alpha, method, params, execution);
}

double lambda_of(const Stage& s, const RobustNormalParams& params = {}) {
  const double r = params.residual_scale * s.alpha;
  return 1.0 / (r * r);
}

// Points on the plane through `origin` spanned by u, v (orthonormal), coordinates in
// [0, extent)^2, plus Gaussian noise of `noise` along the normal.
Points plane_points(std::size_t n, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                    const Eigen::Vector3d& v, double extent, double noise, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0, extent);
  std::normal_distribution<double> gauss(0, 1);
  const Eigen::Vector3d normal = u.cross(v);
  Points p(static_cast<Eigen::Index>(n), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double a = uniform(engine), b = uniform(engine);
    const double z = noise > 0 ? noise * gauss(engine) : 0.0;
    p.row(i) = (origin + a * u + b * v + z * normal).transpose();
  }
  return p;
}

struct TiltedPlane {
  Eigen::Vector3d origin{1234.5, -2345.25, 777.0};
  Eigen::Vector3d u, v, normal;
  TiltedPlane() {
    const Eigen::Matrix3d r = generic_rotation();
    u = r.col(0);
    v = r.col(1);
    normal = r.col(2);
  }
};

// For the 90 degree crease: plane 0 is z = 0 (normal z), plane 1 is x = 0 (normal x).
Eigen::Vector3d crease_normal(int label) {
  return label == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
}

// Points within `distance` of the crease line (x = z = 0).
std::vector<Eigen::Index> near_crease(const Points& p, double distance) {
  std::vector<Eigen::Index> out;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    if (std::hypot(p(i, 0), p(i, 2)) < distance && p(i, 1) > distance && p(i, 1) < 1 - distance)
      out.push_back(i);
  return out;
}

double mean_angle_error(const Normals& n, const LabelledPoints& truth, const std::vector<Eigen::Index>& which) {
  double sum = 0;
  for (Eigen::Index i : which) sum += line_angle_degrees(n.row(i).transpose(), crease_normal(truth.labels[i]));
  return sum / static_cast<double>(which.size());
}

}  // namespace

// ---------------------------------------------------------------------------------------
// PCA and robust normals on a plane

TEST(Normals, PcaOnATiltedOffsetPlaneIsThePlaneNormal) {
  const TiltedPlane plane;
  const auto s = make_stage(plane_points(3000, plane.origin, plane.u, plane.v, 2.0, 0, 1));
  const Normals n = normals_of(*s, NormalMethod::Pca);
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    ASSERT_NEAR(n.row(i).norm(), 1.0, 1e-12);
    ASSERT_NEAR(std::fabs(n.row(i).dot(plane.normal.transpose())), 1.0, 1e-9) << "point " << i;
    ASSERT_LT(std::min((n.row(i).transpose() - plane.normal).norm(), (n.row(i).transpose() + plane.normal).norm()),
              1e-9);
  }
}

TEST(Normals, RobustOnACleanPlaneEqualsPca) {
  const TiltedPlane plane;
  const auto s = make_stage(plane_points(3000, plane.origin, plane.u, plane.v, 2.0, 0, 2));
  const Normals pca = normals_of(*s, NormalMethod::Pca);
  const Normals robust = normals_of(*s, NormalMethod::Robust);
  // On a plane "away from the centroid" is undefined (the offset is in the plane), so the
  // sign is arbitrary: compare as lines.
  for (Eigen::Index i = 0; i < pca.rows(); ++i)
    ASSERT_LT(std::min((pca.row(i) - robust.row(i)).norm(), (pca.row(i) + robust.row(i)).norm()), 1e-9)
        << "point " << i;
}

TEST(Normals, OrientedAwayFromTheCentroidOnASphere) {
  // Quasi-uniform points on a sphere: the normal is radial, and points outwards.
  const int n = 3000;
  Points p(n, 3);
  const Eigen::Vector3d centre(5, 6, 7);
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = i * M_PI * (3 - std::sqrt(5.0));
    p.row(i) = (centre + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z)).transpose();
  }
  const auto s = make_stage(p);
  for (NormalMethod method : {NormalMethod::Pca, NormalMethod::Robust}) {
    const Normals normals = normals_of(*s, method);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d radial = (p.row(i).transpose() - centre).normalized();
      ASSERT_GT(normals.row(i).dot(radial.transpose()), 0.99) << "point " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Near a sharp crease

// Points within alpha of the crease, split by distance d: in the band 0.2 alpha <= d < alpha
// the point's own plane is clearly the better fit; closer than 0.2 alpha both planes fit
// about as well, so a robust fit may legitimately pick either.
namespace {
struct CreaseBands {
  std::vector<Eigen::Index> close, band;
};
CreaseBands crease_bands(const Points& p, double alpha) {
  CreaseBands b;
  for (Eigen::Index i : near_crease(p, alpha))
    (std::hypot(p(i, 0), p(i, 2)) < 0.2 * alpha ? b.close : b.band).push_back(i);
  return b;
}

double mean_error_to_either_plane(const Normals& n, const std::vector<Eigen::Index>& which) {
  double sum = 0;
  for (Eigen::Index i : which)
    sum += std::min(line_angle_degrees(n.row(i).transpose(), crease_normal(0)),
                    line_angle_degrees(n.row(i).transpose(), crease_normal(1)));
  return sum / static_cast<double>(which.size());
}
}  // namespace

TEST(Normals, RobustBeatsPcaNearA90DegreeCrease) {
  const LabelledPoints c = crease(8000, 90, 0, 3);
  const auto s = make_stage(c.points);
  const Normals pca = normals_of(*s, NormalMethod::Pca), robust = normals_of(*s, NormalMethod::Robust);
  const std::vector<Eigen::Index> near = near_crease(s->points, s->alpha);
  const CreaseBands bands = crease_bands(s->points, s->alpha);
  ASSERT_GT(bands.band.size(), 300u);
  ASSERT_GT(bands.close.size(), 60u);
  // Everything within alpha: robust is better on average (about 10 vs 19 degrees; the
  // close points that pick the other plane cost it 90 degrees each).
  EXPECT_GT(mean_angle_error(pca, c, near), 10.0);
  EXPECT_LT(mean_angle_error(robust, c, near), 0.75 * mean_angle_error(pca, c, near));
  // The band: less than half of PCA's error (about 3 vs 14 degrees).
  EXPECT_LT(mean_angle_error(robust, c, bands.band), 0.5 * mean_angle_error(pca, c, bands.band));
  EXPECT_LT(mean_angle_error(robust, c, bands.band), 5.0);
  // Close to the crease robust normals pick one of the planes; PCA's lie in between.
  EXPECT_LT(mean_error_to_either_plane(robust, bands.close), 0.5 * mean_error_to_either_plane(pca, bands.close));
}

TEST(Normals, CeresAndRobustAgreeOnAPlane) {
  if (!have_ceres()) GTEST_SKIP() << "built without Ceres";
  const TiltedPlane plane;
  const auto s = make_stage(plane_points(2000, plane.origin, plane.u, plane.v, 2.0, 0, 4));
  const double lambda = lambda_of(*s);
  for (Eigen::Index i = 0; i < s->points.rows(); i += 20) {
    const Eigen::Vector3d start = s->moments.smallest_axis.row(i).transpose();
    const Eigen::Vector3d ceres = ceres_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, start);
    const Eigen::Vector3d robust =
        robust_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, start, RobustNormalParams{});
    // The reweighting stops once a step changes 1 - |cos| by less than 1e-7.
    ASSERT_LT(line_angle_degrees(ceres, plane.normal), 1e-5);
    ASSERT_LT(line_angle_degrees(robust, plane.normal), 1e-5);
    ASSERT_NEAR(std::fabs(ceres.dot(robust)), 1.0, 1e-12);
  }
  // From a start 5 degrees off, both find the plane: every residual |o.n| <= alpha sin 5deg
  // is below 1/sqrt(lambda) = alpha/4, where Eq. 8's terms still grow with |r|.
  const Eigen::Index i = 1000;
  const Eigen::Vector3d off5 = Eigen::AngleAxisd(5 * M_PI / 180, plane.u) * plane.normal;
  EXPECT_LT(line_angle_degrees(ceres_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, off5), plane.normal),
            1e-6);
  EXPECT_LT(line_angle_degrees(robust_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, off5,
                                             RobustNormalParams{}),
                               plane.normal),
            1e-6);
  // From 30 degrees off, residuals up to alpha/2 are past Eq. 8's peak at alpha/4, so the
  // stated objective can fall by tilting further (Ceres then leaves the plane; not tested,
  // it is Eq. 8's nature). Ceres still never raises the objective, and the reweighting,
  // whose weights only shrink with |r|, still finds the plane.
  const Eigen::Vector3d off30 = Eigen::AngleAxisd(30 * M_PI / 180, plane.u) * plane.normal;
  const Eigen::Vector3d c30 = ceres_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, off30);
  EXPECT_LE(normal_objective(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, c30),
            normal_objective(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, off30));
  EXPECT_LT(line_angle_degrees(robust_normal(s->points, i, s->fdn.begin(i), s->fdn.end(i), lambda, off30,
                                             RobustNormalParams{}),
                               plane.normal),
            1e-6);
}

namespace {
struct SolverComparison {
  std::vector<double> angle_between;           // degrees, ceres vs robust
  std::vector<double> f_pca, f_robust, f_ceres;  // Eq. 8's objective
  std::vector<double> ceres_error, robust_error;
};

SolverComparison compare_solvers(const Stage& s, const LabelledPoints& c, const std::vector<Eigen::Index>& which,
                                 const RobustNormalParams& params = {}) {
  SolverComparison out;
  const double lambda = lambda_of(s);
  for (Eigen::Index i : which) {
    const Eigen::Vector3d pca = s.moments.smallest_axis.row(i).transpose();
    const Eigen::Vector3d ceres = ceres_normal(s.points, i, s.fdn.begin(i), s.fdn.end(i), lambda, pca);
    const Eigen::Vector3d robust =
        robust_normal(s.points, i, s.fdn.begin(i), s.fdn.end(i), lambda, pca, params);
    out.angle_between.push_back(line_angle_degrees(ceres, robust));
    out.f_pca.push_back(normal_objective(s.points, i, s.fdn.begin(i), s.fdn.end(i), lambda, pca));
    out.f_robust.push_back(normal_objective(s.points, i, s.fdn.begin(i), s.fdn.end(i), lambda, robust));
    out.f_ceres.push_back(normal_objective(s.points, i, s.fdn.begin(i), s.fdn.end(i), lambda, ceres));
    out.ceres_error.push_back(line_angle_degrees(ceres, crease_normal(c.labels[i])));
    out.robust_error.push_back(line_angle_degrees(robust, crease_normal(c.labels[i])));
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}
}  // namespace

TEST(Normals, CeresAndRobustAgreeNearACreaseAndCeresImprovesOnPca) {
  if (!have_ceres()) GTEST_SKIP() << "built without Ceres";
  const LabelledPoints c = crease(8000, 90, 0, 5);
  const auto s = make_stage(c.points);
  const CreaseBands bands = crease_bands(s->points, s->alpha);
  ASSERT_GT(bands.band.size(), 300u);
  std::vector<Eigen::Index> all = bands.band;
  all.insert(all.end(), bands.close.begin(), bands.close.end());
  const SolverComparison r = compare_solvers(*s, c, all);
  // Ceres descends from the PCA normal: never a worse objective than PCA's, anywhere.
  for (std::size_t k = 0; k < all.size(); ++k)
    EXPECT_LE(r.f_ceres[k], r.f_pca[k] * (1 + 1e-12)) << "point " << all[k];
  // In the band the two solvers agree within a few degrees (measured: median ~2.5, 90% ~4;
  // see RobustNormalMinimisesEq8 for why they are not closer). The close points are left
  // out: there both planes fit and the solvers may pick different ones.
  const std::vector<double> band_angles(r.angle_between.begin(), r.angle_between.begin() + bands.band.size());
  EXPECT_LT(quantile(band_angles, 0.5), 4.0);
  EXPECT_LT(quantile(band_angles, 0.9), 6.0);
}

// The default (Welsch) reweighting, weights exp(-lambda r^2) in a weighted PCA, has fixed
// points where
// sum exp(-lambda r^2) r o = mu n, the stationarity condition of the Welsch loss
// sum (1 - exp(-lambda r^2)), whereas Eq. 8's gradient carries an extra (1 - lambda r^2):
// sum exp(-lambda r^2) (1 - lambda r^2) r o = mu n. Near a crease, where some residuals are
// not ~0, the two differ: Ceres (Eq. 8 as stated) reaches an objective ~10% lower, a few
// degrees away, and nearer the true plane. Reweighting::Stationary uses Eq. 8's gradient
// weights, so it must land on Ceres's minimum.
TEST(Normals, StationaryReweightingMinimisesEq8) {
  if (!have_ceres()) GTEST_SKIP() << "built without Ceres";
  const LabelledPoints c = crease(8000, 90, 0, 5);
  const auto s = make_stage(c.points);
  std::vector<Eigen::Index> band = crease_bands(s->points, s->alpha).band;
  band.resize(150);
  RobustNormalParams stationary;
  stationary.reweighting = Reweighting::Stationary;
  stationary.max_iterations = 50;
  const SolverComparison r = compare_solvers(*s, c, band, stationary);
  int worse = 0;
  for (std::size_t k = 0; k < band.size(); ++k)
    if (r.f_robust[k] > 1.01 * r.f_ceres[k]) ++worse;
  EXPECT_EQ(worse, 0) << "of " << band.size() << " points within alpha of the crease, robust_normal's Eq. 8 "
                      << "objective exceeds Ceres's by more than 1% at " << worse
                      << "; median angle between them " << quantile(r.angle_between, 0.5)
                      << " degrees; mean error vs the true plane: robust "
                      << std::accumulate(r.robust_error.begin(), r.robust_error.end(), 0.0) / band.size()
                      << ", ceres " << std::accumulate(r.ceres_error.begin(), r.ceres_error.end(), 0.0) / band.size();
}

TEST(Normals, ObjectiveByHand) {
  // Three neighbours at offsets (0,0,0), (1,0,0.1), (0,1,-0.2) from point 0; n = z:
  // residuals 0, 0.1, -0.2; objective 1/2 sum e^{-lambda r^2} r^2.
  Points p(3, 3);
  p << 5, 5, 5, 6, 5, 5.1, 5, 6, 4.8;
  const std::uint32_t idx[3] = {0, 1, 2};
  const double lambda = 10;
  const double expected = 0.5 * (std::exp(-lambda * 0.01) * 0.01 + std::exp(-lambda * 0.04) * 0.04);
  EXPECT_NEAR(normal_objective(p, 0, idx, idx + 3, lambda, Eigen::Vector3d::UnitZ()), expected, 1e-15);
}

// ---------------------------------------------------------------------------------------
// Scale invariance and relocation

TEST(Normals, RobustNormalsUnchangedByScaling) {
  // A noisy crease: the weights matter, and they must not depend on the units.
  const LabelledPoints c = crease(6000, 90, 0.004, 6);
  const auto a = make_stage(c.points);
  Points big = c.points * 1000.0;
  // Same neighbourhoods (index lists) and alpha * 1000: only the arithmetic is rescaled.
  auto b = std::make_unique<Stage>();
  b->points = big;
  b->alpha = 1000.0 * a->alpha;
  b->fdn = a->fdn;
  Execution execution(1);
  b->moments = local_moments(b->points, b->fdn, execution);
  const Normals na = normals_of(*a, NormalMethod::Robust), nb = normals_of(*b, NormalMethod::Robust);
  double worst = 0;
  for (Eigen::Index i = 0; i < na.rows(); ++i) worst = std::max(worst, (na.row(i) - nb.row(i)).norm());
  EXPECT_LT(worst, 1e-9);
}

TEST(Relocation, PullsANoisyPlaneOntoThePlane) {
  const TiltedPlane plane;
  const double noise = 0.01;
  const auto s = make_stage(plane_points(5000, plane.origin, plane.u, plane.v, 2.0, noise, 7));
  Execution execution(1);
  const Relocation r = relocate_points(s->points, s->fdn, s->moments, s->alpha, RobustNormalParams{}, execution);
  ASSERT_EQ(r.positions.rows(), s->points.rows());
  double before = 0, after = 0, normal_error = 0;
  for (Eigen::Index i = 0; i < s->points.rows(); ++i) {
    const double d0 = (s->points.row(i).transpose() - plane.origin).dot(plane.normal);
    const double d1 = (r.positions.row(i).transpose() - plane.origin).dot(plane.normal);
    before += d0 * d0;
    after += d1 * d1;
    normal_error += line_angle_degrees(r.normals.row(i).transpose(), plane.normal);
    // p~ moves along its own normal only.
    const Eigen::Vector3d move = (r.positions.row(i) - s->points.row(i)).transpose();
    ASSERT_LT(move.cross(r.normals.row(i).transpose()).norm(), 1e-9 * std::max(1.0, move.norm()) + 1e-12);
  }
  before = std::sqrt(before / s->points.rows());
  after = std::sqrt(after / s->points.rows());
  EXPECT_NEAR(before, noise, 0.1 * noise);
  EXPECT_LT(after, before / 2);  // measured: about 11 times lower
  EXPECT_LT(normal_error / static_cast<double>(s->points.rows()), 2.0);
}
