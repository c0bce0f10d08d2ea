// libFuzzer target for one reader, chosen at build time: ADASEG_FUZZ_PARSE is parse_ply,
// parse_pcd, parse_xyz or parse_seg (tests/fuzz/CMakeLists.txt builds one binary per reader).
// A reader may refuse its input only with an InputError; anything else (another exception, an
// out-of-bounds access, a huge allocation, a cloud whose columns disagree) is a bug.
#include "adaseg/io/read_point_cloud.hpp"

#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string_view>
#include <vector>

#ifndef ADASEG_FUZZ_PARSE
#error "define ADASEG_FUZZ_PARSE as the reader to fuzz (parse_ply, parse_pcd, parse_xyz, parse_seg)"
#endif

namespace {

[[noreturn]] void bug(const char* what) {
  std::fprintf(stderr, "fuzz_read: %s\n", what);
  std::abort();
}

void check(const adaseg::PointCloud& cloud) {
  const auto n = static_cast<std::size_t>(cloud.positions.rows());
  for (const auto& property : cloud.properties)
    if (property.values.size() != n) bug("a property's column length differs from the point count");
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
