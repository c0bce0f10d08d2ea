#include "adaseg/density.hpp"

#include "adaseg/parallel.hpp"

#include <cmath>
#include <vector>

namespace adaseg {

Eigen::VectorXd representativeness(const Points& points, const Neighbourhoods& neighbourhoods,
                                   double alpha, Execution& execution) {
  const std::size_t n = neighbourhoods.point_count();
  const double inverse_h2 = 4.0 / (alpha * alpha);
  Eigen::VectorXd rho(static_cast<Eigen::Index>(n));
  parallel_for(n, execution, [&](std::size_t i) {
    // Squared distances first, then the kernel in a loop of its own, which vectorises. The
    // point itself (distance 0) adds exactly 1: that is Eq. 4's leading 1.
    thread_local std::vector<double> terms;
    terms.resize(neighbourhoods.size(i));
    std::size_t k = 0;
    for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j, ++k)
      terms[k] = (points.row(*j) - points.row(i)).squaredNorm() * inverse_h2;
    double sum = 0;
    for (std::size_t t = 0; t < terms.size(); ++t) sum += std::exp(-terms[t]);
    rho[static_cast<Eigen::Index>(i)] = sum;
  });
  return rho;
}

}  // namespace adaseg
