// Reading and writing point clouds: every format, round trips, and every kind of bad input.
#include "adaseg/io/atomic_file.hpp"
#include "adaseg/io/read_point_cloud.hpp"

#include "test_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using adaseg::InputError;
using adaseg::PointCloud;
using adaseg::ScalarType;
using testing::HasSubstr;
using testing::StartsWith;

namespace {

std::string test_dir() { return adaseg_test::fresh_test_dir("io"); }

std::string write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_TRUE(out.good()) << path;
  return path;
}

using adaseg_test::read_bytes;

// Appends a value's bytes in little (or big) endian order.
template <typename T>
void put(std::string& out, T value, bool big_endian = false) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t probe = 1;
  const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  if (host_little == big_endian) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

// Reading path must throw an InputError whose message starts with the path and contains every
// one of parts; the file must be left as it was.
void expect_input_error(const std::string& path, const std::vector<std::string>& parts) {
  const bool existed = fs::exists(path);
  const std::string before = existed ? read_bytes(path) : "";
  try {
    adaseg::read_point_cloud(path);
    ADD_FAILURE() << "no InputError reading " << path;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(path));
    for (const auto& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError reading " << path << ": " << e.what();
  }
  if (existed) EXPECT_EQ(read_bytes(path), before) << "the input file was modified";
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// A cloud with float64 positions far from the origin and one property of every type, holding
// the extreme values of each.
PointCloud mixed_cloud() {
  PointCloud cloud;
  const int n = 7;
  cloud.position_type = ScalarType::Float64;
  cloud.positions.resize(n, 3);
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) cloud.positions(i, a) = 1e6 * (a + 1) + unit(random);
  cloud.positions(0, 0) = 1e6 + 0.1;  // not exact in binary
  auto column = [n](std::vector<double> extremes) {
    std::vector<double> values(n, 0.0);
    for (std::size_t i = 0; i < extremes.size() && i < values.size(); ++i) values[i] = extremes[i];
    return values;
  };
  cloud.set_property("i8", ScalarType::Int8, column({-128, 127, -1, 5}));
  cloud.set_property("u8", ScalarType::UInt8, column({0, 255, 17}));
  cloud.set_property("i16", ScalarType::Int16, column({-32768, 32767, -300}));
  cloud.set_property("u16", ScalarType::UInt16, column({0, 65535, 4000}));
  cloud.set_property("i32", ScalarType::Int32, column({-2147483648.0, 2147483647.0, -7}));
  cloud.set_property("u32", ScalarType::UInt32, column({0, 4294967295.0, 123456789}));
  cloud.set_property("f32", ScalarType::Float32,
                     column({static_cast<float>(0.1), static_cast<float>(-1e-20),
                             static_cast<float>(3.4e38), static_cast<float>(1.0 / 3.0)}));
  cloud.set_property("f64", ScalarType::Float64,
                     column({0.1, 1.0 / 3.0, -1e-300, 1.7976931348623157e308, 1e6 + 1e-9}));
  return cloud;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.position_type, b.position_type);
  for (Eigen::Index i = 0; i < a.positions.rows(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.positions(i, k), b.positions(i, k)) << i << "," << k;
  ASSERT_EQ(a.properties.size(), b.properties.size());
  for (std::size_t p = 0; p < a.properties.size(); ++p) {
    EXPECT_EQ(a.properties[p].name, b.properties[p].name);
    EXPECT_EQ(a.properties[p].type, b.properties[p].type) << a.properties[p].name;
    EXPECT_EQ(a.properties[p].values, b.properties[p].values) << a.properties[p].name;
  }
}

const std::string kData = ADASEG_DATA_DIR;

}  // namespace

// ============================================================================ PLY

TEST(Ply, RoundTripAsciiIsExact) {
  const std::string path = test_dir() + "/mixed.ply";
  const PointCloud cloud = mixed_cloud();
  adaseg::write_ply(path, cloud, adaseg::PlyEncoding::Ascii);
  EXPECT_THAT(read_bytes(path), StartsWith("ply\nformat ascii 1.0\n"));
  expect_same(cloud, adaseg::read_point_cloud(path));
}

TEST(Ply, RoundTripBinaryIsExact) {
  const std::string path = test_dir() + "/mixed.ply";
  const PointCloud cloud = mixed_cloud();
  adaseg::write_ply(path, cloud, adaseg::PlyEncoding::BinaryLittleEndian);
  const std::string bytes = read_bytes(path);
  EXPECT_THAT(bytes, StartsWith("ply\nformat binary_little_endian 1.0\n"));
  // 7 points of 3 doubles + 1+1+2+2+4+4+4+8 bytes of properties.
  const auto header_end = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - header_end, 7u * (24 + 26));
  expect_same(cloud, adaseg::read_point_cloud(path));
}

TEST(Ply, RoundTripKeepsFloat32PositionsAndEmptyClouds) {
  const std::string dir = test_dir();
  PointCloud cloud;
  cloud.position_type = ScalarType::Float32;
  cloud.positions.resize(2, 3);
  cloud.positions << 0.5f, 1.25f, static_cast<float>(0.1), -3.0f, 1e6f, static_cast<float>(1.0 / 3);
  for (auto encoding : {adaseg::PlyEncoding::Ascii, adaseg::PlyEncoding::BinaryLittleEndian}) {
    adaseg::write_ply(dir + "/f.ply", cloud, encoding);
    expect_same(cloud, adaseg::read_point_cloud(dir + "/f.ply"));
  }
  PointCloud empty;
  adaseg::write_ply(dir + "/empty.ply", empty, adaseg::PlyEncoding::Ascii);
  EXPECT_EQ(adaseg::read_point_cloud(dir + "/empty.ply").size(), 0u);
}

TEST(Ply, KeepsNonFiniteValues) {
  const std::string dir = test_dir();
  PointCloud cloud;
  cloud.positions.resize(1, 3);
  cloud.positions << std::numeric_limits<double>::quiet_NaN(), HUGE_VAL, -HUGE_VAL;
  for (auto encoding : {adaseg::PlyEncoding::Ascii, adaseg::PlyEncoding::BinaryLittleEndian}) {
    adaseg::write_ply(dir + "/nan.ply", cloud, encoding);
    const PointCloud back = adaseg::read_point_cloud(dir + "/nan.ply");
    EXPECT_TRUE(std::isnan(back.positions(0, 0)));
    EXPECT_EQ(back.positions(0, 1), HUGE_VAL);
    EXPECT_EQ(back.positions(0, 2), -HUGE_VAL);
  }
}

TEST(Ply, ReadsBigEndian) {
  std::string bytes =
      "ply\n"
      "format binary_big_endian 1.0\n"
      "comment written by hand\n"
      "obj_info big endian test\n"
      "element vertex 2\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "property short s\n"
      "property uint u\n"
      "property double d\n"
      "element face 1\n"
      "property list uchar int vertex_indices\n"
      "end_header\n";
  const float xyz[2][3] = {{1.5f, -2.25f, 3.0f}, {1e6f, 0.1f, -0.0f}};
  for (int i = 0; i < 2; ++i) {
    for (float v : xyz[i]) put(bytes, v, true);
    put<std::uint8_t>(bytes, static_cast<std::uint8_t>(200 + i), true);
    put<std::int16_t>(bytes, static_cast<std::int16_t>(-1000 * (i + 1)), true);
    put<std::uint32_t>(bytes, 4000000000u + i, true);
    put<double>(bytes, 1.0 / 3.0 + i, true);
  }
  put<std::uint8_t>(bytes, 2, true);
  put<std::int32_t>(bytes, 0, true);
  put<std::int32_t>(bytes, 1, true);
  const std::string path = write_file(test_dir() + "/be.ply", bytes);

  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float32);
  for (int i = 0; i < 2; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(cloud.positions(i, a), xyz[i][a]);
  ASSERT_EQ(cloud.properties.size(), 4u);
  EXPECT_EQ(cloud.find_property("red")->type, ScalarType::UInt8);
  EXPECT_EQ(cloud.find_property("red")->values, (std::vector<double>{200, 201}));
  EXPECT_EQ(cloud.find_property("s")->type, ScalarType::Int16);
  EXPECT_EQ(cloud.find_property("s")->values, (std::vector<double>{-1000, -2000}));
  EXPECT_EQ(cloud.find_property("u")->values, (std::vector<double>{4000000000.0, 4000000001.0}));
  EXPECT_EQ(cloud.find_property("d")->type, ScalarType::Float64);
  EXPECT_EQ(cloud.find_property("d")->values, (std::vector<double>{1.0 / 3.0, 1.0 / 3.0 + 1}));
}

TEST(Ply, AllTypeNamesIncludingSizedAliases) {
  const std::string path = write_file(test_dir() + "/types.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 1\n"
                                      "property float64 x\nproperty float64 y\nproperty float64 z\n"
                                      "property char a\nproperty int8 b\n"
                                      "property uchar c\nproperty uint8 d\n"
                                      "property short e\nproperty int16 f\n"
                                      "property ushort g\nproperty uint16 h\n"
                                      "property int i\nproperty int32 j\n"
                                      "property uint k\nproperty uint32 l\n"
                                      "property float m\nproperty float32 n\n"
                                      "property double o\n"
                                      "end_header\n"
                                      "1 2 3 -1 -2 3 4 -5 -6 7 8 -9 -10 11 12 0.5 0.25 0.125\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float64);
  const ScalarType expected[] = {ScalarType::Int8,   ScalarType::Int8,   ScalarType::UInt8,
                                 ScalarType::UInt8,  ScalarType::Int16,  ScalarType::Int16,
                                 ScalarType::UInt16, ScalarType::UInt16, ScalarType::Int32,
                                 ScalarType::Int32,  ScalarType::UInt32, ScalarType::UInt32,
                                 ScalarType::Float32, ScalarType::Float32, ScalarType::Float64};
  ASSERT_EQ(cloud.properties.size(), 15u);
  for (std::size_t p = 0; p < 15; ++p) {
    EXPECT_EQ(cloud.properties[p].name, std::string(1, static_cast<char>('a' + p)));
    EXPECT_EQ(cloud.properties[p].type, expected[p]) << cloud.properties[p].name;
  }
  EXPECT_EQ(cloud.find_property("k")->values[0], 11);
  EXPECT_EQ(cloud.find_property("o")->values[0], 0.125);
}

TEST(Ply, SkipsOtherElementsAndListsAscii) {
  const std::string path = write_file(
      test_dir() + "/faces.ply",
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment an element before the vertices, a list inside them, faces and edges after\r\n"
      "element camera 1\r\n"
      "property float view_px\r\n"
      "property list uchar float extra\r\n"
      "element vertex 3\r\n"
      "property list ushort int neighbours\r\n"
      "property float x\r\n"
      "property float y\r\n"
      "property float z\r\n"
      "property int label\r\n"
      "element face 2\r\n"
      "property list uchar int vertex_indices\r\n"
      "property uchar flags\r\n"
      "element edge 1\r\n"
      "property int vertex1\r\n"
      "property int vertex2\r\n"
      "end_header\r\n"
      "0.5 2 7 8\r\n"
      "0 0 0 0 4\r\n"
      "2 1 2 1 0 0 5\r\n"
      "\r\n"
      "1 0 0 1 0 6\r\n"
      "3 0 1 2 9\r\n"
      "4 0 1 2 0 8\r\n"
      "0 1\r\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.positions(1, 0), 1.0);
  EXPECT_EQ(cloud.positions(2, 1), 1.0);
  ASSERT_EQ(cloud.properties.size(), 1u);
  EXPECT_EQ(cloud.properties[0].name, "label");
  EXPECT_EQ(cloud.properties[0].values, (std::vector<double>{4, 5, 6}));
}

TEST(Ply, SkipsOtherElementsAndListsBinary) {
  std::string bytes =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "element camera 1\n"
      "property double view_px\n"
      "property list uchar float extra\n"
      "element vertex 3\n"
      "property double x\n"
      "property list int short neighbours\n"
      "property double y\n"
      "property double z\n"
      "property uint16 label\n"
      "element face 3\n"
      "property list uint8 uint32 vertex_indices\n"
      "property float quality\n"
      "element edge 2\n"
      "property int vertex1\n"
      "property int vertex2\n"
      "end_header\n";
  put<double>(bytes, 0.5);
  put<std::uint8_t>(bytes, 2);
  put<float>(bytes, 7.f);
  put<float>(bytes, 8.f);
  for (int i = 0; i < 3; ++i) {
    put<double>(bytes, 1e6 + i + 0.1);
    put<std::int32_t>(bytes, i);  // i neighbours
    for (int k = 0; k < i; ++k) put<std::int16_t>(bytes, static_cast<std::int16_t>(k));
    put<double>(bytes, -2.0 * i);
    put<double>(bytes, 3.0 * i);
    put<std::uint16_t>(bytes, static_cast<std::uint16_t>(60000 + i));
  }
  const int corners[3] = {3, 0, 4};
  for (int f = 0; f < 3; ++f) {
    put<std::uint8_t>(bytes, static_cast<std::uint8_t>(corners[f]));
    for (int k = 0; k < corners[f]; ++k) put<std::uint32_t>(bytes, static_cast<std::uint32_t>(k % 3));
    put<float>(bytes, 0.5f);
  }
  for (int e = 0; e < 2; ++e) {
    put<std::int32_t>(bytes, e);
    put<std::int32_t>(bytes, e + 1);
  }
  const std::string path = write_file(test_dir() + "/faces.ply", bytes);
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float64);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cloud.positions(i, 0), 1e6 + i + 0.1);
    EXPECT_EQ(cloud.positions(i, 1), -2.0 * i);
    EXPECT_EQ(cloud.positions(i, 2), 3.0 * i);
  }
  ASSERT_EQ(cloud.properties.size(), 1u);
  EXPECT_EQ(cloud.properties[0].type, ScalarType::UInt16);
  EXPECT_EQ(cloud.properties[0].values, (std::vector<double>{60000, 60001, 60002}));

  // One byte short: the last edge is incomplete.
  bytes.pop_back();
  const std::string short_path = write_file(test_dir() + "/short.ply", bytes);
  expect_input_error(short_path, {"truncated", "edge 1"});
}

TEST(Ply, ReadsTheMaizePlant) {
  const std::string path = kData + "/maize/maize_28.2.23_1.ply";
  ASSERT_TRUE(fs::exists(path)) << "shared data missing: " << path;
  const PointCloud cloud = adaseg::read_point_cloud(path);
  EXPECT_EQ(cloud.size(), 6090u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float32);
  const auto* label = cloud.find_property("label");
  ASSERT_NE(label, nullptr);
  EXPECT_EQ(label->type, ScalarType::Int32);
  EXPECT_EQ(label->values.size(), 6090u);
  EXPECT_EQ(label->values[0], 1);
  EXPECT_FLOAT_EQ(static_cast<float>(cloud.positions(0, 0)), 0.356190f);
}

// ---------------------------------------------------------------------------- PLY errors

TEST(PlyErrors, MissingEmptyAndGarbage) {
  const std::string dir = test_dir();
  expect_input_error(dir + "/missing.ply", {"cannot open", "No such file"});
  expect_input_error(write_file(dir + "/empty.ply", ""), {"empty"});
  std::string garbage;
  std::mt19937 random(3);
  for (int i = 0; i < 4096; ++i) garbage += static_cast<char>(random() & 0xff);
  expect_input_error(write_file(dir + "/garbage.ply", garbage), {"not a PLY file"});
  expect_input_error(write_file(dir + "/text.ply", "hello world\n"), {"not a PLY file"});
  fs::create_directories(dir + "/folder.ply");
  expect_input_error(dir + "/folder.ply", {"folder"});
}

TEST(PlyErrors, BadHeaders) {
  const std::string dir = test_dir();
  const std::string start = "ply\nformat ascii 1.0\nelement vertex 1\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  expect_input_error(write_file(dir + "/type.ply", start + xyz + "property int128 big\nend_header\n1 2 3 4\n"),
                     {"line 7", "unknown property type 'int128'"});
  expect_input_error(write_file(dir + "/listtype.ply",
                                start + xyz + "property list uchar quad q\nend_header\n1 2 3 0\n"),
                     {"line 7", "unknown property type 'quad'"});
  expect_input_error(write_file(dir + "/listcount.ply",
                                start + xyz + "property list float int q\nend_header\n1 2 3 0\n"),
                     {"line 7", "not an integer type"});
  expect_input_error(write_file(dir + "/noz.ply",
                                start + "property float x\nproperty float y\nend_header\n1 2\n"),
                     {"line 3", "no 'z' property"});
  expect_input_error(write_file(dir + "/novertex.ply",
                                "ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
                     {"no 'vertex' element"});
  expect_input_error(write_file(dir + "/noend.ply", start + xyz + "1 2 3\n"), {"line 7", "unexpected"});
  expect_input_error(write_file(dir + "/noend2.ply", start + xyz), {"end_header"});
  expect_input_error(write_file(dir + "/format.ply",
                                "ply\nformat binary_middle_endian 1.0\nend_header\n"),
                     {"line 2", "unknown format"});
  expect_input_error(write_file(dir + "/noformat.ply", "ply\nelement vertex 0\n" + xyz + "end_header\n"),
                     {"no format"});
  expect_input_error(write_file(dir + "/count.ply",
                                "ply\nformat ascii 1.0\nelement vertex -5\n" + xyz + "end_header\n"),
                     {"line 3", "invalid count '-5'"});
  expect_input_error(write_file(dir + "/dup.ply", start + xyz + "property float x\nend_header\n"),
                     {"line 7", "second property 'x'"});
}

TEST(PlyErrors, TruncatedAndMiscountedAscii) {
  const std::string dir = test_dir();
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  // Rows begin on line 8.
  expect_input_error(write_file(dir + "/short.ply", header + "1 2 3\n4 5 6\n7 8 9\n"),
                     {"truncated", "5 'vertex'", "after 3"});
  expect_input_error(
      write_file(dir + "/long.ply", header + "1 2 3\n4 5 6\n7 8 9\n1 1 1\n2 2 2\n3 3 3\n"),
      {"line 13", "more data than the header declares"});
  expect_input_error(write_file(dir + "/few.ply", header + "1 2 3\n4 5\n7 8 9\n1 1 1\n2 2 2\n"),
                     {"line 9", "vertex 1", "too few values"});
  expect_input_error(write_file(dir + "/many.ply", header + "1 2 3\n4 5 6 7\n7 8 9\n1 1 1\n2 2 2\n"),
                     {"line 9", "vertex 1", "more values"});
  expect_input_error(write_file(dir + "/word.ply", header + "1 2 3\n4 5 6\n7 abc 9\n1 1 1\n2 2 2\n"),
                     {"line 10", "vertex 2", "'abc'"});
  // A value the declared type cannot hold.
  expect_input_error(
      write_file(dir + "/range.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "property float z\nproperty uchar red\nend_header\n1 2 3 300\n"),
      {"line 9", "'300'"});
  // A face list shorter than its count.
  expect_input_error(
      write_file(dir + "/list.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n1 2 3\n3 0 0\n"),
      {"line 11", "face 0", "fewer than its 3 items"});
}

TEST(PlyErrors, TruncatedBinary) {
  const std::string dir = test_dir();
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 7 * 3 + 1; ++i) put<float>(bytes, static_cast<float>(i));
  expect_input_error(write_file(dir + "/short.ply", bytes), {"truncated", "vertex 7"});

  // A face list whose count runs past the end of the file.
  std::string faces =
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) put<float>(faces, 1.f, true);
  put<std::uint8_t>(faces, 3, true);
  for (int i = 0; i < 3; ++i) put<std::int32_t>(faces, 0, true);
  put<std::uint8_t>(faces, 200, true);
  put<std::int32_t>(faces, 0, true);
  expect_input_error(write_file(dir + "/faces.ply", faces), {"truncated", "face 1"});

  // A negative list count.
  std::string negative =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nproperty list char int n\nend_header\n";
  for (int i = 0; i < 3; ++i) put<float>(negative, 1.f);
  put<std::int8_t>(negative, -2);
  expect_input_error(write_file(dir + "/negative.ply", negative), {"vertex 0", "negative count"});
}

TEST(PlyErrors, AbsurdCountsAreRefusedBeforeAllocating) {
  const std::string dir = test_dir();
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty double x\n"
      "property double y\nproperty double z\nproperty double w\nend_header\n";
  for (int i = 0; i < 8; ++i) put<double>(binary, 1.0);
  expect_input_error(write_file(dir + "/binary.ply", binary), {"1000000000000", "truncated", "vertex 2"});
  expect_input_error(
      write_file(dir + "/ascii.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\n1 2 3\n"),
      {"truncated", "1000000000000", "after 1"});
  expect_input_error(
      write_file(dir + "/huge.ply",
                 "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\n1 2 3\n"),
      {"line 3", "invalid count"});
}

// ---------------------------------------------------------------------------- writers

TEST(PlyWriter, RefusesBadCloudsAndLeavesNoFile) {
  const std::string dir = test_dir();
  PointCloud cloud;
  cloud.positions.resize(2, 3);
  cloud.positions.setZero();
  cloud.set_property("red", ScalarType::UInt8, {1, 300});
  write_file(dir + "/old.ply", "old contents");
  EXPECT_THROW(adaseg::write_ply(dir + "/old.ply", cloud), std::invalid_argument);
  EXPECT_EQ(read_bytes(dir + "/old.ply"), "old contents");
  cloud.find_property("red")->values = {1, 2.5};
  EXPECT_THROW(adaseg::write_ply(dir + "/new.ply", cloud, adaseg::PlyEncoding::Ascii),
               std::invalid_argument);
  cloud.find_property("red")->values = {1, 2};
  cloud.properties.push_back({"bad name", ScalarType::Float32, {0, 0}});
  EXPECT_THROW(adaseg::write_ply(dir + "/new.ply", cloud), std::invalid_argument);
  cloud.properties.back() = {"red", ScalarType::Float32, {0, 0}};
  EXPECT_THROW(adaseg::write_ply(dir + "/new.ply", cloud), std::invalid_argument);
  cloud.properties.back() = {"short", ScalarType::Float32, {0}};
  EXPECT_THROW(adaseg::write_ply(dir + "/new.ply", cloud), std::invalid_argument);
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"old.ply"});
}

TEST(PlyWriter, FailsIntoAMissingFolderLeavingNothing) {
  const std::string dir = test_dir();
  const std::string path = dir + "/no/such/folder/out.ply";
  try {
    adaseg::write_ply(path, mixed_cloud());
    ADD_FAILURE() << "no error writing " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  EXPECT_FALSE(fs::exists(dir + "/no"));
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(PlyWriter, FailsIntoAnUnwritableFolder) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not apply";
  const std::string dir = test_dir() + "/locked";
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(adaseg::write_ply(dir + "/out.ply", mixed_cloud()), std::runtime_error);
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(AtomicFile, CommitLeavesOnlyTheFileAndReplacesOldContents) {
  const std::string dir = test_dir();
  write_file(dir + "/out.txt", "old");
  {
    adaseg::AtomicFile file(dir + "/out.txt");
    file.stream() << "new contents";
    // Not visible before the commit.
    EXPECT_EQ(read_bytes(dir + "/out.txt"), "old");
    file.commit();
  }
  EXPECT_EQ(read_bytes(dir + "/out.txt"), "new contents");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.txt"});
  const auto perms = fs::status(dir + "/out.txt").permissions();
  EXPECT_NE(perms & fs::perms::owner_read, fs::perms::none);
}

TEST(AtomicFile, WithoutCommitLeavesNothing) {
  const std::string dir = test_dir();
  {
    adaseg::AtomicFile file(dir + "/out.txt");
    file.stream() << "abandoned";
  }
  EXPECT_TRUE(files_in(dir).empty());
  try {
    adaseg::AtomicFile file(dir + "/missing/out.txt");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + "/missing/out.txt"));
  }
}

TEST(AtomicFile, PlyWriterLeavesNoTemporary) {
  const std::string dir = test_dir();
  adaseg::write_ply(dir + "/a.ply", mixed_cloud());
  adaseg::write_ply(dir + "/a.ply", mixed_cloud(), adaseg::PlyEncoding::Ascii);  // overwrite
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"a.ply"});
}

// ============================================================================ PCD

namespace {

float float_from_bits(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

std::string shortest(float f) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, f);
  return std::string(text, r.ptr);
}

}  // namespace

TEST(Pcd, AsciiWithPackedRgbAndNaN) {
  const float colour0 = float_from_bits(0x00ff8001u);  // r 255, g 128, b 1
  const float colour1 = float_from_bits(0x00102030u);
  const std::string path = write_file(
      test_dir() + "/a.pcd",
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "VERSION 0.7\n"
      "FIELDS x y z rgb intensity\n"
      "SIZE 4 4 4 4 2\n"
      "TYPE F F F F U\n"
      "COUNT 1 1 1 1 1\n"
      "WIDTH 3\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 3\n"
      "DATA ascii\n"
      "1.5 2.5 -3.5 " + shortest(colour0) + " 7\n"
      "nan nan nan " + shortest(colour1) + " 65535\n"
      "\n"
      "0.1 0.2 0.3 " + shortest(colour0) + " 0\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float32);
  EXPECT_EQ(cloud.positions(0, 2), -3.5);
  EXPECT_TRUE(std::isnan(cloud.positions(1, 0)));
  EXPECT_EQ(cloud.positions(2, 0), static_cast<float>(0.1));
  ASSERT_NE(cloud.find_property("red"), nullptr);
  EXPECT_EQ(cloud.find_property("red")->type, ScalarType::UInt8);
  EXPECT_EQ(cloud.find_property("red")->values, (std::vector<double>{255, 16, 255}));
  EXPECT_EQ(cloud.find_property("green")->values, (std::vector<double>{128, 32, 128}));
  EXPECT_EQ(cloud.find_property("blue")->values, (std::vector<double>{1, 48, 1}));
  EXPECT_EQ(cloud.find_property("rgb"), nullptr);
  EXPECT_EQ(cloud.find_property("alpha"), nullptr);
  EXPECT_EQ(cloud.find_property("intensity")->type, ScalarType::UInt16);
  EXPECT_EQ(cloud.find_property("intensity")->values, (std::vector<double>{7, 65535, 0}));
}

TEST(Pcd, BinaryWithCountsPaddingAndRgba) {
  std::string bytes =
      "# .PCD v0.7\n"
      "VERSION 0.7\n"
      "FIELDS x y z normal _ rgba label\n"
      "SIZE 8 8 8 4 1 4 4\n"
      "TYPE F F F F U U I\n"
      "COUNT 1 1 1 3 2 1 1\n"
      "WIDTH 2\n"
      "HEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 2\n"
      "DATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put<double>(bytes, 1e6 + 0.1 * i);
    put<double>(bytes, std::numeric_limits<double>::quiet_NaN());
    put<double>(bytes, -5.0 * i);
    for (int k = 0; k < 3; ++k) put<float>(bytes, static_cast<float>(k + i));
    put<std::uint8_t>(bytes, 0xAA);
    put<std::uint8_t>(bytes, 0xBB);
    put<std::uint32_t>(bytes, i == 0 ? 0x80ff4010u : 0x01020304u);
    put<std::int32_t>(bytes, -7 * i);
  }
  const std::string path = write_file(test_dir() + "/b.pcd", bytes);
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float64);
  EXPECT_EQ(cloud.positions(1, 0), 1e6 + 0.1);
  EXPECT_TRUE(std::isnan(cloud.positions(0, 1)));
  EXPECT_EQ(cloud.positions(1, 2), -5.0);
  ASSERT_NE(cloud.find_property("normal_0"), nullptr);
  EXPECT_EQ(cloud.find_property("normal_2")->values, (std::vector<double>{2, 3}));
  EXPECT_EQ(cloud.find_property("normal_1")->type, ScalarType::Float32);
  EXPECT_EQ(cloud.find_property("_"), nullptr);
  EXPECT_EQ(cloud.find_property("red")->values, (std::vector<double>{255, 2}));
  EXPECT_EQ(cloud.find_property("green")->values, (std::vector<double>{64, 3}));
  EXPECT_EQ(cloud.find_property("blue")->values, (std::vector<double>{16, 4}));
  EXPECT_EQ(cloud.find_property("alpha")->values, (std::vector<double>{128, 1}));
  EXPECT_EQ(cloud.find_property("label")->type, ScalarType::Int32);
  EXPECT_EQ(cloud.find_property("label")->values, (std::vector<double>{0, -7}));
}

TEST(Pcd, OlderHeaderWithoutCountViewpointOrPoints) {
  const std::string path = write_file(test_dir() + "/old.pcd",
                                      "VERSION .5\n"
                                      "FIELDS x y z\n"
                                      "SIZE 4 4 4\n"
                                      "TYPE F F F\n"
                                      "WIDTH 2\n"
                                      "HEIGHT 2\n"
                                      "DATA ascii\n"
                                      "1 2 3\n4 5 6\n7 8 9\n10 11 12\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 4u);
  EXPECT_EQ(cloud.positions(3, 2), 12.0);
  EXPECT_TRUE(cloud.properties.empty());
}

TEST(PcdErrors, AllTheWaysAPcdCanBeWrong) {
  const std::string dir = test_dir();
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  expect_input_error(dir + "/missing.pcd", {"cannot open"});
  expect_input_error(write_file(dir + "/empty.pcd", ""), {"empty"});
  expect_input_error(write_file(dir + "/garbage.pcd", "\x01\x02\x7f garbage\n\xff\xfe"),
                     {"not a PCD file"});
  expect_input_error(
      write_file(dir + "/compressed.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n"),
      {"line 9", "binary_compressed", "not supported"});
  expect_input_error(
      write_file(dir + "/mismatch.pcd", fields + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n"),
      {"line 8", "POINTS 5", "WIDTH x HEIGHT"});
  expect_input_error(
      write_file(dir + "/short.pcd", fields + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n"),
      {"truncated", "3 points", "after 2"});
  expect_input_error(
      write_file(dir + "/long.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n4 5 6\n"),
      {"line 11", "more data rows"});
  expect_input_error(
      write_file(dir + "/few.pcd", fields + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n"),
      {"line 11", "point 1", "2 values, expected 3"});
  expect_input_error(
      write_file(dir + "/word.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 two 3\n"),
      {"line 10", "point 0", "'two'"});
  expect_input_error(write_file(dir + "/noz.pcd",
                                "FIELDS x y w\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                     {"line 1", "no 'z' field"});
  expect_input_error(write_file(dir + "/type.pcd",
                                "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                     {"line 3", "unknown TYPE 'Q'"});
  expect_input_error(write_file(dir + "/size.pcd",
                                "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                     {"line 2", "SIZE '3'"});
  expect_input_error(write_file(dir + "/sizes.pcd",
                                "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                     {"line 2", "SIZE has 2 entries for 3 FIELDS"});
  expect_input_error(write_file(dir + "/nodata.pcd", fields + "WIDTH 1\nPOINTS 1\n"),
                     {"no DATA line"});
  expect_input_error(write_file(dir + "/keyword.pcd", fields + "COLOUR red\nWIDTH 1\nDATA ascii\n"),
                     {"line 6", "unknown PCD header keyword 'COLOUR'"});

  std::string binary = fields + "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA binary\n";
  for (int i = 0; i < 7; ++i) put<float>(binary, 1.f);
  expect_input_error(write_file(dir + "/truncated.pcd", binary), {"truncated", "point 2"});
  std::string absurd = fields + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA binary\n";
  for (int i = 0; i < 3; ++i) put<float>(absurd, 1.f);
  expect_input_error(write_file(dir + "/absurd.pcd", absurd), {"1000000000000", "truncated"});
  expect_input_error(
      write_file(dir + "/absurd_ascii.pcd",
                 fields + "WIDTH 1000000000000\nHEIGHT 1\nPOINTS 1000000000000\nDATA ascii\n1 2 3\n"),
      {"truncated", "1000000000000", "after 1"});
}

// ============================================================================ XYZ / TXT / CSV

TEST(Xyz, WithoutHeaderExtraColumnsBecomeProperties) {
  const std::string path = write_file(test_dir() + "/a.xyz",
                                      "# scanner output\n"
                                      "\n"
                                      "1 2 3 10 -1\n"
                                      "  4\t5 6 11 -2  \r\n"
                                      "# a comment between rows\n"
                                      "1000000.125 8 9 12 -3");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.position_type, ScalarType::Float64);
  EXPECT_EQ(cloud.positions(1, 1), 5.0);
  EXPECT_EQ(cloud.positions(2, 0), 1000000.125);
  ASSERT_EQ(cloud.properties.size(), 2u);
  EXPECT_EQ(cloud.properties[0].name, "column_3");
  EXPECT_EQ(cloud.properties[0].type, ScalarType::Float64);
  EXPECT_EQ(cloud.properties[0].values, (std::vector<double>{10, 11, 12}));
  EXPECT_EQ(cloud.properties[1].name, "column_4");
  EXPECT_EQ(cloud.properties[1].values, (std::vector<double>{-1, -2, -3}));
}

TEST(Xyz, CsvWithHeaderInAnyOrder) {
  const std::string path = write_file(test_dir() + "/a.CSV",
                                      "# exported\n"
                                      "\"intensity\", Z, x, y\n"
                                      "0.5, 3, 1, 2\n"
                                      "0.25,6,4,5\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.positions(0, 0), 1.0);
  EXPECT_EQ(cloud.positions(0, 1), 2.0);
  EXPECT_EQ(cloud.positions(0, 2), 3.0);
  EXPECT_EQ(cloud.positions(1, 2), 6.0);
  ASSERT_EQ(cloud.properties.size(), 1u);
  EXPECT_EQ(cloud.properties[0].name, "intensity");
  EXPECT_EQ(cloud.properties[0].values, (std::vector<double>{0.5, 0.25}));
}

TEST(Xyz, TxtWithCommasAndNoHeader) {
  const std::string path = write_file(test_dir() + "/a.txt", "1,2,3\n+4,-5e-1,6E2\nnan,inf,-inf\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.positions(1, 0), 4.0);
  EXPECT_EQ(cloud.positions(1, 1), -0.5);
  EXPECT_EQ(cloud.positions(1, 2), 600.0);
  EXPECT_TRUE(std::isnan(cloud.positions(2, 0)));
  EXPECT_EQ(cloud.positions(2, 2), -HUGE_VAL);
  EXPECT_TRUE(cloud.properties.empty());
}

TEST(XyzErrors, BadRowsAndHeaders) {
  const std::string dir = test_dir();
  expect_input_error(dir + "/missing.xyz", {"cannot open"});
  expect_input_error(write_file(dir + "/empty.xyz", ""), {"empty"});
  expect_input_error(write_file(dir + "/comments.xyz", "# nothing\n\n# here\n"), {"no data"});
  expect_input_error(write_file(dir + "/ragged.xyz", "1 2 3\n4 5 6\n# c\n7 8 9 10\n"),
                     {"line 4", "4 values", "line 1", "3 columns"});
  expect_input_error(write_file(dir + "/ragged.csv", "x,y,z\n1,2,3\n4,5\n"),
                     {"line 3", "2 values", "header"});
  expect_input_error(write_file(dir + "/word.xyz", "1 2 3\n4 five 6\n"),
                     {"line 2", "column 2", "'five'"});
  expect_input_error(write_file(dir + "/emptyfield.csv", "1,2,3\n4,,6\n"), {"line 2", "column 2"});
  expect_input_error(write_file(dir + "/two.xyz", "\n1 2\n3 4\n"), {"line 2", "at least 3"});
  expect_input_error(write_file(dir + "/nox.csv", "a,y,z\n1,2,3\n"), {"line 1", "no 'x' column"});
  expect_input_error(write_file(dir + "/dupname.csv", "x,y,z,x\n1,2,3,4\n"), {"line 1", "two columns"});
  expect_input_error(write_file(dir + "/onlyheader.csv", "x,y,z\n"), {"no data rows"});
  expect_input_error(write_file(dir + "/binary.xyz", std::string("1 2 3\n\x01\x02\x00\x03", 10)),
                     {"line 2", "binary data"});
}

// ============================================================================ meshes

TEST(Mesh, ReadsOff) {
  const std::string path = write_file(test_dir() + "/a.off",
                                      "OFF\n"
                                      "5 2 0\n"
                                      "0 0 0\n"
                                      "1 0 0\n"
                                      "0 1 0\n"
                                      "0 0 1.5\n"
                                      "-2 -3 -4\n"
                                      "3 0 1 2\n"
                                      "4 0 1 2 3\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 5u);  // the unused vertex too
  EXPECT_EQ(cloud.position_type, ScalarType::Float32);
  EXPECT_EQ(cloud.positions(3, 2), 1.5);
  EXPECT_EQ(cloud.positions(4, 1), -3.0);
}

TEST(Mesh, ReadsNonManifoldOffWithoutExtraVertices) {
  // Three triangles on one edge: OpenMesh's mesh importer would duplicate vertices for it.
  const std::string path = write_file(test_dir() + "/nm.OFF",
                                      "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                      "3 0 1 2\n3 0 1 3\n3 0 1 4\n");
  EXPECT_EQ(adaseg::read_point_cloud(path).size(), 5u);
}

TEST(Mesh, ReadsCoffColours) {
  const std::string path = write_file(test_dir() + "/c.off",
                                      "COFF\n3 1 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n"
                                      "3 0 1 2\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 3u);
  ASSERT_NE(cloud.find_property("red"), nullptr);
  EXPECT_EQ(cloud.find_property("red")->values, (std::vector<double>{255, 0, 0}));
  EXPECT_EQ(cloud.find_property("blue")->values, (std::vector<double>{0, 0, 255}));
}

TEST(Mesh, ReadsTheBenchmarkOff) {
  const std::string path = kData + "/psb/off/1.off";
  ASSERT_TRUE(fs::exists(path)) << "shared data missing: " << path;
  std::ifstream in(path);
  std::string magic;
  std::size_t vertices = 0, faces = 0;
  in >> magic >> vertices >> faces;
  ASSERT_EQ(magic, "OFF");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  EXPECT_EQ(cloud.size(), vertices);
  EXPECT_GT(vertices, 1000u);
}

TEST(Mesh, ReadsObj) {
  const std::string path = write_file(test_dir() + "/a.obj",
                                      "# a square\n"
                                      "mtllib missing.mtl\n"
                                      "o square\n"
                                      "v 0 0 0\n"
                                      "v 1 0 0\n"
                                      "v 1 1 0\n"
                                      "v 0 1 0.25\n"
                                      "vt 0 0\nvt 1 0\nvt 1 1\n"
                                      "vn 0 0 1\n"
                                      "usemtl none\n"
                                      "f 1/1/1 2/2/1 3/3/1\n"
                                      "f -4//1 -2//1 -1//1\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_EQ(cloud.size(), 4u);
  EXPECT_EQ(cloud.positions(2, 1), 1.0);
  EXPECT_EQ(cloud.positions(3, 2), 0.25);
}

TEST(Mesh, ReadsAsciiAndBinaryStl) {
  const std::string dir = test_dir();
  const std::string ascii = write_file(dir + "/a.stl",
                                       "solid square\n"
                                       "  facet normal 0 0 1\n"
                                       "    outer loop\n"
                                       "      vertex 0 0 0\n"
                                       "      vertex 1 0 0\n"
                                       "      vertex 1 1 0\n"
                                       "    endloop\n"
                                       "  endfacet\n"
                                       "  facet normal 0 0 1\n"
                                       "    outer loop\n"
                                       "      vertex 0 0 0\n"
                                       "      vertex 1 1 0\n"
                                       "      vertex 0 1 0\n"
                                       "    endloop\n"
                                       "  endfacet\n"
                                       "endsolid square\n");
  const PointCloud a = adaseg::read_point_cloud(ascii);
  EXPECT_EQ(a.size(), 4u);  // shared corners merged
  EXPECT_EQ(a.position_type, ScalarType::Float32);

  // Binary, with a header that starts with "solid" as some exporters write.
  std::string bytes = "solid binary";
  bytes.resize(80, ' ');
  put<std::uint32_t>(bytes, 2);
  const float triangles[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 0, 0}, {1, 1, 0}, {0, 1, 2}}};
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) put<float>(bytes, k == 2 ? 1.f : 0.f);
    for (const auto& v : t)
      for (float c : v) put<float>(bytes, c);
    put<std::uint16_t>(bytes, 0);
  }
  const PointCloud b = adaseg::read_point_cloud(write_file(dir + "/b.stl", bytes));
  ASSERT_EQ(b.size(), 4u);
  double z_sum = 0;
  for (Eigen::Index i = 0; i < b.positions.rows(); ++i) z_sum += b.positions(i, 2);
  EXPECT_EQ(z_sum, 2.0);

  // Truncated: one byte short.
  bytes.pop_back();
  expect_input_error(write_file(dir + "/short.stl", bytes), {"truncated binary STL", "triangle 1"});
}

TEST(MeshErrors, Off) {
  const std::string dir = test_dir();
  expect_input_error(dir + "/missing.off", {"cannot open"});
  expect_input_error(write_file(dir + "/empty.off", ""), {"empty"});
  expect_input_error(write_file(dir + "/garbage.off", "garbage\n1 2 3\n"), {"not an OFF file"});
  expect_input_error(write_file(dir + "/short.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n"),
                     {"truncated", "4 vertices", "after 3"});
  expect_input_error(write_file(dir + "/shortfaces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                     {"truncated", "2 faces", "after 1"});
  expect_input_error(write_file(dir + "/word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"),
                     {"line 4", "vertex 1", "'x'"});
  expect_input_error(write_file(dir + "/few.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"),
                     {"line 4", "vertex 1", "2 values"});
  expect_input_error(write_file(dir + "/index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                     {"line 6", "face 0", "'3'"});
  expect_input_error(write_file(dir + "/counts.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                     {"line 2", "counts"});
  expect_input_error(write_file(dir + "/absurd.off", "OFF\n1000000000000 1 0\n0 0 0\n"),
                     {"line 2", "1000000000000", "more than"});
  expect_input_error(write_file(dir + "/large.off", "OFF\n1000000 1 0\n0 0 0\n"),
                     {"truncated", "1000000 vertices", "after 1"});
  expect_input_error(write_file(dir + "/extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n1 1 1\n"),
                     {"line 7", "more data"});
  expect_input_error(write_file(dir + "/comment.off", "OFF\n# made by hand\n3 1 0\n0 0 0\n"),
                     {"line 2", "comment"});
  expect_input_error(write_file(dir + "/binary.off", "OFF BINARY\n\x01\x02"), {"binary OFF"});
}

TEST(MeshErrors, ObjAndStl) {
  const std::string dir = test_dir();
  expect_input_error(write_file(dir + "/empty.obj", ""), {"empty"});
  expect_input_error(write_file(dir + "/text.obj", "hello\nworld\n"), {"no vertices"});
  expect_input_error(write_file(dir + "/binary.obj", std::string("v 1 2 3\n\x00\x01\x02", 11)),
                     {"line 2", "binary data"});
  expect_input_error(write_file(dir + "/few.obj", "v 0 0 0\nv 1 0\n"), {"line 2", "2 values"});
  expect_input_error(write_file(dir + "/word.obj", "v 0 0 0\nv 1 zero 0\n"), {"line 2", "'zero'"});
  expect_input_error(write_file(dir + "/face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                     {"line 4", "'4'"});

  expect_input_error(write_file(dir + "/empty.stl", ""), {"empty"});
  expect_input_error(write_file(dir + "/tiny.stl", "not an stl"), {"not an STL file"});
  std::string garbage(200, '\x07');
  expect_input_error(write_file(dir + "/garbage.stl", garbage), {"binary STL"});
  expect_input_error(write_file(dir + "/short.stl",
                                "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                                "   vertex 1 0 0\n"),
                     {"truncated ASCII STL", "line 5"});
  expect_input_error(write_file(dir + "/word.stl",
                                "solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                                "   vertex 1 one 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid s\n"),
                     {"line 5", "'one'"});
  std::string absurd(80, ' ');
  put<std::uint32_t>(absurd, 4000000000u);
  absurd += std::string(50, '\0');
  expect_input_error(write_file(dir + "/absurd.stl", absurd),
                     {"truncated binary STL", "4000000000 triangles", "triangle 1"});
}

// ============================================================================ dispatch

TEST(ReadPointCloud, UnknownExtensionListsTheSupportedOnes) {
  const std::string dir = test_dir();
  const std::string path = write_file(dir + "/cloud.las", "whatever");
  expect_input_error(path, {"'.las'", ".ply", ".pcd", ".xyz", ".txt", ".csv", ".off", ".obj", ".stl"});
  expect_input_error(write_file(dir + "/noextension", "1 2 3\n"), {"no file extension", ".ply"});
}

TEST(ReadPointCloud, ExtensionsAreCaseInsensitive) {
  const std::string dir = test_dir();
  PointCloud cloud = mixed_cloud();
  adaseg::write_ply(dir + "/UPPER.PLY", cloud);
  expect_same(cloud, adaseg::read_point_cloud(dir + "/UPPER.PLY"));
  write_file(dir + "/p.XYZ", "1 2 3\n");
  EXPECT_EQ(adaseg::read_point_cloud(dir + "/p.XYZ").size(), 1u);
}

TEST(ReadMeshWithFaces, OffFacesInFileOrder) {
  // A square as two triangles and a quad on top of it, in that order.
  const std::string path = write_file(test_dir() + "/faces.off",
                                      "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n"
                                      "3 0 1 2\n3 0 2 3\n4 0 1 4 3\n");
  const adaseg::MeshWithFaces mesh = adaseg::read_mesh_with_faces(path);
  EXPECT_EQ(mesh.vertices.size(), 5u);
  ASSERT_EQ(mesh.faces.size(), 3u);
  EXPECT_EQ(mesh.faces.offsets, (std::vector<std::uint64_t>{0, 3, 6, 10}));
  EXPECT_EQ(mesh.faces.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 4, 3}));
}

TEST(ReadMeshWithFaces, ObjAndStlFaces) {
  const std::string dir = test_dir();
  const std::string obj = write_file(dir + "/square.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const adaseg::MeshWithFaces a = adaseg::read_mesh_with_faces(obj);
  EXPECT_EQ(a.vertices.size(), 4u);
  EXPECT_EQ(a.faces.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  const std::string stl = write_file(dir + "/square.stl",
                                     "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                                     "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\n"
                                     "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
  const adaseg::MeshWithFaces b = adaseg::read_mesh_with_faces(stl);
  EXPECT_EQ(b.vertices.size(), 4u) << "shared corners merged";
  ASSERT_EQ(b.faces.size(), 2u);
  EXPECT_EQ(b.faces.indices[0], b.faces.indices[3]) << "both triangles start at the same merged corner";
  EXPECT_THROW(adaseg::read_mesh_with_faces(write_file(dir + "/cloud.xyz", "0 0 0\n")), adaseg::InputError);
}

TEST(ReadMeshWithFaces, PrincetonModelHasOneFacePerSegLine) {
  const std::string off = std::string(ADASEG_DATA_DIR) + "/psb/off/1.off";
  const std::string seg = std::string(ADASEG_DATA_DIR) + "/psb/seg/1/1_0.seg";
  ASSERT_TRUE(std::filesystem::exists(off) && std::filesystem::exists(seg))
      << "needs the shared data: " << off << " and " << seg;
  const adaseg::MeshWithFaces mesh = adaseg::read_mesh_with_faces(off);
  const std::string labels = read_bytes(seg);
  EXPECT_EQ(mesh.faces.size(), static_cast<std::size_t>(std::count(labels.begin(), labels.end(), '\n')));
  EXPECT_EQ(mesh.faces.indices.size(), 3 * mesh.faces.size());
}

// ---------------------------------------------------------------------------- from memory

TEST(ParseFromMemory, SameCloudAsReadingTheFileFromAnUnterminatedBuffer) {
  const std::string dir = test_dir();
  const PointCloud cloud = mixed_cloud();
  for (const auto encoding : {adaseg::PlyEncoding::Ascii, adaseg::PlyEncoding::BinaryLittleEndian}) {
    const std::string path = dir + "/cloud.ply";
    adaseg::write_ply(path, cloud, encoding);
    // Exactly the file's bytes in their own allocation, no NUL after them: a reader that
    // looked past the end would be caught by the sanitizer build.
    const std::string bytes = read_bytes(path);
    const std::unique_ptr<char[]> exact(new char[bytes.size()]);
    std::memcpy(exact.get(), bytes.data(), bytes.size());
    expect_same(adaseg::parse_ply({exact.get(), bytes.size()}, "memory.ply"), adaseg::read_ply(path));
  }
  const std::string pcd = write_file(dir + "/c.pcd",
                                     "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                     "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6");
  expect_same(adaseg::parse_pcd(read_bytes(pcd), "m.pcd"), adaseg::read_pcd(pcd));
  const std::string xyz = write_file(dir + "/c.xyz", "1 2 3 7\n4 5 6 8");
  expect_same(adaseg::parse_xyz(read_bytes(xyz), "m.xyz"), adaseg::read_xyz(xyz));
}

TEST(ParseFromMemory, ErrorsNameTheGivenNameAndEmptyIsRefused) {
  for (auto* parse : {&adaseg::parse_ply, &adaseg::parse_pcd, &adaseg::parse_xyz}) {
    EXPECT_THAT([&] { parse("", "upload #3"); },
                testing::ThrowsMessage<InputError>(testing::StrEq("upload #3: empty file")));
    EXPECT_THAT([&] { parse("\x01\x02garbage", "upload #4"); },
                testing::ThrowsMessage<InputError>(StartsWith("upload #4: ")));
  }
}

// ---------------------------------------------------------------------------- .seg

TEST(Seg, OneLabelPerLineBlankLinesSkipped) {
  const std::string dir = test_dir();
  const std::string path = write_file(dir + "/m.seg", "3\n5\r\n\n  -2 \n+7\n2147483647\n-2147483648");
  EXPECT_EQ(adaseg::read_seg(path), (std::vector<int>{3, 5, -2, 7, 2147483647, -2147483647 - 1}));
}

TEST(Seg, BadLinesAreNamed) {
  const std::string dir = test_dir();
  auto expect_error = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    const std::string path = write_file(dir + "/" + name, bytes);
    EXPECT_THAT([&] { adaseg::read_seg(path); },
                testing::ThrowsMessage<InputError>(testing::AllOf(StartsWith(path), HasSubstr(part))));
  };
  expect_error("text.seg", "1\n2\nleg\n", "line 3: 'leg' is not a 32-bit integer");
  expect_error("float.seg", "1.5\n", "line 1: '1.5' is not a 32-bit integer");
  expect_error("big.seg", "0\n2147483648\n", "line 2: '2147483648' is not a 32-bit integer");
  expect_error("signs.seg", "+-1\n", "line 1: '+-1'");
  expect_error("two.seg", "1 2\n", "line 1: '1 2'");
  expect_error("blank.seg", "\n \n", "no labels");
  EXPECT_THROW(adaseg::read_seg(dir + "/missing.seg"), InputError);
}

// ---------------------------------------------------------------------------- found by fuzzing

// What a reader accepts the writer must write (the command line writes every input property
// into its output): names with control bytes were read, then refused at the very end.
TEST(FoundByFuzzing, ControlBytesInPlyAndPcdNamesAreRefusedNamingTheLine) {
  const std::string dir = test_dir();
  const char ply[] = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                     "property float z\nproperty uchar re\0d\nend_header\n1 2 3 4\n";
  expect_input_error(write_file(dir + "/names.ply", std::string(ply, sizeof ply - 1)),
                     {"line 7", "property name 're?d' holds a control character"});
  expect_input_error(write_file(dir + "/names.pcd", std::string("FIELDS x y z \x01\nSIZE 4 4 4 4\nTYPE F F F F\n"
                                                                "WIDTH 1\nDATA ascii\n1 2 3 4\n")),
                     {"line 1", "field name '?' holds a control character"});
}

TEST(FoundByFuzzing, CsvHeaderNamesWithSpacesBecomeWritableNames) {
  const std::string dir = test_dir();
  const PointCloud cloud = adaseg::read_xyz(write_file(dir + "/ids.csv", "x,y,z,\"point id\"\n1,2,3,4\n"));
  ASSERT_EQ(cloud.properties.size(), 1u);
  EXPECT_EQ(cloud.properties[0].name, "point_id");
  adaseg::write_ply(dir + "/ids.ply", cloud);
  expect_same(adaseg::read_ply(dir + "/ids.ply"), cloud);
  expect_input_error(write_file(dir + "/twice.csv", "x,y,z,\"a b\",a_b\n1,2,3,4,5\n"),
                     {"line 1", "two columns named 'a_b'"});
}

TEST(FoundByFuzzing, AnEmptyCloudIsWrittenWithoutPointerArithmeticOnNull) {
  // UBSan (clang) reported "applying non-zero offset 8 to null pointer" in write_ply; the
  // input is tests/fuzz/regressions/ply/empty-cloud-written-from-a-null-pointer.ply.
  const std::string dir = test_dir();
  const PointCloud empty = adaseg::read_ply(write_file(
      dir + "/empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                          "property float z\nproperty uchar red\nend_header\n"));
  adaseg::write_ply(dir + "/out.ply", empty);
  expect_same(adaseg::read_ply(dir + "/out.ply"), empty);
}

TEST(FoundByFuzzing, OffValuesAfterAFacesIndicesAreRefusedNotReadAsTheNextFace) {
  // OpenMesh reads OFF faces as one stream of numbers: a face colour, or any value after the
  // indices, was taken for the next face's vertex count ("3 0 1 2 400000000": 400 million
  // indices read, 1.6 GB; tests/fuzz/regressions/mesh/ has the input that found it).
  const std::string dir = test_dir();
  for (const std::string face : {"3 0 1 2 400000000", "3 0 1 2 255 0 0", "0 7"}) {
    const std::string off = write_file(dir + "/extra.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" + face + "\n");
    expect_input_error(off, {"line 7: face 1: values after its", "OpenMesh would read them as the next face"});
    EXPECT_THROW(adaseg::read_mesh_with_faces(off), InputError) << face;
  }
}

TEST(FoundByFuzzing, CoffFloatColoursOutsideZeroToOneAreClampedNotCastUndefined) {
  // OpenMesh's float-to-byte colour cast of 6375.5 was undefined behaviour (UBSan; input in
  // tests/fuzz/regressions/mesh/coff-colour-out-of-range-cast-to-a-byte.bin).
  const std::string path = write_file(test_dir() + "/f.off",
                                      "COFF\n3 1 0\n0 0 0 0.5 2.5 -1\n1 0 0 0.5 0.5 0.5\n0 1 0 1.0 1.0 1.0\n3 0 1 2\n");
  const PointCloud cloud = adaseg::read_point_cloud(path);
  ASSERT_NE(cloud.find_property("green"), nullptr);
  EXPECT_EQ(cloud.find_property("red")->values, (std::vector<double>{128, 128, 255}));
  EXPECT_EQ(cloud.find_property("green")->values, (std::vector<double>{255, 128, 255}));
  EXPECT_EQ(cloud.find_property("blue")->values, (std::vector<double>{0, 128, 255}));
}
