// Reading and writing point clouds. Every reader refuses bad input with an InputError whose
// message names the file and, where it applies, the line or the point; nothing is written on
// failure, and writers never leave a half-written file (they write a temporary and rename).
#pragma once

#include "adaseg/point_cloud.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>
#include <string>
#include <string_view>

namespace adaseg {

// Bad or unreadable input: the message says which file and what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads by extension (case-insensitive): .ply (ASCII, binary little/big endian; the vertex
// element; extra vertex properties kept), .pcd (ASCII, binary), .xyz/.txt/.csv (3 or more
// numeric columns; the extra columns kept as properties), .off/.obj/.stl (through OpenMesh:
// the mesh's vertices are the points). Non-finite coordinates are kept as read.
PointCloud read_point_cloud(const std::string& path);

// The readers behind read_point_cloud, one per format, for callers that know the format
// whatever the file is called. Same error policy as read_point_cloud.
PointCloud read_ply(const std::string& path);
PointCloud read_pcd(const std::string& path);
// Delimited text (.xyz, .txt, .csv): whitespace- or comma-separated columns, '#' comments.
PointCloud read_xyz(const std::string& path);
PointCloud read_off(const std::string& path);
PointCloud read_obj(const std::string& path);
PointCloud read_stl(const std::string& path);

// The same readers over bytes already in memory (a download, an archive member, a fuzzer's
// input): `name` stands for the file in the error messages. The bytes need not end in a NUL.
PointCloud parse_ply(std::string_view bytes, const std::string& name);
PointCloud parse_pcd(std::string_view bytes, const std::string& name);
PointCloud parse_xyz(std::string_view bytes, const std::string& name);

// A Princeton Segmentation Benchmark .seg file: one integer label per line, one line per face
// of the mesh, in face order; blank lines are skipped. An InputError names the line of
// anything that is not a 32-bit integer.
std::vector<int> read_seg(const std::string& path);
std::vector<int> parse_seg(std::string_view bytes, const std::string& name);

// A mesh's faces as compressed rows: face f has the vertices indices[offsets[f]..offsets[f+1]),
// in the file's face order (OpenMesh is handed them as read; no topology is built).
struct MeshFaces {
  std::vector<std::uint64_t> offsets;  // size faces + 1
  std::vector<std::uint32_t> indices;
  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};
struct MeshWithFaces {
  PointCloud vertices;
  MeshFaces faces;
};
// A mesh's vertices (as read_point_cloud reads them) and its faces, in file order, by
// extension: .off, .obj, .stl (STL's repeated corners merged, as read_stl does).
MeshWithFaces read_mesh_with_faces(const std::string& path);

enum class PlyEncoding { BinaryLittleEndian, Ascii };

// Writes positions with cloud.position_type and every property with its own type, atomically.
void write_ply(const std::string& path, const PointCloud& cloud,
               PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

namespace detail {
// Shared by the readers; not part of the stable interface.
// The whole file; throws InputError (naming the path) if it is missing, unreadable or empty.
std::string read_file_contents(const std::string& path);
// Parses the whole of token as a number, independent of the locale: decimal or exponent
// notation, an optional sign, nan and inf. False if anything is left over or it is empty.
bool parse_double(std::string_view token, double& value);
}  // namespace detail

}  // namespace adaseg
