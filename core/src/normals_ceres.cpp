// Eq. 8 minimised as stated, with the unit-norm constraint as Ceres' sphere manifold: the
// reference the reweighted solver is checked against.
#include "adaseg/normals.hpp"

#include <ceres/ceres.h>

namespace adaseg {
namespace {

// f_k(n) = exp(-lambda r^2 / 2) r with r = o_k.n, so that 1/2 sum f_k^2 is Eq. 8.
struct WeightedResidual {
  Eigen::Vector3d o;
  double lambda;
  template <class T>
  bool operator()(const T* n, T* residual) const {
    const T r = T(o.x()) * n[0] + T(o.y()) * n[1] + T(o.z()) * n[2];
    residual[0] = ceres::exp(-T(lambda) * r * r / T(2)) * r;
    return true;
  }
};

}  // namespace

bool have_ceres() { return true; }

Eigen::Vector3d ceres_normal(const Points& points, std::size_t point, const std::uint32_t* first,
                             const std::uint32_t* last, double lambda,
                             const Eigen::Vector3d& initial) {
  Eigen::Vector3d n = initial.normalized();
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (const std::uint32_t* j = first; j != last; ++j) {
    const Eigen::Vector3d o = (points.row(*j) - points.row(point)).transpose();
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<WeightedResidual, 1, 3>(new WeightedResidual{o, lambda}),
        nullptr, n.data());
  }
  if (problem.NumResidualBlocks() == 0) return n;
  problem.SetManifold(n.data(), new ceres::SphereManifold<3>());
  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return n.normalized();
}

}  // namespace adaseg
