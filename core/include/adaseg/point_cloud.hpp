// The point cloud every stage and front end exchanges: positions plus any per-point
// properties read from a file, kept so that they can be written back unchanged.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace adaseg {

// N x 3, one point per row; row-major so that a C-ordered NumPy (N, 3) array maps onto it.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Normals = Points;

// The storage type a property had in its file, so a writer can keep it.
enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

// One extra per-point value (colour channel, intensity, a label, ...). Doubles hold every
// listed type exactly.
struct PointProperty {
  std::string name;
  ScalarType type = ScalarType::Float32;
  std::vector<double> values;
};

struct PointCloud {
  Points positions;
  // How the file stored x, y, z (Float32 or Float64), so that writing keeps the precision.
  ScalarType position_type = ScalarType::Float64;
  std::vector<PointProperty> properties;

  std::size_t size() const { return static_cast<std::size_t>(positions.rows()); }
  // The property of that name, or nullptr.
  const PointProperty* find_property(const std::string& name) const;
  PointProperty* find_property(const std::string& name);
  // Adds a property, or replaces the values and type of one with the same name.
  PointProperty& set_property(const std::string& name, ScalarType type, std::vector<double> values);
};

}  // namespace adaseg
