// Robust normals (Eq. 8) and noise relocation (Eq. 9).
//
// Eq. 8: n(p) = argmin_n 1/2 sum_k exp(-lambda (o_k.n)^2) (o_k.n)^2, ||n|| = 1, o_k = p_k - p
// over FDN(p). lambda is read scale-free: lambda = 1 / (residual_scale * alpha)^2, so the
// weights do not change when the cloud is rescaled (docs/algorithm.md). The objective is not
// convex; both solvers start from the PCA normal and find the minimum near it.
#pragma once

#include "adaseg/moments.hpp"
#include "adaseg/neighbours.hpp"

#include <Eigen/Core>

namespace adaseg {

enum class NormalMethod {
  Pca,     // smallest axis of M1 (Eq. 11): the classical estimate
  Robust,  // Eq. 8 by iteratively reweighted PCA about p, from the PCA normal (see Reweighting)
  Ceres,   // Eq. 8 minimised as stated by Ceres on the unit sphere: the reference, slow
};

// The weights of the reweighted PCA, from the previous normal's residuals r.
enum class Reweighting {
  // exp(-lambda r^2): Eq. 8's own weight. Its fixed points are those of the Welsch loss
  // sum (1 - exp(-lambda r^2)), which shares Eq. 8's weights but not its minimum.
  Welsch,
  // exp(-lambda r^2) (1 - lambda r^2): Eq. 8's gradient, so the fixed points are Eq. 8's
  // stationary points (the Ceres solution); weights turn negative for r > residual scale.
  Stationary,
};

struct RobustNormalParams {
  double residual_scale = 0.25;  // lambda = 1 / (residual_scale * alpha)^2
  Reweighting reweighting = Reweighting::Welsch;
  int max_iterations = 8;
  double tolerance = 1e-7;  // stop once 1 - |n_new . n_old| falls below it (about 0.03 deg)
};

// Unit normals, one per point, oriented so that they point away from the cloud's centroid
// where that is defined (growing compares |cos|, so orientation only helps viewers).
Normals estimate_normals(const Points& points, const Neighbourhoods& neighbourhoods,
                         const LocalMoments& moments, double alpha, NormalMethod method,
                         const RobustNormalParams& params, Execution& execution);

// Eq. 8 for one point by reweighted PCA, from initial.
Eigen::Vector3d robust_normal(const Points& points, std::size_t point, const std::uint32_t* first,
                              const std::uint32_t* last, double lambda,
                              const Eigen::Vector3d& initial, const RobustNormalParams& params);

// Eq. 8 for one point by Ceres, from initial. Throws std::logic_error when built without Ceres.
Eigen::Vector3d ceres_normal(const Points& points, std::size_t point, const std::uint32_t* first,
                             const std::uint32_t* last, double lambda,
                             const Eigen::Vector3d& initial);
bool have_ceres();

// The value of Eq. 8's objective for one point and normal.
double normal_objective(const Points& points, std::size_t point, const std::uint32_t* first,
                        const std::uint32_t* last, double lambda, const Eigen::Vector3d& normal);

// How much normals vary inside a neighbourhood: the median over points p of the mean of
// 1 - |n_p . n_q| over q in FDN(p). Noise and sampling raise it; the automatic sigma scales it.
double normal_spread(const Neighbourhoods& neighbourhoods, const Normals& normals,
                     Execution& execution);

struct Relocation {
  Points positions;  // p~ per point
  Normals normals;   // the n that goes with it
};

// Eq. 9: argmin over p~ and n of 1/2 sum_k exp(-lambda ((p_k - p~).n)^2) ((p_k - p~).n)^2.
// Only p~'s offset along n changes the objective, so this is a robust plane fit through the
// neighbourhood (reweighted, from the PCA plane) and p~ is p projected onto that plane.
Relocation relocate_points(const Points& points, const Neighbourhoods& neighbourhoods,
                           const LocalMoments& moments, double alpha,
                           const RobustNormalParams& params, Execution& execution);

}  // namespace adaseg
