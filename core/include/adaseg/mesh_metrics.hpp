// The Princeton benchmark's boundary measure, which needs a mesh's edges: cut discrepancy
// (Chen, Golovinskiy & Funkhouser 2009).
#pragma once

#include "adaseg/point_cloud.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace adaseg {

using Triangles = std::vector<std::array<std::uint32_t, 3>>;

// The mesh's size for the benchmark: the mean Euclidean distance from its surface to the
// surface's centroid, both taken by area (each triangle at its centroid, weighted by its area).
// Falls back to the vertices' mean distance to their centroid when the total area is 0.
double average_radius(const Points& vertices, const Triangles& triangles);

// Cut discrepancy. Cut vertices of a labelling of the faces: both ends of every edge whose two
// (or more) faces have different labels. With d(v, C) the geodesic distance from v to the
// nearest vertex of C along the mesh's edges (Dijkstra, Euclidean edge lengths; infinity
// when none can be reached) and DCD(A => B) the mean of d(v, cuts of B) over the cut vertices
// v of A,
//     CD = (DCD(truth => labels) + DCD(labels => truth)) / average_radius.
// 0 when neither labelling has a cut; NaN (undefined) when exactly one has none.
// Vertices unreachable from the other cut set (another connected component) are left out of
// the mean; NaN if that leaves none. O(E log V).
double cut_discrepancy(const Points& vertices, const Triangles& triangles,
                       const std::vector<int>& truth_faces, const std::vector<int>& label_faces);

}  // namespace adaseg
