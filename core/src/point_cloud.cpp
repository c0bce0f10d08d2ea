#include "adaseg/point_cloud.hpp"

#include <stdexcept>

namespace adaseg {

const PointProperty* PointCloud::find_property(const std::string& name) const {
  for (const auto& p : properties)
    if (p.name == name) return &p;
  return nullptr;
}

PointProperty* PointCloud::find_property(const std::string& name) {
  for (auto& p : properties)
    if (p.name == name) return &p;
  return nullptr;
}

PointProperty& PointCloud::set_property(const std::string& name, ScalarType type,
                                        std::vector<double> values) {
  if (values.size() != size())
    throw std::invalid_argument("property '" + name + "' has " + std::to_string(values.size()) +
                                " values for " + std::to_string(size()) + " points");
  PointProperty* existing = find_property(name);
  if (!existing) {
    properties.push_back({name, type, {}});
    existing = &properties.back();
  }
  existing->type = type;
  existing->values = std::move(values);
  return *existing;
}

}  // namespace adaseg
