// Representativeness rho (Eq. 4): a Gaussian kernel density with bandwidth alpha / 2.
#pragma once

#include "adaseg/neighbours.hpp"

#include <Eigen/Core>

namespace adaseg {

// rho_i = 1 + sum_{j != i} exp(-||p_i - p_j||^2 / (alpha/2)^2), summed over FDN(p_i): the
// kernel is truncated at alpha, where it has fallen to e^-4 (docs/algorithm.md, Eq. 4).
Eigen::VectorXd representativeness(const Points& points, const Neighbourhoods& neighbourhoods,
                                   double alpha, Execution& execution);

}  // namespace adaseg
