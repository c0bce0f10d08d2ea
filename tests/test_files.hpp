// Files for the tests that write them: a fresh folder per test and whole-file reads.
// ADASEG_TEST_TMP is each test executable's scratch folder (tests/CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace adaseg_test {

// An empty folder for the running test: ADASEG_TEST_TMP/<group>/<suite>.<test>.
inline std::string fresh_test_dir(const std::string& group) {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(ADASEG_TEST_TMP) / group /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The whole file, or "" when it cannot be read.
inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace adaseg_test
