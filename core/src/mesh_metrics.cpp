#include "adaseg/mesh_metrics.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace adaseg {
namespace {

struct Graph {
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> neighbour;
  std::vector<double> length;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

void check(const Points& vertices, const Triangles& triangles) {
  const auto n = static_cast<std::uint64_t>(vertices.rows());
  for (const auto& t : triangles)
    for (const std::uint32_t v : t)
      if (v >= n)
        throw std::invalid_argument("cut_discrepancy: a triangle names vertex " + std::to_string(v) +
                                    " of " + std::to_string(n));
}

// The undirected edges, each once, as adjacency rows.
Graph edge_graph(const Points& vertices, const Triangles& triangles) {
  std::unordered_map<std::uint64_t, char> seen;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a != b && seen.emplace(edge_key(a, b), 1).second) edges.emplace_back(a, b);
    }
  const std::size_t n = static_cast<std::size_t>(vertices.rows());
  Graph g;
  g.offsets.assign(n + 1, 0);
  for (const auto& [a, b] : edges) ++g.offsets[a + 1], ++g.offsets[b + 1];
  for (std::size_t i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  g.neighbour.resize(2 * edges.size());
  g.length.resize(2 * edges.size());
  std::vector<std::uint64_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const auto& [a, b] : edges) {
    const double d = (vertices.row(a) - vertices.row(b)).norm();
    g.neighbour[fill[a]] = b, g.length[fill[a]++] = d;
    g.neighbour[fill[b]] = a, g.length[fill[b]++] = d;
  }
  return g;
}

std::vector<char> cut_vertices(std::size_t n, const Triangles& triangles, const std::vector<int>& labels) {
  std::unordered_map<std::uint64_t, int> first_label;
  std::vector<char> cut(n, 0);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      if (a == b) continue;
      const auto [it, added] = first_label.emplace(edge_key(a, b), labels[f]);
      if (!added && it->second != labels[f]) cut[a] = cut[b] = 1;
    }
  return cut;
}

// Distance from every vertex to the nearest source along the edges.
std::vector<double> distances_from(const Graph& g, const std::vector<char>& source) {
  const std::size_t n = source.size();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t v = 0; v < n; ++v)
    if (source[v]) d[v] = 0, queue.emplace(0.0, static_cast<std::uint32_t>(v));
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v]) continue;
    for (std::uint64_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const double candidate = dv + g.length[e];
      const std::uint32_t w = g.neighbour[e];
      if (candidate < d[w]) d[w] = candidate, queue.emplace(candidate, w);
    }
  }
  return d;
}

double mean_over(const std::vector<char>& from, const std::vector<double>& distance) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < from.size(); ++v)
    if (from[v] && std::isfinite(distance[v])) sum += distance[v], ++count;
  return count ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double average_radius(const Points& vertices, const Triangles& triangles) {
  check(vertices, triangles);
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  double area = 0;
  std::vector<double> areas(triangles.size());
  std::vector<Eigen::RowVector3d> centres(triangles.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    const Eigen::RowVector3d a = vertices.row(t[0]), b = vertices.row(t[1]), c = vertices.row(t[2]);
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
    centres[f] = (a + b + c) / 3.0;
    centroid += areas[f] * centres[f];
    area += areas[f];
  }
  if (area > 0) {
    centroid /= area;
    double sum = 0;
    for (std::size_t f = 0; f < triangles.size(); ++f) sum += areas[f] * (centres[f] - centroid).norm();
    return sum / area;
  }
  if (vertices.rows() == 0) return 0;
  centroid = vertices.colwise().mean();
  double sum = 0;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v) sum += (vertices.row(v) - centroid).norm();
  return sum / static_cast<double>(vertices.rows());
}

double cut_discrepancy(const Points& vertices, const Triangles& triangles,
                       const std::vector<int>& truth_faces, const std::vector<int>& label_faces) {
  check(vertices, triangles);
  if (truth_faces.size() != triangles.size() || label_faces.size() != triangles.size())
    throw std::invalid_argument("cut_discrepancy: " + std::to_string(truth_faces.size()) + " and " +
                                std::to_string(label_faces.size()) + " face labels for " +
                                std::to_string(triangles.size()) + " triangles");
  const std::size_t n = static_cast<std::size_t>(vertices.rows());
  const std::vector<char> truth_cut = cut_vertices(n, triangles, truth_faces);
  const std::vector<char> label_cut = cut_vertices(n, triangles, label_faces);
  bool any_truth = false, any_label = false;
  for (std::size_t v = 0; v < n; ++v) any_truth |= truth_cut[v] != 0, any_label |= label_cut[v] != 0;
  if (!any_truth && !any_label) return 0.0;
  if (!any_truth || !any_label) return std::numeric_limits<double>::quiet_NaN();
  const Graph g = edge_graph(vertices, triangles);
  const double to_labels = mean_over(truth_cut, distances_from(g, label_cut));
  const double to_truth = mean_over(label_cut, distances_from(g, truth_cut));
  const double radius = average_radius(vertices, triangles);
  if (!(radius > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (to_labels + to_truth) / radius;
}

}  // namespace adaseg
