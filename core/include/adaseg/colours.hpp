// One colour per segment, the same in the command line, the MeshLab filter and Python.
#pragma once

#include <array>
#include <cstdint>

namespace adaseg {

using Rgb = std::array<std::uint8_t, 3>;

// Distinct, deterministic colours: hues stepped by the golden angle, so neighbouring labels
// differ strongly. Label -1 (unassigned) is mid grey.
Rgb segment_colour(int label);

}  // namespace adaseg
