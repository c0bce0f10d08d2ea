#include "adaseg/density.hpp"

#include "adaseg/parallel.hpp"

#include <cmath>

namespace adaseg {

Eigen::VectorXd representativeness(const Points& points, const Neighbourhoods& neighbourhoods,
                                   double alpha, Execution& execution) {
  const std::size_t n = neighbourhoods.point_count();
  const double inverse_h2 = 4.0 / (alpha * alpha);
  Eigen::VectorXd rho(static_cast<Eigen::Index>(n));
  parallel_for(n, execution, [&](std::size_t i) {
    double sum = 1.0;
    for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j)
      if (*j != i) sum += std::exp(-(points.row(*j) - points.row(i)).squaredNorm() * inverse_h2);
    rho[static_cast<Eigen::Index>(i)] = sum;
  });
  return rho;
}

}  // namespace adaseg
