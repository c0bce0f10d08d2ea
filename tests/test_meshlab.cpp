// The MeshLab filter inside the real, headless meshlabserver (Debian 12's MeshLab 2020.09):
// a private prefix (tests/meshlab/make-prefix) loads the plugin from the build tree; the
// labels it stores in per-vertex quality must equal the command line's labels on the same
// file, each face must carry its vertices' majority label and its colour, and a layer
// without vertices (or a sigma the core refuses) must give the filter's message, not a crash.
// Every test is skipped, saying why, when the plugin was not built or MeshLab/Xvfb is absent.
#include "adaseg/colours.hpp"
#include "adaseg/io/read_point_cloud.hpp"

#include "test_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using testing::HasSubstr;

namespace {

const std::string kPlugin = ADASEG_MESHLAB_PLUGIN;  // empty when not built
const std::string kSkipReason = ADASEG_MESHLAB_SKIP_REASON;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Why the tests cannot run here, or empty.
std::string missing() {
  if (kPlugin.empty()) return "MeshLab plugin not built: " + kSkipReason;
  if (!fs::exists("/usr/bin/meshlabserver")) return "meshlabserver not installed (apt-get install meshlab)";
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
    return "xvfb-run not installed (apt-get install xvfb xauth)";
  return "";
}

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(ADASEG_TEST_TMP) / "meshlab" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Process {
  int status;  // raw wait status
  std::string output;
  bool exited() const { return WIFEXITED(status); }
  int code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
};

Process run(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " >" + quoted(log) + " 2>&1").c_str());
  return {status, adaseg_test::read_bytes(log)};
}

// The prefix is made once for the whole suite.
fs::path prefix() {
  static const fs::path p = [] {
    const fs::path d = fs::path(ADASEG_TEST_TMP) / "meshlab-prefix";
    const std::string cmd = quoted(ADASEG_MESHLAB_TOOLS "/make-prefix") + " " + quoted(d) + " " + quoted(kPlugin);
    if (std::system(cmd.c_str()) != 0) ADD_FAILURE() << "make-prefix failed: " << cmd;
    return d;
  }();
  return p;
}

// A filter script with every parameter of the filter at its default, in declaration order
// (meshlabserver asserts otherwise).
void write_script(const fs::path& path, double sigma = 0.005) {
  auto e = [](const char* name, int value, std::vector<const char*> values) {
    std::ostringstream s;
    s << "  <Param type=\"RichEnum\" name=\"" << name << "\" value=\"" << value
      << "\" enum_cardinality=\"" << values.size() << "\"";
    for (std::size_t i = 0; i < values.size(); ++i) s << " enum_val" << i << "=\"" << values[i] << "\"";
    s << "/>\n";
    return s.str();
  };
  std::ofstream out(path);
  out << "<!DOCTYPE FilterScript>\n<FilterScript>\n <filter name=\"Self-Adaptive Segmentation\">\n"
      << "  <Param type=\"RichDynamicFloat\" name=\"sigma\" value=\"" << sigma << "\" min=\"0\" max=\"1\"/>\n"
      << e("normals", 0, {"pca", "robust", "ceres"}) << e("relocation", 1, {"off", "on"})
      << e("curvature_gain", 0, {"one", "printed"}) << e("connectivity", 0, {"mutual", "own"})
      << e("reference", 0, {"current", "segment"})
      << e("small_segments", 0, {"merge", "unassign", "keep"})
      << "  <Param type=\"RichFloat\" name=\"min_segment_neighbourhoods\" value=\"2\"/>\n"
      << " </filter>\n</FilterScript>\n";
}

Process meshlabserver(const fs::path& in, const fs::path& out, const fs::path& script, const fs::path& log) {
  return run("xvfb-run -a -s '-screen 0 640x480x24' " + quoted(prefix() / "bin/meshlabserver") + " -i " +
                 quoted(in) + " -o " + quoted(out) + " -m vc vq -s " + quoted(script),
             log);
}

// meshlabserver's labels (vertex quality) against the command line's (int label), matched by
// position. Found with these files: MeshLab 2020.09 keeps the vertex order of PLY and OFF
// files (no merging or reordering on load, none on save), so the match is also by index; the
// position match is kept so that a different loader would still be compared fairly.
void expect_same_labels(const fs::path& input, const fs::path& d, fs::path script = {}) {
  if (script.empty()) write_script(script = d / "script.mlx");
  const Process ml = meshlabserver(input, d / "meshlab.ply", script, d / "meshlab.log");
  ASSERT_EQ(ml.code(), 0) << ml.output;
  EXPECT_THAT(ml.output, HasSubstr("segments")) << "the filter's log should name the segment count";
  const Process cli = run(quoted(ADASEG_CLI) + " segment " + quoted(input) + " -o " + quoted(d / "cli.ply") +
                          " --quiet",
                      d / "cli.log");
  ASSERT_EQ(cli.code(), 0) << cli.output;

  const adaseg::PointCloud a = adaseg::read_point_cloud(d / "meshlab.ply");
  const adaseg::PointCloud b = adaseg::read_point_cloud(d / "cli.ply");
  const adaseg::PointProperty* quality = a.find_property("quality");
  const adaseg::PointProperty* label = b.find_property("label");
  ASSERT_NE(quality, nullptr) << "meshlabserver's output has no vertex quality";
  ASSERT_NE(label, nullptr);
  ASSERT_EQ(a.positions.rows(), b.positions.rows());

  std::map<std::array<double, 3>, int> by_position;
  for (Eigen::Index i = 0; i < b.positions.rows(); ++i)
    by_position[{b.positions(i, 0), b.positions(i, 1), b.positions(i, 2)}] = static_cast<int>(label->values[i]);
  std::size_t same_order = 0, mismatches = 0, segments = 0;
  for (Eigen::Index i = 0; i < a.positions.rows(); ++i) {
    const auto it = by_position.find({a.positions(i, 0), a.positions(i, 1), a.positions(i, 2)});
    ASSERT_NE(it, by_position.end()) << "meshlabserver's vertex " << i << " is not in the input";
    const int q = static_cast<int>(quality->values[i]);
    if (q != it->second) ++mismatches;
    if (it->second == static_cast<int>(label->values[i])) ++same_order;
    segments = std::max<std::size_t>(segments, static_cast<std::size_t>(q + 1));
  }
  EXPECT_EQ(mismatches, 0u) << "of " << a.positions.rows() << " vertices";
  EXPECT_GT(segments, 1u);
  testing::Test::RecordProperty("vertices_in_same_order", std::to_string(same_order));
}

// The faces of a binary little-endian PLY as VCG writes it with -m fc fq: per face a vertex
// index list (uchar count, int indices), then red, green, blue, alpha (uchar) and quality
// (float). Only that layout is read; anything else fails the test.
struct Face {
  std::vector<int> vertices;
  std::array<int, 3> rgb;
  float quality;
};
std::vector<Face> read_vcg_ply_faces(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  std::size_t vertices = 0, faces = 0, vertex_bytes = 0;
  std::vector<std::string> face_props;
  bool in_face = false;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream l(line);
    std::string word, type;
    l >> word;
    if (word == "element") {
      std::string name;
      std::size_t n;
      l >> name >> n;
      in_face = name == "face";
      (in_face ? faces : vertices) = n;
    } else if (word == "property") {
      l >> type;
      if (in_face) {
        std::string rest, name;
        std::getline(l, rest);
        face_props.push_back(type + rest);
      } else {
        vertex_bytes += type == "float" || type == "int" ? 4 : type == "double" ? 8 : 1;
      }
    }
  }
  const std::vector<std::string> expected = {"list uchar int vertex_indices", "uchar red", "uchar green",
                                             "uchar blue", "uchar alpha", "float quality"};
  if (face_props != expected) {
    ADD_FAILURE() << path << ": unexpected face properties";
    return {};
  }
  in.seekg(static_cast<std::streamoff>(vertices * vertex_bytes), std::ios::cur);
  std::vector<Face> out(faces);
  for (Face& f : out) {
    std::uint8_t n = 0, c[4];
    in.read(reinterpret_cast<char*>(&n), 1);
    f.vertices.resize(n);
    in.read(reinterpret_cast<char*>(f.vertices.data()), 4 * n);
    in.read(reinterpret_cast<char*>(c), 4);
    in.read(reinterpret_cast<char*>(&f.quality), 4);
    f.rgb = {c[0], c[1], c[2]};
  }
  if (!in) ADD_FAILURE() << path << ": truncated";
  return out;
}

// Each face's label (face quality) is the one most of its vertices carry (unassigned
// vertices do not vote; a tie goes to the smaller label; -1 without votes), and its colour is
// that label's colour.
void expect_face_labels(const fs::path& mesh, const fs::path& d) {
  const fs::path out = d / "faces.ply";
  const Process ml = run("xvfb-run -a -s '-screen 0 640x480x24' " + quoted(prefix() / "bin/meshlabserver") + " -i " +
                             quoted(mesh) + " -o " + quoted(out) + " -m vc vq fc fq -s " + quoted(d / "script.mlx"),
                         d / "faces.log");
  ASSERT_EQ(ml.code(), 0) << ml.output;
  const adaseg::PointCloud cloud = adaseg::read_point_cloud(out);
  const adaseg::PointProperty* quality = cloud.find_property("quality");
  ASSERT_NE(quality, nullptr);
  const std::vector<Face> faces = read_vcg_ply_faces(out);
  ASSERT_FALSE(faces.empty());
  std::size_t wrong = 0;
  std::map<int, std::size_t> face_segments;
  for (const Face& f : faces) {
    ++face_segments[static_cast<int>(f.quality)];
    std::map<int, int> votes;
    for (int v : f.vertices)
      if (const int l = static_cast<int>(quality->values.at(static_cast<std::size_t>(v))); l >= 0) ++votes[l];
    int expected = -1, best = 0;
    for (const auto& [label, n] : votes)
      if (n > best) expected = label, best = n;
    const adaseg::Rgb c = adaseg::segment_colour(expected);
    if (static_cast<int>(f.quality) != expected || f.rgb != std::array<int, 3>{c[0], c[1], c[2]}) ++wrong;
  }
  EXPECT_EQ(wrong, 0u) << "of " << faces.size() << " faces";
  EXPECT_GT(face_segments.size(), 1u) << "every face has the same label";
}

// A closed box surface on an n x n x n lattice, each lattice point once, as an OFF mesh.
void write_box_off(const fs::path& path, int n) {
  std::map<std::array<int, 3>, int> index;
  std::vector<std::array<int, 3>> points;
  auto vertex = [&](int i, int j, int k) {
    auto [it, added] = index.try_emplace({i, j, k}, static_cast<int>(points.size()));
    if (added) points.push_back({i, j, k});
    return it->second;
  };
  std::vector<std::array<int, 3>> faces;
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {0, n}) 
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          auto at = [&](int a, int b) {
            std::array<int, 3> c;
            c[axis] = side, c[(axis + 1) % 3] = a, c[(axis + 2) % 3] = b;
            return vertex(c[0], c[1], c[2]);
          };
          const int p = at(u, v), q = at(u + 1, v), r = at(u + 1, v + 1), s = at(u, v + 1);
          if (side == 0) faces.push_back({p, r, q}), faces.push_back({p, s, r});
          else faces.push_back({p, q, r}), faces.push_back({p, r, s});
        }
  std::ofstream out(path);
  out << "OFF\n" << points.size() << " " << faces.size() << " 0\n";
  for (const auto& p : points) out << p[0] * 0.1 << " " << p[1] * 0.05 << " " << p[2] * 0.08 << "\n";
  for (const auto& f : faces) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
}

class MeshLabServer : public testing::Test {
 protected:
  void SetUp() override {
    const std::string why = missing();
    if (!why.empty()) GTEST_SKIP() << why;
  }
};

TEST_F(MeshLabServer, PointCloudLabelsEqualTheCommandLines) {
  // With the example script the README shows.
  expect_same_labels(ADASEG_SAMPLE_DIR "/primitives.ply", work_dir("point_cloud"),
                     ADASEG_MESHLAB_EXAMPLE_MLX);
}

TEST_F(MeshLabServer, MeshLabelsEqualTheCommandLines) {
  const fs::path d = work_dir("box_mesh");
  write_box_off(d / "box.off", 12);
  expect_same_labels(d / "box.off", d);
  expect_face_labels(d / "box.off", d);
}

TEST_F(MeshLabServer, SharedMeshLabelsEqualTheCommandLines) {
  const fs::path mesh = fs::path(ADASEG_DATA_DIR) / "psb/off/1.off";
  if (!fs::exists(mesh)) GTEST_SKIP() << "shared data missing: " << mesh;
  const fs::path d = work_dir("psb_1");
  expect_same_labels(mesh, d);
  expect_face_labels(mesh, d);
}

TEST_F(MeshLabServer, EmptyLayerGivesTheFiltersErrorNotACrash) {
  const fs::path d = work_dir("empty");
  {
    std::ofstream out(d / "empty.ply");
    out << "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n";
  }
  write_script(d / "script.mlx");
  const Process ml = meshlabserver(d / "empty.ply", d / "out.ply", d / "script.mlx", d / "meshlab.log");
  EXPECT_TRUE(ml.exited()) << "meshlabserver died from a signal:\n" << ml.output;
  EXPECT_NE(ml.code(), 134) << "meshlabserver aborted:\n" << ml.output;  // xvfb-run passes the code on
  EXPECT_THAT(ml.output, HasSubstr("the current layer has no vertices")) << ml.output;
}

TEST_F(MeshLabServer, OutOfRangeSigmaGivesTheCoresMessage) {
  const fs::path d = work_dir("bad_sigma");
  write_script(d / "script.mlx", 0.0);
  const Process ml = meshlabserver(ADASEG_SAMPLE_DIR "/primitives.ply", d / "out.ply", d / "script.mlx",
                               d / "meshlab.log");
  EXPECT_NE(ml.code(), 134) << ml.output;
  EXPECT_THAT(ml.output, HasSubstr("Self-Adaptive Segmentation: ")) << ml.output;
  EXPECT_THAT(ml.output, HasSubstr("sigma")) << ml.output;
}

}  // namespace
