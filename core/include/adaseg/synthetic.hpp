// Synthetic scenes with a known segmentation, for tests, benchmarks and choosing defaults.
#pragma once

#include "adaseg/point_cloud.hpp"

#include <cstdint>
#include <vector>

namespace adaseg {

struct LabelledPoints {
  Points points;
  std::vector<int> labels;
};

// A ground plane and a wall meeting it at a right angle, a box standing on the ground (five
// visible faces), a cylinder standing on the ground (side and top) and a floating sphere:
// ten parts, points spread uniformly by area (hidden ground removed), plus Gaussian noise of
// noise_fraction times the bounding-box diagonal. Deterministic for a seed, on any platform.
LabelledPoints primitives_scene(std::size_t point_count, double noise_fraction,
                                std::uint64_t seed);

// Two planes meeting at a crease of the given angle (degrees) along the y axis; labels 0, 1.
LabelledPoints crease(std::size_t point_count, double angle_degrees, double noise, std::uint64_t seed);

}  // namespace adaseg
