// Built instead of normals_ceres.cpp when Ceres is switched off (ADASEG_WITH_CERES=OFF).
#include "adaseg/normals.hpp"

#include <stdexcept>

namespace adaseg {

bool have_ceres() { return false; }

Eigen::Vector3d ceres_normal(const Points&, std::size_t, const std::uint32_t*, const std::uint32_t*,
                             double, const Eigen::Vector3d&) {
  throw std::logic_error("adaseg was built without Ceres (ADASEG_WITH_CERES=OFF)");
}

}  // namespace adaseg
