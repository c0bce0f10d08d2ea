#include "adaseg/colours.hpp"

#include <cmath>

namespace adaseg {

Rgb segment_colour(int label) {
  if (label < 0) return {128, 128, 128};
  const double golden_angle = 137.50776405003785;
  const double hue = std::fmod(label * golden_angle + 20.0, 360.0) / 60.0;
  // Alternate two saturation/value levels so that hues that come back close stay apart.
  const double saturation = (label / 3) % 2 ? 0.55 : 0.85;
  const double value = (label / 2) % 2 ? 0.80 : 0.95;
  const double c = value * saturation;
  const double x = c * (1.0 - std::fabs(std::fmod(hue, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  const double m = value - c;
  auto to_byte = [m](double v) { return static_cast<std::uint8_t>(std::lround((v + m) * 255.0)); };
  return {to_byte(r), to_byte(g), to_byte(b)};
}

}  // namespace adaseg
