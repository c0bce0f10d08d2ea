// The zero and first moments of each fixed-distance neighbourhood (Eqs. 10-11): the mean
// position M0 and the covariance M1 of FDN(p), with M1's eigen-decomposition. PCA normals
// and the moment-based curvature both read them.
#pragma once

#include "adaseg/neighbours.hpp"

#include <Eigen/Core>

#include <vector>

namespace adaseg {

struct LocalMoments {
  Points centroid;                  // M0 per point (Eq. 10)
  Points smallest_axis;             // unit eigenvector of M1's smallest eigenvalue
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> eigenvalues;  // ascending
};

LocalMoments local_moments(const Points& points, const Neighbourhoods& neighbourhoods,
                           Execution& execution);

// M0 and M1 of one set of points; the eigenvalues ascending and the smallest axis.
struct Moments {
  Eigen::Vector3d centroid;
  Eigen::Vector3d eigenvalues;
  Eigen::Vector3d smallest_axis;
};
Moments moments_of(const Points& points, const std::uint32_t* first, const std::uint32_t* last);

}  // namespace adaseg
