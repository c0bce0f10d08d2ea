// Small helpers shared by the algorithm-stage tests: seeded random clouds, regular grids,
// rigid motions and brute-force references. Everything here is deliberately naive (O(N^2)
// where that is the obvious way) so that it can serve as an independent reference.
#pragma once

#include "adaseg/neighbours.hpp"
#include "adaseg/point_cloud.hpp"
#include "adaseg/progress.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace adaseg_test {

using adaseg::Points;

// One thread, no progress, never cancelled: for calling a stage on its own.
inline adaseg::Execution& serial() {
  static thread_local adaseg::Execution execution(1);
  return execution;
}

// Uniform points in the box [low, high].
inline Points uniform_box(std::size_t n, const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                          std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points p(static_cast<Eigen::Index>(n), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < 3; ++d) p(i, d) = low[d] + (high[d] - low[d]) * u(engine);
  return p;
}

// Isotropic Gaussian blobs, `per_blob` points around each centre.
inline Points gaussian_blobs(const std::vector<Eigen::Vector3d>& centres, std::size_t per_blob,
                             double sigma, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> g(0.0, sigma);
  Points p(static_cast<Eigen::Index>(centres.size() * per_blob), 3);
  Eigen::Index row = 0;
  for (const auto& c : centres)
    for (std::size_t k = 0; k < per_blob; ++k, ++row)
      for (int d = 0; d < 3; ++d) p(row, d) = c[d] + g(engine);
  return p;
}

// nx x ny x nz lattice with the given spacing, first point at the origin.
inline Points grid(int nx, int ny, int nz, double spacing) {
  Points p(static_cast<Eigen::Index>(nx) * ny * nz, 3);
  Eigen::Index row = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++row) p.row(row) << i * spacing, j * spacing, k * spacing;
  return p;
}

// A fixed, "generic" rotation (no axis aligned with a coordinate axis).
inline Eigen::Matrix3d generic_rotation() {
  return (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 0.5, 1).normalized()))
      .toRotationMatrix();
}

// Rows p -> R p + t.
inline Points transformed(const Points& points, const Eigen::Matrix3d& rotation,
                          const Eigen::Vector3d& translation) {
  Points out(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    out.row(i) = (rotation * points.row(i).transpose() + translation).transpose();
  return out;
}

// A seeded random permutation of 0..n-1.
inline std::vector<std::uint32_t> random_permutation(std::size_t n, std::uint64_t seed) {
  std::vector<std::uint32_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = static_cast<std::uint32_t>(i);
  std::mt19937_64 engine(seed);
  std::shuffle(perm.begin(), perm.end(), engine);
  return perm;
}

// Row k of the result is row perm[k] of points.
inline Points permuted_rows(const Points& points, const std::vector<std::uint32_t>& perm) {
  Points out(points.rows(), 3);
  for (std::size_t k = 0; k < perm.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = points.row(perm[k]);
  return out;
}

// Squared distance summed coordinate by coordinate in the order x, y, z.
inline double squared_distance(const double* a, const double* b) {
  double s = 0;
  for (int d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return s;
}

// Brute force: indices of all points strictly closer than radius to query, ascending.
inline std::vector<std::uint32_t> brute_within(const Points& points, const double* query,
                                               double radius) {
  std::vector<std::uint32_t> out;
  for (Eigen::Index j = 0; j < points.rows(); ++j)
    if (squared_distance(points.row(j).data(), query) < radius * radius)
      out.push_back(static_cast<std::uint32_t>(j));
  return out;
}

// Angle in degrees between two lines (sign of the vectors ignored).
inline double line_angle_degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::min(1.0, std::fabs(a.normalized().dot(b.normalized())));
  return std::acos(c) * 180.0 / M_PI;
}

// FDN lists written by hand, one row per point.
inline adaseg::Neighbourhoods hand_neighbourhoods(const std::vector<std::vector<std::uint32_t>>& rows) {
  adaseg::Neighbourhoods n;
  n.offsets.push_back(0);
  for (const auto& row : rows) {
    n.indices.insert(n.indices.end(), row.begin(), row.end());
    n.offsets.push_back(n.indices.size());
  }
  n.radius = 1;
  return n;
}

}  // namespace adaseg_test
