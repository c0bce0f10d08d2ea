// libFuzzer target for one reader, chosen at build time: ADASEG_FUZZ_PARSE is parse_ply,
// parse_pcd, parse_xyz or parse_seg (tests/fuzz/CMakeLists.txt builds one binary per reader).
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

#ifndef ADASEG_FUZZ_PARSE
#error "define ADASEG_FUZZ_PARSE as the reader to fuzz (parse_ply, parse_pcd, parse_xyz, parse_seg)"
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check(adaseg::ADASEG_FUZZ_PARSE(bytes, "fuzz-input"));
  } catch (const adaseg::InputError& e) {
    if (std::string_view(e.what()).substr(0, 10) != "fuzz-input") bug("an InputError that does not name the file");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_read: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
