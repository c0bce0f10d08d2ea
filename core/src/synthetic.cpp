#include "adaseg/synthetic.hpp"

#include <cmath>
#include <functional>
#include <random>

namespace adaseg {
namespace {

// Uniform and normal variates from mt19937_64's bits, the same on every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double normal() {
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }

 private:
  std::mt19937_64 engine_;
};

struct Part {
  double area;
  std::function<Eigen::Vector3d(Random&)> sample;
};

LabelledPoints sample_parts(const std::vector<Part>& parts, std::size_t point_count,
                            double noise_sigma, Random& random) {
  double total = 0;
  for (const auto& part : parts) total += part.area;
  LabelledPoints out;
  out.points.resize(static_cast<Eigen::Index>(point_count), 3);
  out.labels.resize(point_count);
  for (std::size_t i = 0; i < point_count; ++i) {
    // Part by area, then a point on it.
    double pick = random.uniform() * total;
    std::size_t k = 0;
    while (k + 1 < parts.size() && pick >= parts[k].area) pick -= parts[k++].area;
    Eigen::Vector3d p = parts[k].sample(random);
    if (noise_sigma > 0) p += noise_sigma * Eigen::Vector3d(random.normal(), random.normal(), random.normal());
    out.points.row(static_cast<Eigen::Index>(i)) = p.transpose();
    out.labels[i] = static_cast<int>(k);
  }
  return out;
}

}  // namespace

LabelledPoints primitives_scene(std::size_t point_count, double noise_fraction, std::uint64_t seed) {
  Random random(seed);
  // Ground [-1, 1]^2 at z = 0, wall x = -1 up to z = 1; box [0.1, 0.7] x [-0.8, -0.2] x [0, 0.5];
  // cylinder at (-0.4, 0.4), radius 0.25, height 0.6; sphere at (0.5, 0.5, 0.55), radius 0.3.
  const double bx0 = 0.1, bx1 = 0.7, by0 = -0.8, by1 = -0.2, bh = 0.5;
  const Eigen::Vector2d cc(-0.4, 0.4);
  const double cr = 0.25, ch = 0.6;
  const Eigen::Vector3d sc(0.5, 0.5, 0.55);
  const double sr = 0.3;
  auto on_ground = [=](double x, double y) {
    const bool in_box = x > bx0 && x < bx1 && y > by0 && y < by1;
    const bool in_cylinder = (Eigen::Vector2d(x, y) - cc).norm() < cr;
    return !in_box && !in_cylinder;
  };
  std::vector<Part> parts;
  const double ground_area = 4.0 - (bx1 - bx0) * (by1 - by0) - M_PI * cr * cr;
  parts.push_back({ground_area, [=](Random& r) {
                     for (;;) {
                       const double x = -1 + 2 * r.uniform(), y = -1 + 2 * r.uniform();
                       if (on_ground(x, y)) return Eigen::Vector3d(x, y, 0);
                     }
                   }});
  parts.push_back({2.0, [](Random& r) { return Eigen::Vector3d(-1, -1 + 2 * r.uniform(), r.uniform()); }});
  const double dx = bx1 - bx0, dy = by1 - by0;
  parts.push_back({dx * dy, [=](Random& r) {
                     return Eigen::Vector3d(bx0 + dx * r.uniform(), by0 + dy * r.uniform(), bh);
                   }});
  for (double x : {bx0, bx1})
    parts.push_back({dy * bh, [=](Random& r) {
                       return Eigen::Vector3d(x, by0 + dy * r.uniform(), bh * r.uniform());
                     }});
  for (double y : {by0, by1})
    parts.push_back({dx * bh, [=](Random& r) {
                       return Eigen::Vector3d(bx0 + dx * r.uniform(), y, bh * r.uniform());
                     }});
  parts.push_back({2 * M_PI * cr * ch, [=](Random& r) {
                     const double a = 2 * M_PI * r.uniform();
                     return Eigen::Vector3d(cc.x() + cr * std::cos(a), cc.y() + cr * std::sin(a), ch * r.uniform());
                   }});
  parts.push_back({M_PI * cr * cr, [=](Random& r) {
                     const double a = 2 * M_PI * r.uniform(), t = cr * std::sqrt(r.uniform());
                     return Eigen::Vector3d(cc.x() + t * std::cos(a), cc.y() + t * std::sin(a), ch);
                   }});
  parts.push_back({4 * M_PI * sr * sr, [=](Random& r) {
                     const double z = 2 * r.uniform() - 1, a = 2 * M_PI * r.uniform();
                     const double t = std::sqrt(1 - z * z);
                     return Eigen::Vector3d(sc + sr * Eigen::Vector3d(t * std::cos(a), t * std::sin(a), z));
                   }});
  const double diagonal = std::sqrt(2.0 * 2.0 + 2.0 * 2.0 + 1.0);
  return sample_parts(parts, point_count, noise_fraction * diagonal, random);
}

LabelledPoints crease(std::size_t point_count, double angle_degrees, double noise, std::uint64_t seed) {
  Random random(seed);
  const double a = angle_degrees * M_PI / 180.0;
  // Plane 0: z = 0, x in [-1, 0]; plane 1 leaves the crease (x = 0) bent up by a, so the
  // normals differ by a.
  const Eigen::Vector3d direction(std::cos(a), 0, std::sin(a));
  std::vector<Part> parts;
  parts.push_back({1.0, [](Random& r) { return Eigen::Vector3d(-r.uniform(), r.uniform(), 0); }});
  parts.push_back({1.0, [=](Random& r) {
                     return Eigen::Vector3d(r.uniform() * direction + Eigen::Vector3d(0, r.uniform(), 0));
                   }});
  return sample_parts(parts, point_count, noise, random);
}

}  // namespace adaseg
