#include "adaseg/connectivity.hpp"

namespace adaseg {

Connectivity::Connectivity(const Neighbourhoods& neighbourhoods, Eigen::VectorXd curvature,
                           ConnectivityRule rule)
    : curvature_(std::move(curvature)), mean_(curvature_.size()), rule_(rule) {
  for (std::size_t i = 0; i < neighbourhoods.point_count(); ++i) {
    double sum = 0;
    for (const std::uint32_t* j = neighbourhoods.begin(i); j != neighbourhoods.end(i); ++j)
      sum += curvature_[*j];
    const std::size_t k = neighbourhoods.size(i);
    mean_[static_cast<Eigen::Index>(i)] = k ? sum / static_cast<double>(k) : 0.0;
  }
}

}  // namespace adaseg
