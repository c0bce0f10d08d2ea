// Point connectivity (Sect. 4.2): the adjacency SA as a predicate on neighbour pairs, never a
// matrix. Two points are connected when they are FDNs of each other and their curvature is
// below the mean curvature of the neighbourhood.
#pragma once

#include "adaseg/neighbours.hpp"

#include <Eigen/Core>

namespace adaseg {

enum class ConnectivityRule {
  Mutual,  // SA_ij: curv_j <= mean over FDN(i) and curv_i <= mean over FDN(j)
  Own,     // SA_ij: curv_i <= mean over FDN(i) and curv_j <= mean over FDN(j)
};

class Connectivity {
 public:
  Connectivity(const Neighbourhoods& neighbourhoods, Eigen::VectorXd curvature,
               ConnectivityRule rule);
  // For j in FDN(i) (FDN is symmetric: the same alpha for every point).
  bool connected(std::size_t i, std::size_t j) const {
    return rule_ == ConnectivityRule::Mutual
               ? curvature_[j] <= mean_[i] && curvature_[i] <= mean_[j]
               : curvature_[i] <= mean_[i] && curvature_[j] <= mean_[j];
  }
  const Eigen::VectorXd& neighbourhood_mean() const { return mean_; }

 private:
  Eigen::VectorXd curvature_, mean_;
  ConnectivityRule rule_;
};

}  // namespace adaseg
