// Cut discrepancy and the mesh's average radius on meshes small enough to work by hand.
#include "adaseg/mesh_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace adaseg;

namespace {

// A 4 x 1 strip of unit squares in z = 0: vertex (x, y) is 2x + y, x = 0..4, y = 0..1; square x
// is the triangles (x,0)(x+1,0)(x+1,1) and (x,0)(x+1,1)(x,1) (faces 2x and 2x + 1).
struct Strip {
  Points vertices;
  Triangles triangles;
  Strip() : vertices(10, 3) {
    for (int x = 0; x <= 4; ++x)
      for (int y = 0; y <= 1; ++y) vertices.row(2 * x + y) << x, y, 0;
    for (std::uint32_t x = 0; x < 4; ++x) {
      triangles.push_back({2 * x, 2 * x + 2, 2 * x + 3});
      triangles.push_back({2 * x, 2 * x + 3, 2 * x + 1});
    }
  }
  // Label 0 on squares left of `cut`, 1 on the others.
  std::vector<int> split_at(int cut) const {
    std::vector<int> labels;
    for (int x = 0; x < 4; ++x) labels.push_back(x < cut ? 0 : 1), labels.push_back(x < cut ? 0 : 1);
    return labels;
  }
};

}  // namespace

TEST(AverageRadius, HandMade) {
  // A 2 x 2 square as two triangles: centres (4/3, 2/3) and (2/3, 4/3), equal areas, so the
  // centroid is (1, 1) and each centre is sqrt(1/9 + 1/9) = sqrt(2)/3 from it.
  Points v(4, 3);
  v << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0;
  EXPECT_NEAR(average_radius(v, {{0, 1, 2}, {0, 2, 3}}), std::sqrt(2.0) / 3, 1e-15);
  EXPECT_NEAR(average_radius(v, {{0, 1, 2}}), 0.0, 1e-15);  // one triangle: its own centre
}

TEST(CutDiscrepancy, HandMade) {
  const Strip s;
  const double radius = average_radius(s.vertices, s.triangles);
  // Truth cut along x = 2 (vertices 4, 5), labels along x = 3 (vertices 6, 7). Each cut vertex
  // is one unit edge from the other cut (4-6 and 5-7; the diagonal 4-7 is sqrt 2): both mean
  // distances are 1, so CD = (1 + 1) / radius.
  EXPECT_NEAR(cut_discrepancy(s.vertices, s.triangles, s.split_at(2), s.split_at(3)), 2 / radius, 1e-12);
  // Cuts at x = 1 and x = 3: 2 apart each way.
  EXPECT_NEAR(cut_discrepancy(s.vertices, s.triangles, s.split_at(1), s.split_at(3)), 4 / radius, 1e-12);
  // Truth cut at x = 2; labels cut at x = 1 and x = 3 (three labels). Truth's cut vertices are
  // 1 from either: 1. The labels' four cut vertices are each 1 from truth's: 1. CD = 2 / radius.
  std::vector<int> three = s.split_at(1);
  for (int f = 6; f < 8; ++f) three[static_cast<std::size_t>(f)] = 2;
  EXPECT_NEAR(cut_discrepancy(s.vertices, s.triangles, s.split_at(2), three), 2 / radius, 1e-12);
  // The same segmentation, whatever its label values: 0.
  std::vector<int> renamed = s.split_at(2);
  for (auto& l : renamed) l = 7 - l;
  EXPECT_EQ(cut_discrepancy(s.vertices, s.triangles, s.split_at(2), renamed), 0.0);
  // No cut in either: 0; in one only: undefined.
  EXPECT_EQ(cut_discrepancy(s.vertices, s.triangles, s.split_at(0), s.split_at(4)), 0.0);
  EXPECT_TRUE(std::isnan(cut_discrepancy(s.vertices, s.triangles, s.split_at(0), s.split_at(2))));
  // Symmetric.
  EXPECT_DOUBLE_EQ(cut_discrepancy(s.vertices, s.triangles, three, s.split_at(2)),
                   cut_discrepancy(s.vertices, s.triangles, s.split_at(2), three));
}

TEST(CutDiscrepancy, Refusals) {
  const Strip s;
  EXPECT_THROW(cut_discrepancy(s.vertices, s.triangles, {0, 1}, s.split_at(2)), std::invalid_argument);
  Triangles bad = s.triangles;
  bad[0][0] = 99;
  EXPECT_THROW(cut_discrepancy(s.vertices, bad, s.split_at(2), s.split_at(3)), std::invalid_argument);
}
