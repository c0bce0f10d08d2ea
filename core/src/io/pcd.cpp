// PCD (Point Cloud Library) reading: header versions 0.5 to 0.7, DATA ascii and binary.
#include "adaseg/io/read_point_cloud.hpp"

#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace adaseg {

using namespace io_text;

namespace {

// One PCD field: TYPE letter and SIZE in bytes, COUNT values per point.
struct Field {
  std::string name;
  char type = 'F';
  std::size_t size = 4;
  std::size_t count = 1;
  ScalarType stored = ScalarType::Float32;  // how its values are kept
  bool packed_colour = false;               // rgb / rgba: four bytes, unpacked after reading
  bool padding = false;                     // "_": skipped
};

// Reads one binary value (little endian, as PCL writes it on every platform in use).
double load_value(const Field& field, const unsigned char* p) {
  unsigned char bytes[8];
  std::memcpy(bytes, p, field.size);
  if (!host_is_little_endian()) std::reverse(bytes, bytes + field.size);
  auto as = [&bytes](auto value) {
    std::memcpy(&value, bytes, sizeof value);
    return static_cast<double>(value);
  };
  if (field.packed_colour) return as(std::uint32_t{});
  switch (field.type) {
    case 'F': return field.size == 4 ? as(float{}) : as(double{});
    case 'I':
      switch (field.size) {
        case 1: return as(std::int8_t{});
        case 2: return as(std::int16_t{});
        case 4: return as(std::int32_t{});
        default: return as(std::int64_t{});
      }
    default:
      switch (field.size) {
        case 1: return as(std::uint8_t{});
        case 2: return as(std::uint16_t{});
        case 4: return as(std::uint32_t{});
        default: return as(std::uint64_t{});
      }
  }
}

// Parses one ASCII value of the field; false if it is not a number its type can hold.
bool parse_value(const Field& field, std::string_view token, double& value) {
  if (!detail::parse_double(token, value)) return false;
  if (field.packed_colour && field.type == 'F') {
    // A packed colour written as the float whose bits are the colour.
    const float f = static_cast<float>(value);
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    value = bits;
    return true;
  }
  if (field.type == 'F') {
    if (field.size == 4) {
      const float f = static_cast<float>(value);
      if (std::isinf(f) && std::isfinite(value)) return false;
      value = f;
    }
    return true;
  }
  if (!std::isfinite(value) || value != std::floor(value)) return false;
  const int bits = 8 * static_cast<int>(field.size);
  if (field.type == 'U') return value >= 0 && value < std::ldexp(1.0, bits);
  const double half = std::ldexp(1.0, bits - 1);
  if (value < -half || value >= half) return false;
  // A packed colour stored as a signed integer: keep its bits.
  if (field.packed_colour)
    value = static_cast<std::uint32_t>(static_cast<std::int32_t>(value));
  return true;
}

ScalarType stored_type(char type, std::size_t size) {
  if (type == 'F') return size == 4 ? ScalarType::Float32 : ScalarType::Float64;
  if (type == 'I')
    return size == 1 ? ScalarType::Int8
         : size == 2 ? ScalarType::Int16
         : size == 4 ? ScalarType::Int32
                     : ScalarType::Float64;  // 64-bit integers: exact up to 2^53
  return size == 1 ? ScalarType::UInt8
       : size == 2 ? ScalarType::UInt16
       : size == 4 ? ScalarType::UInt32
                   : ScalarType::Float64;
}

}  // namespace

PointCloud read_pcd(const std::string& path) { return parse_pcd(detail::read_file_contents(path), path); }

PointCloud parse_pcd(std::string_view text, const std::string& path) {
  if (text.empty()) throw InputError(path + ": empty file");
  auto fail_line = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };

  // ---------------------------------------------------------------- header
  std::vector<std::string_view> names, sizes, types, counts;
  std::size_t names_line = 0, sizes_line = 0, types_line = 0, counts_line = 0;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false, have_keyword = false;
  std::size_t points_line = 0;
  std::string data_kind;
  std::size_t data_line = 0;
  Lines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t line_number = lines.number();
    const auto tokens = split(line);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    const std::vector<std::string_view> values(tokens.begin() + 1, tokens.end());
    auto one_count = [&](std::uint64_t& value) {
      if (values.size() != 1 || !parse_integer(values[0], value))
        throw fail_line(line_number, std::string(key) + " needs one non-negative integer");
    };
    // A per-field list, kept with its line for the messages about it.
    auto keep_list = [&](std::vector<std::string_view>& list, std::size_t& list_line) {
      list = values;
      list_line = line_number;
    };
    if (key == "VERSION") {
    } else if (key == "FIELDS" || key == "COLUMNS") {
      keep_list(names, names_line);
    } else if (key == "SIZE") {
      keep_list(sizes, sizes_line);
    } else if (key == "TYPE") {
      keep_list(types, types_line);
    } else if (key == "COUNT") {
      keep_list(counts, counts_line);
    } else if (key == "WIDTH") {
      one_count(width);
      have_width = true;
    } else if (key == "HEIGHT") {
      one_count(height);
    } else if (key == "POINTS") {
      one_count(points);
      have_points = true;
      points_line = line_number;
    } else if (key == "VIEWPOINT") {
      if (values.size() != 7 || !std::all_of(values.begin(), values.end(), is_number))
        throw fail_line(line_number, "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
    } else if (key == "DATA") {
      if (values.size() != 1) throw fail_line(line_number, "expected 'DATA ascii' or 'DATA binary'");
      data_kind = std::string(values[0]);
      data_line = line_number;
      have_keyword = true;
      break;
    } else if (!have_keyword) {
      throw InputError(path + ": not a PCD file (line " + std::to_string(line_number) +
                       " starts with " + quoted(key) + ", not a PCD header keyword)");
    } else {
      throw fail_line(line_number, "unknown PCD header keyword " + quoted(key));
    }
    have_keyword = true;
  }
  if (!have_keyword) throw InputError(path + ": not a PCD file (no header found)");
  if (data_kind.empty()) throw InputError(path + ": the PCD header has no DATA line");
  if (data_kind == "binary_compressed")
    throw fail_line(data_line, "DATA binary_compressed is not supported; save the cloud as "
                               "'binary' or 'ascii' PCD (e.g. with pcl_convert_pcd_ascii_binary) "
                               "or as PLY");
  if (data_kind != "ascii" && data_kind != "binary")
    throw fail_line(data_line, "unknown DATA encoding " + quoted(data_kind) +
                                   " (expected ascii or binary)");
  if (names.empty()) throw InputError(path + ": the PCD header has no FIELDS line");
  if (sizes.size() != names.size())
    throw fail_line(sizes_line ? sizes_line : names_line,
                    "SIZE has " + std::to_string(sizes.size()) + " entries for " +
                        std::to_string(names.size()) + " FIELDS");
  if (types.size() != names.size())
    throw fail_line(types_line ? types_line : names_line,
                    "TYPE has " + std::to_string(types.size()) + " entries for " +
                        std::to_string(names.size()) + " FIELDS");
  if (counts_line && counts.size() != names.size())
    throw fail_line(counts_line, "COUNT has " + std::to_string(counts.size()) + " entries for " +
                                     std::to_string(names.size()) + " FIELDS");

  std::vector<Field> fields(names.size());
  for (std::size_t f = 0; f < names.size(); ++f) {
    Field& field = fields[f];
    field.name = std::string(names[f]);
    if (!is_ply_name(field.name))
      throw fail_line(names_line, "field name " + quoted(field.name) + " holds a control character");
    field.padding = field.name == "_";
    std::uint64_t size = 0, count = 1;
    if (!parse_integer(sizes[f], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      throw fail_line(sizes_line, "field '" + field.name + "' has an unsupported SIZE " +
                                      quoted(sizes[f]) + " (expected 1, 2, 4 or 8)");
    if (counts_line && (!parse_integer(counts[f], count) || count == 0 || count > 100000))
      throw fail_line(counts_line,
                      "field '" + field.name + "' has an invalid COUNT " + quoted(counts[f]));
    if (types[f].size() != 1 || std::string_view("FIU").find(types[f][0]) == std::string_view::npos)
      throw fail_line(types_line, "field '" + field.name + "' has an unknown TYPE " +
                                      quoted(types[f]) + " (expected F, I or U)");
    field.type = types[f][0];
    field.size = static_cast<std::size_t>(size);
    field.count = static_cast<std::size_t>(count);
    if (field.type == 'F' && field.size != 4 && field.size != 8)
      throw fail_line(sizes_line, "field '" + field.name + "': TYPE F needs SIZE 4 or 8, not " +
                                      std::to_string(field.size));
    field.stored = stored_type(field.type, field.size);
    field.packed_colour = (field.name == "rgb" || field.name == "rgba") && field.count == 1 &&
                          field.size == 4;
    if (!field.padding)
      for (std::size_t g = 0; g < f; ++g)
        if (fields[g].name == field.name)
          throw fail_line(names_line, "two fields named '" + field.name + "'");
  }
  int axis[3] = {-1, -1, -1};
  const char* axis_names[3] = {"x", "y", "z"};
  for (std::size_t f = 0; f < fields.size(); ++f)
    for (int a = 0; a < 3; ++a)
      if (fields[f].name == axis_names[a]) {
        if (fields[f].count != 1)
          throw fail_line(counts_line, std::string("field '") + axis_names[a] + "' has COUNT " +
                                           std::to_string(fields[f].count) + ", expected 1");
        axis[a] = static_cast<int>(f);
      }
  for (int a = 0; a < 3; ++a)
    if (axis[a] < 0)
      throw fail_line(names_line, std::string("no '") + axis_names[a] + "' field (FIELDS must "
                                                                       "include x y z)");

  if (!have_points && !have_width)
    throw InputError(path + ": the PCD header has neither POINTS nor WIDTH");
  if (have_width) {
    if (height != 0 && width > UINT64_MAX / height)
      throw InputError(path + ": WIDTH x HEIGHT overflows");
    if (!have_points) {
      points = width * height;
    } else if (points != width * height) {
      throw fail_line(points_line, "POINTS " + std::to_string(points) +
                                       " does not match WIDTH x HEIGHT = " +
                                       std::to_string(width) + " x " + std::to_string(height));
    }
  }

  std::size_t values_per_point = 0, record = 0;
  for (const Field& field : fields) {
    values_per_point += field.count;
    record += field.count * field.size;
  }
  const std::size_t data_size = text.size() - lines.offset();
  // Binary records are fixed: refuse a count the data cannot hold before allocating for it.
  // (ASCII columns grow with the rows actually read.)
  if (data_kind == "binary" && points > data_size / record)
    throw InputError(path + ": truncated binary data: the header declares " +
                     std::to_string(points) + " points of " + std::to_string(record) +
                     " bytes, but the data ends within point " + std::to_string(data_size / record) +
                     " (" + std::to_string(data_size) + " bytes after the header)");

  // ---------------------------------------------------------------- data
  // One column per kept value: field f, element k.
  struct Target {
    std::size_t field;
    std::string name;
    ScalarType type;
  };
  std::vector<Target> targets;
  std::vector<std::vector<int>> column_of(fields.size());  // [field][element] -> column or -1
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const Field& field = fields[f];
    for (std::size_t k = 0; k < field.count; ++k) {
      if (field.padding) {
        column_of[f].push_back(-1);
        continue;
      }
      column_of[f].push_back(static_cast<int>(targets.size()));
      targets.push_back({f, field.count == 1 ? field.name : field.name + "_" + std::to_string(k),
                         field.stored});
    }
  }
  const std::size_t n = static_cast<std::size_t>(points);
  std::vector<std::vector<double>> columns(targets.size());

  if (data_kind == "binary") {
    for (auto& column : columns) column.resize(n);
    const auto* data = reinterpret_cast<const unsigned char*>(text.data()) + lines.offset();
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* p = data + i * record;
      for (std::size_t f = 0; f < fields.size(); ++f)
        for (std::size_t k = 0; k < fields[f].count; ++k, p += fields[f].size)
          if (column_of[f][k] >= 0) columns[column_of[f][k]][i] = load_value(fields[f], p);
    }
  } else {
    const std::size_t cap = std::size_t{1} << 20;
    // Never by the declared count alone: a row takes at least two bytes.
    for (auto& column : columns) column.reserve(std::min({n, cap, data_size / 2}));
    std::size_t i = 0;
    while (lines.next(line)) {
      const std::size_t line_number = lines.number();
      const auto tokens = split(line);
      if (tokens.empty()) continue;
      if (i == n)
        throw fail_line(line_number, "more data rows than the header's " +
                                         std::to_string(n) + " POINTS");
      if (tokens.size() != values_per_point)
        throw fail_line(line_number, "point " + std::to_string(i) + ": " +
                                         std::to_string(tokens.size()) + " values, expected " +
                                         std::to_string(values_per_point));
      std::size_t t = 0;
      for (std::size_t f = 0; f < fields.size(); ++f)
        for (std::size_t k = 0; k < fields[f].count; ++k, ++t) {
          double value = 0;
          if (!parse_value(fields[f], tokens[t], value))
            throw fail_line(line_number, "point " + std::to_string(i) + ": field '" +
                                             fields[f].name + "': " + quoted(tokens[t]) +
                                             " is not a valid " + fields[f].type +
                                             std::to_string(fields[f].size) + " value");
          if (column_of[f][k] >= 0) columns[column_of[f][k]].push_back(value);
        }
      ++i;
    }
    if (i < n)
      throw truncated_error(path, n, "points", i, lines.number());
  }

  // ---------------------------------------------------------------- assemble
  PointCloud cloud;
  cloud.positions.resize(static_cast<Eigen::Index>(n), 3);
  bool all_float32 = true;
  for (int a = 0; a < 3; ++a) {
    const auto f = static_cast<std::size_t>(axis[a]);
    all_float32 = all_float32 && fields[f].stored == ScalarType::Float32;
    auto& column = columns[column_of[f][0]];
    for (std::size_t i = 0; i < n; ++i) cloud.positions(static_cast<Eigen::Index>(i), a) = column[i];
    std::vector<double>().swap(column);
  }
  cloud.position_type = all_float32 ? ScalarType::Float32 : ScalarType::Float64;
  for (std::size_t c = 0; c < targets.size(); ++c) {
    const std::size_t f = targets[c].field;
    if (static_cast<int>(f) == axis[0] || static_cast<int>(f) == axis[1] ||
        static_cast<int>(f) == axis[2])
      continue;
    if (fields[f].packed_colour) {
      // PCL packs colour as 0xAARRGGBB in the bits of a float or a uint32.
      std::vector<double> red(n), green(n), blue(n), alpha(n);
      for (std::size_t i = 0; i < n; ++i) {
        const auto bits = static_cast<std::uint32_t>(columns[c][i]);
        alpha[i] = (bits >> 24) & 0xffu;
        red[i] = (bits >> 16) & 0xffu;
        green[i] = (bits >> 8) & 0xffu;
        blue[i] = bits & 0xffu;
      }
      cloud.set_property("red", ScalarType::UInt8, std::move(red));
      cloud.set_property("green", ScalarType::UInt8, std::move(green));
      cloud.set_property("blue", ScalarType::UInt8, std::move(blue));
      if (fields[f].name == "rgba") cloud.set_property("alpha", ScalarType::UInt8, std::move(alpha));
      continue;
    }
    cloud.set_property(targets[c].name, targets[c].type, std::move(columns[c]));
  }
  return cloud;
}

}  // namespace adaseg
