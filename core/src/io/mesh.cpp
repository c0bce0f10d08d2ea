// Mesh files (.off, .obj, .stl) read through OpenMesh; the mesh's vertices become the points.
//
// OpenMesh's readers report little (a bool) and some of them misread or even loop forever on
// malformed text, so every file is first checked here, line by line, and only a file that is
// well formed in the way OpenMesh reads it is handed over. The check gives the line-numbered
// errors; OpenMesh gives the vertices.
#include "adaseg/io/read_point_cloud.hpp"

#include "text.hpp"

// OpenMesh's VectorT leaves its elements uninitialised by design, which GCC reports where its
// property arrays are instantiated here; the vertices read are all set, so this is noise.
#if !defined(__clang__)  // clang has no such warning
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// MeshIO.hh registers OpenMesh's reader modules in this translation unit.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace adaseg {

using namespace io_text;

namespace {

// ----------------------------------------------------------------------------- OpenMesh side

struct MeshTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

// Takes the vertices as the reader gives them and ignores the faces: no topology is built, so
// OpenMesh neither spends time on it nor duplicates the vertices of non-manifold faces (which
// ImporterT does, and which would add points that are not in the file).
// With keep_faces, the faces' vertex indices are recorded as read, in file order.
class VertexImporter : public OpenMesh::IO::ImporterT<Mesh> {
 public:
  explicit VertexImporter(Mesh& mesh, MeshFaces* keep_faces = nullptr)
      : OpenMesh::IO::ImporterT<Mesh>(mesh), mesh_(mesh), keep_(keep_faces) {}
  OpenMesh::FaceHandle add_face(const VHandles& vertices) override {
    ++faces_;
    if (keep_) {
      for (const auto& v : vertices) keep_->indices.push_back(static_cast<std::uint32_t>(v.idx()));
      keep_->offsets.push_back(keep_->indices.size());
    }
    return OpenMesh::FaceHandle();
  }
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                          const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                          const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(OpenMesh::FaceHandle, int) override {}
  // No face is made, so no face colour is kept (ImporterT would index the mesh's face
  // colours with the invalid handle add_face returns).
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
  // OpenMesh's float-to-byte colour cast is undefined outside [0, 1] (UBSan, found by
  // fuzzing: a COFF colour it took for a float, 25 becoming 6375.5): clamped here, NaN as 0.
  using OpenMesh::IO::ImporterT<Mesh>::set_color;
  void set_color(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& c) override { set_unit_colour(v, c[0], c[1], c[2]); }
  void set_color(OpenMesh::VertexHandle v, const OpenMesh::Vec4f& c) override { set_unit_colour(v, c[0], c[1], c[2]); }
  std::size_t faces() const { return faces_; }

 private:
  void set_unit_colour(OpenMesh::VertexHandle v, float r, float g, float b) {
    auto byte = [](float x) {
      return static_cast<unsigned char>((x > 0 ? (x < 1 ? x : 1) : 0) * 255.0f + 0.5f);
    };
    if (mesh_.has_vertex_colors()) mesh_.set_color(v, Mesh::Color(byte(r), byte(g), byte(b)));
  }
  Mesh& mesh_;
  MeshFaces* keep_;
  std::size_t faces_ = 0;
};

// Mutes OpenMesh's own logging for the duration of a read; the errors are ours to report.
class QuietOpenMesh {
 public:
  QuietOpenMesh()
      : err_(omerr().is_enabled()), log_(omlog().is_enabled()), out_(omout().is_enabled()) {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    if (err_) omerr().enable();
    if (log_) omlog().enable();
    if (out_) omout().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool err_, log_, out_;
};

// Reads the file with OpenMesh. expected_vertices < 0: not known in advance.
PointCloud import_vertices(const std::string& path, const char* format,
                           long long expected_vertices, bool with_colours,
                           MeshFaces* faces = nullptr) {
  Mesh mesh;
  OpenMesh::IO::Options options;
  if (with_colours) {
    mesh.request_vertex_colors();
    options += OpenMesh::IO::Options::VertexColor;
  }
  VertexImporter importer(mesh, faces);
  bool ok = false;
  {
    QuietOpenMesh quiet;
    try {
      ok = OpenMesh::IO::IOManager().read(path, importer, options);
    } catch (const std::exception& e) {
      throw InputError(path + ": OpenMesh failed reading it as " + format + ": " + e.what());
    }
  }
  if (!ok) throw InputError(path + ": OpenMesh could not read it as " + format);
  const std::size_t n = mesh.n_vertices();
  if (expected_vertices >= 0 && n != static_cast<std::size_t>(expected_vertices))
    throw InputError(path + ": OpenMesh read " + std::to_string(n) + " vertices where the file has " +
                     std::to_string(expected_vertices));
  if (n == 0) throw InputError(path + ": the " + std::string(format) + " file has no vertices");

  PointCloud cloud;
  cloud.position_type = ScalarType::Float32;  // OpenMesh's readers parse single precision
  cloud.positions.resize(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = mesh.point(OpenMesh::VertexHandle(static_cast<int>(i)));
    for (int a = 0; a < 3; ++a) cloud.positions(static_cast<Eigen::Index>(i), a) = p[a];
  }
  if (with_colours && options.vertex_has_color()) {
    std::vector<double> channel[3];
    for (auto& c : channel) c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& colour = mesh.color(OpenMesh::VertexHandle(static_cast<int>(i)));
      for (int c = 0; c < 3; ++c) channel[c][i] = colour[c];
    }
    cloud.set_property("red", ScalarType::UInt8, std::move(channel[0]));
    cloud.set_property("green", ScalarType::UInt8, std::move(channel[1]));
    cloud.set_property("blue", ScalarType::UInt8, std::move(channel[2]));
  }
  return cloud;
}

// ----------------------------------------------------------------------------- text checks

void require_text(const std::string& path, std::string_view text, const char* format) {
  std::size_t bad = 0;
  if (!looks_like_text(text, bad)) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(bad), '\n');
    throw line_error(path, line, std::string("binary data; not an ASCII ") + format + " file");
  }
}

// ----------------------------------------------------------------------------- OFF

struct OffHeader {
  bool colours = false;
  bool normals = false;
  bool texcoords = false;
};

// Checks an ASCII OFF file the way OpenMesh reads it; returns the vertex count.
std::uint64_t check_off(const std::string& path, std::string_view text, OffHeader& header) {
  auto fail = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };
  Lines lines(text);
  std::string_view line;
  lines.next(line);
  const auto first = split(line);
  std::string_view magic = first.empty() ? std::string_view() : first[0];
  std::string_view rest = magic;
  if (rest.substr(0, 2) == "ST") header.texcoords = true, rest.remove_prefix(2);
  if (rest.substr(0, 1) == "C") header.colours = true, rest.remove_prefix(1);
  if (rest.substr(0, 1) == "N") header.normals = true, rest.remove_prefix(1);
  if (rest.substr(0, 1) == "4" || rest.substr(0, 1) == "n")
    throw fail(1, "4-D and n-D OFF files are not supported");
  if (rest != "OFF")
    throw InputError(path + ": not an OFF file (the first line is " + quoted(line) +
                     ", not 'OFF')");
  if (first.size() > 1 && first[1] == "BINARY")
    throw fail(1, "binary OFF is not supported; save it as ASCII OFF or PLY");
  if (first.size() > 1)
    throw fail(1, "text after " + std::string(magic) +
                      " (the counts must be on a line of their own, which is what OpenMesh reads)");
  require_text(path, text, "OFF");

  auto no_comment = [&](std::string_view l) {
    if (trim(l).front() == '#')
      throw fail(lines.number(), "comment lines inside the OFF data are not supported");
  };
  if (!lines.next_nonblank(line)) throw InputError(path + ": the OFF file has no counts line");
  no_comment(line);
  const auto counts = split(line);
  std::uint64_t n_vertices = 0, n_faces = 0, n_edges = 0;
  if (counts.size() != 3 || !parse_integer(counts[0], n_vertices) ||
      !parse_integer(counts[1], n_faces) || !parse_integer(counts[2], n_edges))
    throw fail(lines.number(), "expected the counts 'vertices faces edges', found " + quoted(line));
  const std::size_t counts_line = lines.number();
  // OpenMesh counts in unsigned int and reserves memory for the declared counts: it is only
  // given a file whose rows have all been checked here.
  if (n_vertices > 0x7fffffffULL || n_faces > 0x7fffffffULL)
    throw fail(counts_line, "the header declares " + std::to_string(n_vertices) + " vertices and " +
                                std::to_string(n_faces) + " faces, more than OpenMesh can hold");

  // The tokens of row `row` (from 0) of the `declared` vertices or faces.
  auto next_row = [&](std::uint64_t declared, const char* what, std::uint64_t row) {
    if (!lines.next_nonblank(line))
      throw truncated_error(path, declared, what, row, lines.number());
    no_comment(line);
    return split(line);
  };

  const std::size_t minimum = 3 + (header.normals ? 3 : 0) + (header.texcoords ? 2 : 0);
  for (std::uint64_t i = 0; i < n_vertices; ++i) {
    const auto tokens = next_row(n_vertices, "vertices", i);
    if (tokens.size() < minimum)
      throw fail(lines.number(), "vertex " + std::to_string(i) + ": " +
                                     std::to_string(tokens.size()) + " values, expected at least " +
                                     std::to_string(minimum));
    for (std::size_t t = 0; t < tokens.size(); ++t)
      if (!is_number(tokens[t]))
        throw fail(lines.number(), "vertex " + std::to_string(i) + ": " + quoted(tokens[t]) +
                                       " is not a number");
  }
  for (std::uint64_t f = 0; f < n_faces; ++f) {
    const auto tokens = next_row(n_faces, "faces", f);
    std::uint64_t corners = 0;
    if (!parse_integer(tokens[0], corners))
      throw fail(lines.number(), "face " + std::to_string(f) + ": " + quoted(tokens[0]) +
                                     " is not a vertex count");
    if (tokens.size() < 1 + corners)
      throw fail(lines.number(), "face " + std::to_string(f) + ": " + std::to_string(corners) +
                                     " vertices declared, " + std::to_string(tokens.size() - 1) +
                                     " given");
    for (std::size_t t = 1; t <= corners; ++t) {
      std::uint64_t index = 0;
      if (!parse_integer(tokens[t], index) || index >= n_vertices)
        throw fail(lines.number(), "face " + std::to_string(f) + ": " + quoted(tokens[t]) +
                                       " is not a vertex index below " + std::to_string(n_vertices));
    }
    // OpenMesh reads the faces as one stream of numbers, so a value after a face's indices
    // (a face colour, say) would be taken for the next face's vertex count: found by fuzzing,
    // "3 0 1 2 400000000" made it read 400 million indices (1.6 GB).
    if (tokens.size() > 1 + corners)
      throw fail(lines.number(), "face " + std::to_string(f) + ": values after its " +
                                     std::to_string(corners) + " vertex indices (a face colour?) are not "
                                     "supported: OpenMesh would read them as the next face; remove them, "
                                     "or save the mesh as PLY");
  }
  if (lines.next_nonblank(line))
    throw fail(lines.number(), "more data than the header's " + std::to_string(n_vertices) +
                                   " vertices and " + std::to_string(n_faces) + " faces");
  return n_vertices;
}

// ----------------------------------------------------------------------------- OBJ

// Checks the 'v' and 'f' lines of an OBJ file; returns the vertex count.
std::uint64_t check_obj(const std::string& path, std::string_view text) {
  require_text(path, text, "OBJ");
  auto fail = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };
  Lines lines(text);
  std::string_view line;
  std::uint64_t vertices = 0;
  while (lines.next(line)) {
    const auto tokens = split(line);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    if (key == "v" || key == "vn" || key == "vt") {
      const std::size_t need = key == "vt" ? 1 : 3;
      if (tokens.size() - 1 < need)
        throw fail(lines.number(), "'" + std::string(key) + "' with " +
                                       std::to_string(tokens.size() - 1) + " values, expected " +
                                       std::to_string(need) + " or more");
      for (std::size_t t = 1; t < tokens.size(); ++t) {
        double v;
        if (!detail::parse_double(tokens[t], v))
          throw fail(lines.number(), quoted(tokens[t]) + " is not a number");
        if (key == "v" && t <= 3 && std::isnan(v))
          throw fail(lines.number(), "vertex " + std::to_string(vertices) + " has a NaN coordinate");
      }
      if (key == "v") ++vertices;
    } else if (key == "f" || key == "l" || key == "p") {
      if (tokens.size() < 2) throw fail(lines.number(), "'" + std::string(key) + "' without vertices");
      for (std::size_t t = 1; t < tokens.size(); ++t) {
        const auto slash = tokens[t].find('/');
        long long index = 0;
        if (!parse_integer(tokens[t].substr(0, slash), index) || index == 0 ||
            (index > 0 && static_cast<std::uint64_t>(index) > vertices) ||
            (index < 0 && static_cast<std::uint64_t>(-index) > vertices))
          throw fail(lines.number(), quoted(tokens[t]) + " does not refer to one of the " +
                                         std::to_string(vertices) + " vertices so far");
      }
    }
    // Other statements (o, g, s, usemtl, mtllib, ...) do not concern the points.
  }
  if (vertices == 0) throw InputError(path + ": no vertices ('v' lines); not an OBJ point set");
  return vertices;
}

// ----------------------------------------------------------------------------- STL

std::uint32_t little_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

float little_float(const unsigned char* p) {
  const std::uint32_t bits = little_u32(p);
  float value;
  std::memcpy(&value, &bits, 4);
  return value;
}

void check_binary_stl(const std::string& path, std::string_view text) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  if (text.size() < 84)
    throw InputError(path + ": not an STL file: " + std::to_string(text.size()) +
                     " bytes, too short for a binary STL (84-byte header) and not ASCII "
                     "('solid ...')");
  const std::uint64_t triangles = little_u32(bytes + 80);
  const std::uint64_t expected = 84 + 50 * triangles;
  if (expected > text.size())
    throw InputError(path + ": truncated binary STL: the header declares " +
                     std::to_string(triangles) + " triangles (" + std::to_string(expected) +
                     " bytes) but the file has " + std::to_string(text.size()) +
                     " bytes; triangle " + std::to_string((text.size() - 84) / 50) +
                     " is incomplete");
  if (expected < text.size())
    throw InputError(path + ": binary STL size does not match its triangle count: the header "
                     "declares " + std::to_string(triangles) + " triangles (" +
                     std::to_string(expected) + " bytes) but the file has " +
                     std::to_string(text.size()) + " bytes");
  if (triangles == 0) throw InputError(path + ": the STL file has no triangles");
  for (std::uint64_t t = 0; t < triangles; ++t)
    for (int k = 3; k < 12; ++k)
      if (std::isnan(little_float(bytes + 84 + 50 * t + 4 * k)))
        throw InputError(path + ": triangle " + std::to_string(t) + " has a NaN coordinate");
}

void check_ascii_stl(const std::string& path, std::string_view text) {
  auto fail = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };
  Lines lines(text);
  std::string_view line;
  enum class State { Outside, InSolid, InFacet, InLoop, LoopDone };
  State state = State::Outside;
  std::size_t vertices_in_loop = 0, facets = 0;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    const auto tokens = split(line);
    if (tokens.empty()) {
      // OpenMesh takes the three lines after "outer loop" as the vertices, blank or not.
      if (state == State::InLoop) throw fail(n, "blank line inside a facet's loop");
      continue;
    }
    const std::string_view key = tokens[0];
    // OpenMesh starts a triangle at any line containing "outer".
    const bool mentions_outer = line.find("outer") != std::string_view::npos ||
                                line.find("OUTER") != std::string_view::npos;
    if (mentions_outer && key != "outer")
      throw fail(n, "'outer' outside an 'outer loop' line is not supported (OpenMesh would "
                    "take the line for the start of a facet)");
    if (key == "solid") {
      if (state != State::Outside) throw fail(n, "'solid' inside a solid");
      state = State::InSolid;
    } else if (key == "facet") {
      if (state != State::InSolid) throw fail(n, "'facet' outside a solid or inside a facet");
      if (tokens.size() != 5 || tokens[1] != "normal" || !is_number(tokens[2]) ||
          !is_number(tokens[3]) || !is_number(tokens[4]))
        throw fail(n, "expected 'facet normal <nx> <ny> <nz>'");
      state = State::InFacet;
    } else if (key == "outer") {
      if (state != State::InFacet || tokens.size() != 2 || tokens[1] != "loop")
        throw fail(n, "expected 'outer loop' after 'facet normal'");
      state = State::InLoop;
      vertices_in_loop = 0;
    } else if (key == "vertex") {
      if (state != State::InLoop) throw fail(n, "'vertex' outside an 'outer loop'");
      if (tokens.size() != 4) throw fail(n, "expected 'vertex <x> <y> <z>'");
      for (int t = 1; t <= 3; ++t) {
        double v;
        if (!detail::parse_double(tokens[t], v))
          throw fail(n, quoted(tokens[t]) + " is not a number");
        if (std::isnan(v)) throw fail(n, "NaN coordinate");
      }
      if (++vertices_in_loop == 3) state = State::LoopDone;
    } else if (key == "endloop") {
      if (state != State::LoopDone)
        throw fail(n, state == State::InLoop ? "a loop with fewer than 3 vertices"
                                             : "'endloop' outside a loop");
      state = State::InFacet;
    } else if (key == "endfacet") {
      if (state != State::InFacet || vertices_in_loop != 3)
        throw fail(n, "'endfacet' without a complete loop");
      ++facets;
      state = State::InSolid;
      vertices_in_loop = 0;
    } else if (key == "endsolid") {
      if (state != State::InSolid) throw fail(n, "'endsolid' inside a facet");
      state = State::Outside;
    } else {
      throw fail(n, "unexpected " + quoted(line) + " in an ASCII STL file");
    }
  }
  if (state != State::Outside)
    throw InputError(path + ": truncated ASCII STL: the file ends at line " +
                     std::to_string(lines.number()) + " inside " +
                     (state == State::InSolid ? std::string("the solid (no 'endsolid')")
                                              : "facet " + std::to_string(facets)));
  if (facets == 0) throw InputError(path + ": the STL file has no facets");
}

bool starts_with_solid(std::string_view text) {
  const auto t = trim(text.substr(0, 512));
  return t.substr(0, 5) == "solid" && (t.size() == 5 || is_blank(t[5]) || t[5] == '\n');
}

}  // namespace

namespace {

PointCloud read_off_faces(const std::string& path, MeshFaces* faces) {
  const std::string text = detail::read_file_contents(path);
  OffHeader header;
  const std::uint64_t vertices = check_off(path, text, header);
  return import_vertices(path, "OFF", static_cast<long long>(vertices), header.colours, faces);
}

PointCloud read_obj_faces(const std::string& path, MeshFaces* faces) {
  const std::string text = detail::read_file_contents(path);
  const std::uint64_t vertices = check_obj(path, text);
  return import_vertices(path, "OBJ", static_cast<long long>(vertices), false, faces);
}

PointCloud read_stl_faces(const std::string& path, MeshFaces* faces) {
  const std::string text = detail::read_file_contents(path);
  // OpenMesh's rule: binary when the size is exactly what the triangle count says.
  bool binary = false;
  if (text.size() >= 84) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
    binary = 84 + 50 * static_cast<std::uint64_t>(little_u32(bytes + 80)) == text.size();
  }
  std::size_t bad = 0;
  if (!binary && starts_with_solid(text) && looks_like_text(text, bad))
    check_ascii_stl(path, text);
  else
    check_binary_stl(path, text);
  // STL repeats shared vertices; OpenMesh merges equal ones, so the count is not known here.
  return import_vertices(path, "STL", -1, false, faces);
}

}  // namespace

PointCloud read_off(const std::string& path) { return read_off_faces(path, nullptr); }
PointCloud read_obj(const std::string& path) { return read_obj_faces(path, nullptr); }
PointCloud read_stl(const std::string& path) { return read_stl_faces(path, nullptr); }

MeshWithFaces read_mesh_with_faces(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  MeshWithFaces mesh;
  mesh.faces.offsets.assign(1, 0);
  if (extension == ".off") mesh.vertices = read_off_faces(path, &mesh.faces);
  else if (extension == ".obj") mesh.vertices = read_obj_faces(path, &mesh.faces);
  else if (extension == ".stl") mesh.vertices = read_stl_faces(path, &mesh.faces);
  else throw InputError(path + ": faces are read from .off, .obj and .stl files, not '" + extension + "'");
  const std::size_t n = mesh.vertices.size();
  for (const std::uint32_t v : mesh.faces.indices)
    if (v >= n) throw InputError(path + ": a face names vertex " + std::to_string(v) + " of " + std::to_string(n));
  return mesh;
}

}  // namespace adaseg
