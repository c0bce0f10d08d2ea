// libFuzzer target for one reader, chosen at build time: ADASEG_FUZZ_PARSE is parse_ply,
// parse_pcd, parse_xyz or parse_seg, or ADASEG_FUZZ_MESH for read_mesh_with_faces (OFF, OBJ,
// STL through OpenMesh) (tests/fuzz/CMakeLists.txt builds one binary per reader).
// A reader may refuse its input only with an InputError; anything else (another exception, an
// out-of-bounds access, a huge allocation, a cloud whose columns disagree) is a bug. And what a
// point-cloud reader accepts, write_ply must write and parse_ply read back unchanged: the
// command line writes every input's properties into its output.
#include "adaseg/io/read_point_cloud.hpp"

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#if !defined(ADASEG_FUZZ_PARSE) && !defined(ADASEG_FUZZ_MESH)
#error "define ADASEG_FUZZ_PARSE as the reader to fuzz (parse_ply, parse_pcd, parse_xyz, parse_seg) or ADASEG_FUZZ_MESH"
#endif

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_read: %s\n", what);
  std::abort();
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void check(const adaseg::PointCloud& cloud) {
  const auto n = static_cast<std::size_t>(cloud.positions.rows());
  for (const auto& property : cloud.properties)
    if (property.values.size() != n) bug("a property's column length differs from the point count");

  static const std::string path = "/tmp/adaseg-fuzz-" + std::to_string(::getpid()) + ".ply";
  try {
    adaseg::write_ply(path, cloud);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_read: write_ply refused what the reader accepted: %s\n", e.what());
    std::abort();
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ::unlink(path.c_str());
  const adaseg::PointCloud back = adaseg::parse_ply(bytes, path);
  if (back.size() != cloud.size() || back.position_type != cloud.position_type ||
      back.properties.size() != cloud.properties.size())
    bug("the PLY written does not read back as the same cloud");
  for (Eigen::Index i = 0; i < cloud.positions.rows(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!same(back.positions(i, a), cloud.positions(i, a))) bug("a position changed in the round trip");
  for (std::size_t p = 0; p < cloud.properties.size(); ++p) {
    const auto& a = cloud.properties[p];
    const auto& b = back.properties[p];
    if (a.name != b.name || a.type != b.type) bug("a property's name or type changed in the round trip");
    for (std::size_t i = 0; i < n; ++i)
      if (!same(a.values[i], b.values[i])) bug("a property value changed in the round trip");
  }
}

void check(const std::vector<int>& labels) {
  if (labels.empty()) bug("read_seg returned no labels instead of refusing the file");
}

void check(const adaseg::MeshWithFaces& mesh) {
  check(mesh.vertices);
  const auto& f = mesh.faces;
  if (f.offsets.empty() || f.offsets.front() != 0 || f.offsets.back() != f.indices.size())
    bug("face offsets do not span the face indices");
  for (std::size_t k = 1; k < f.offsets.size(); ++k)
    if (f.offsets[k] < f.offsets[k - 1]) bug("face offsets decrease");
  for (std::uint32_t v : f.indices)
    if (v >= mesh.vertices.size()) bug("a face names a vertex that is not there");
}

#ifdef ADASEG_FUZZ_PARSE
// The input is the file's bytes, parsed from memory.
const std::string kName = "fuzz-input";
auto read_input(std::string_view bytes) { return adaseg::ADASEG_FUZZ_PARSE(bytes, kName); }
#else
// OpenMesh reads files, by extension: byte 0 picks .off, .obj or .stl, the rest is written to a
// temporary file of that name, removed afterwards.
const std::string kName = "/tmp/adaseg-fuzz-mesh-" + std::to_string(::getpid());
adaseg::MeshWithFaces read_input(std::string_view bytes) {
  if (bytes.empty()) throw adaseg::InputError(kName + ": no format byte");
  static const char* const extensions[] = {".off", ".obj", ".stl"};
  const std::string path = kName + extensions[static_cast<unsigned char>(bytes[0]) % 3];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data() + 1, static_cast<std::streamsize>(bytes.size() - 1));
  }
  struct Remove {
    const std::string& path;
    ~Remove() { ::unlink(path.c_str()); }
  } remove{path};
  return adaseg::read_mesh_with_faces(path);
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check(read_input(bytes));
  } catch (const adaseg::InputError& e) {
    if (std::string_view(e.what()).substr(0, kName.size()) != kName) bug("an InputError that does not name the file");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_read: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
