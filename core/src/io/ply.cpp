// PLY reading (ASCII, binary little and big endian) and writing (ASCII, binary little endian).
#include "adaseg/io/atomic_file.hpp"
#include "adaseg/io/read_point_cloud.hpp"

#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace adaseg {

using namespace io_text;

namespace {

// ----------------------------------------------------------------------------- scalar types

std::size_t type_size(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Float64: return 8;
  }
  return 0;
}

bool is_integer(ScalarType type) {
  return type != ScalarType::Float32 && type != ScalarType::Float64;
}

// Both the original PLY names and the sized ones.
bool type_from_name(std::string_view name, ScalarType& type) {
  struct Entry {
    const char* name;
    ScalarType type;
  };
  static const Entry entries[] = {
      {"char", ScalarType::Int8},       {"int8", ScalarType::Int8},
      {"uchar", ScalarType::UInt8},     {"uint8", ScalarType::UInt8},
      {"short", ScalarType::Int16},     {"int16", ScalarType::Int16},
      {"ushort", ScalarType::UInt16},   {"uint16", ScalarType::UInt16},
      {"int", ScalarType::Int32},       {"int32", ScalarType::Int32},
      {"uint", ScalarType::UInt32},     {"uint32", ScalarType::UInt32},
      {"float", ScalarType::Float32},   {"float32", ScalarType::Float32},
      {"double", ScalarType::Float64},  {"float64", ScalarType::Float64},
  };
  for (const auto& e : entries)
    if (name == e.name) {
      type = e.type;
      return true;
    }
  return false;
}

// The original names, which every PLY reader understands.
const char* ply_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::Int8: return "char";
    case ScalarType::UInt8: return "uchar";
    case ScalarType::Int16: return "short";
    case ScalarType::UInt16: return "ushort";
    case ScalarType::Int32: return "int";
    case ScalarType::UInt32: return "uint";
    case ScalarType::Float32: return "float";
    case ScalarType::Float64: return "double";
  }
  return "?";
}

void integer_range(ScalarType type, double& low, double& high) {
  switch (type) {
    case ScalarType::Int8: low = -128.0; high = 127.0; return;
    case ScalarType::UInt8: low = 0.0; high = 255.0; return;
    case ScalarType::Int16: low = -32768.0; high = 32767.0; return;
    case ScalarType::UInt16: low = 0.0; high = 65535.0; return;
    case ScalarType::Int32: low = -2147483648.0; high = 2147483647.0; return;
    case ScalarType::UInt32: low = 0.0; high = 4294967295.0; return;
    default: low = -HUGE_VAL; high = HUGE_VAL; return;
  }
}

// Brings a parsed ASCII number to what the declared type can hold; false if it cannot.
bool fit_to_type(ScalarType type, double& value) {
  if (type == ScalarType::Float64) return true;
  if (type == ScalarType::Float32) {
    const float f = static_cast<float>(value);
    if (std::isinf(f) && std::isfinite(value)) return false;
    value = f;
    return true;
  }
  double low, high;
  integer_range(type, low, high);
  return std::isfinite(value) && value == std::floor(value) && value >= low && value <= high;
}

template <typename T>
double load_as(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return static_cast<double>(value);
}

// One value of that type from its bytes in the file, byte-swapped if the file's order differs.
double load_scalar(ScalarType type, const unsigned char* p, bool swap) {
  unsigned char buffer[8];
  const std::size_t n = type_size(type);
  if (swap) {
    for (std::size_t i = 0; i < n; ++i) buffer[i] = p[n - 1 - i];
    p = buffer;
  }
  switch (type) {
    case ScalarType::Int8: return load_as<std::int8_t>(p);
    case ScalarType::UInt8: return load_as<std::uint8_t>(p);
    case ScalarType::Int16: return load_as<std::int16_t>(p);
    case ScalarType::UInt16: return load_as<std::uint16_t>(p);
    case ScalarType::Int32: return load_as<std::int32_t>(p);
    case ScalarType::UInt32: return load_as<std::uint32_t>(p);
    case ScalarType::Float32: return load_as<float>(p);
    case ScalarType::Float64: return load_as<double>(p);
  }
  return 0.0;
}

// ----------------------------------------------------------------------------- header

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Property {
  std::string name;
  ScalarType type = ScalarType::Float32;  // a list's item type
  bool is_list = false;
  ScalarType count_type = ScalarType::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;
  std::size_t data_first_line = 0;
};

Header parse_header(const std::string& path, std::string_view text) {
  auto fail = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };
  Lines lines(text);
  std::string_view line;
  lines.next(line);
  while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
  if (line != "ply")
    throw InputError(path + ": not a PLY file (the first line is " + quoted(line) +
                     ", not 'ply')");

  Header header;
  bool have_format = false;
  bool ended = false;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    const auto tokens = split(line);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (tokens.size() != 1) throw fail(n, "unexpected text after end_header");
      ended = true;
      break;
    }
    if (keyword == "format") {
      if (have_format) throw fail(n, "a second format line");
      if (tokens.size() != 3) throw fail(n, "expected 'format <encoding> 1.0'");
      if (tokens[1] == "ascii")
        header.format = Format::Ascii;
      else if (tokens[1] == "binary_little_endian")
        header.format = Format::BinaryLittleEndian;
      else if (tokens[1] == "binary_big_endian")
        header.format = Format::BinaryBigEndian;
      else
        throw fail(n, "unknown format " + quoted(tokens[1]) +
                          " (expected ascii, binary_little_endian or binary_big_endian)");
      have_format = true;
    } else if (keyword == "element") {
      if (tokens.size() != 3) throw fail(n, "expected 'element <name> <count>'");
      Element element;
      element.name = std::string(tokens[1]);
      element.line = n;
      const auto count = tokens[2];
      if (!parse_integer(count, element.count))
        throw fail(n, "element '" + element.name + "' has an invalid count " + quoted(count));
      for (const auto& other : header.elements)
        if (other.name == element.name) throw fail(n, "a second '" + element.name + "' element");
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) throw fail(n, "a property before any element");
      Element& element = header.elements.back();
      Property property;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5)
          throw fail(n, "expected 'property list <count type> <item type> <name>'");
        if (!type_from_name(tokens[2], property.count_type))
          throw fail(n, "unknown property type " + quoted(tokens[2]));
        if (!is_integer(property.count_type))
          throw fail(n, "list count type " + quoted(tokens[2]) + " is not an integer type");
        if (!type_from_name(tokens[3], property.type))
          throw fail(n, "unknown property type " + quoted(tokens[3]));
        property.is_list = true;
        property.name = std::string(tokens[4]);
      } else {
        if (tokens.size() != 3) throw fail(n, "expected 'property <type> <name>'");
        if (!type_from_name(tokens[1], property.type))
          throw fail(n, "unknown property type " + quoted(tokens[1]));
        property.name = std::string(tokens[2]);
      }
      if (!is_ply_name(property.name))
        throw fail(n, "property name " + quoted(property.name) + " holds a control character");
      for (const auto& other : element.properties)
        if (other.name == property.name)
          throw fail(n, "a second property '" + property.name + "' in element '" +
                            element.name + "'");
      element.properties.push_back(std::move(property));
    } else {
      throw fail(n, "unexpected header line " + quoted(line));
    }
  }
  if (!ended) throw InputError(path + ": the PLY header has no end_header line");
  if (!have_format) throw InputError(path + ": the PLY header has no format line");
  header.data_offset = lines.offset();
  header.data_first_line = lines.number() + 1;
  return header;
}

// Refuses binary counts the data cannot possibly hold, before anything is allocated for them:
// every element needs at least its scalars and its lists' counts. (ASCII data is never
// allocated by the declared count: it grows with the rows actually read.)
void check_binary_counts(const std::string& path, const Header& header, std::size_t data_size) {
  std::uint64_t available = data_size;
  for (const Element& element : header.elements) {
    std::uint64_t minimum = 0;
    for (const Property& p : element.properties)
      minimum += type_size(p.is_list ? p.count_type : p.type);
    if (minimum == 0 || element.count == 0) continue;
    const std::uint64_t fits = available / minimum;
    if (element.count > fits)
      throw InputError(path + ": truncated binary data: the header declares " +
                       std::to_string(element.count) + " '" + element.name +
                       "' elements of at least " + std::to_string(minimum) +
                       " bytes, but the data ends within " + element.name + " " +
                       std::to_string(fits) + " (" + std::to_string(data_size) +
                       " bytes after the header)");
    available -= element.count * minimum;
  }
}

// Where the vertex element's values go: one column per scalar property, in file order.
struct VertexColumns {
  std::size_t element = 0;                // index of the vertex element
  std::vector<int> column_of_property;    // -1 for list properties, which are skipped
  std::vector<std::vector<double>> columns;
};

// ----------------------------------------------------------------------------- ASCII data

void read_ascii(const std::string& path, std::string_view text, const Header& header,
                VertexColumns& vertex) {
  Lines lines(text, header.data_offset, header.data_first_line);
  std::string_view line;
  const std::size_t reserve_cap = std::size_t{1} << 20;  // grow beyond this only as rows arrive

  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    if (element.properties.empty()) continue;
    const bool is_vertex = e == vertex.element;
    if (is_vertex) {
      // Never by the declared count alone: a row takes at least two bytes.
      const std::uint64_t rows = std::min<std::uint64_t>(
          element.count, std::min<std::uint64_t>(reserve_cap, text.size() / 2));
      for (auto& column : vertex.columns) column.reserve(static_cast<std::size_t>(rows));
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      if (!lines.next_nonblank(line))
        throw InputError(path + ": truncated: the header declares " +
                         std::to_string(element.count) + " '" + element.name +
                         "' elements, but the file ends after " + std::to_string(i) +
                         " of them (line " + std::to_string(lines.number()) + ")");
      const std::size_t n = lines.number();
      auto fail = [&](const std::string& what) -> InputError {
        return line_error(path, n, element.name + " " + std::to_string(i) + ": " + what);
      };
      Tokens tokens(line);
      std::string_view token;
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        if (!tokens.next(token))
          throw fail("too few values (no value for '" + property.name + "')");
        double value = 0;
        if (property.is_list) {
          if (!detail::parse_double(token, value) || !fit_to_type(property.count_type, value))
            throw fail("list '" + property.name + "' has an invalid count " + quoted(token));
          for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(value); ++k) {
            double item = 0;
            if (!tokens.next(token))
              throw fail("list '" + property.name + "' has fewer than its " +
                         std::to_string(static_cast<std::uint64_t>(value)) + " items");
            if (!detail::parse_double(token, item) || !fit_to_type(property.type, item))
              throw fail("list '" + property.name + "': " + quoted(token) + " is not a valid " +
                         ply_type_name(property.type));
          }
          continue;
        }
        if (!detail::parse_double(token, value) || !fit_to_type(property.type, value))
          throw fail("'" + property.name + "': " + quoted(token) + " is not a valid " +
                     ply_type_name(property.type));
        if (is_vertex) vertex.columns[vertex.column_of_property[p]].push_back(value);
      }
      if (!tokens.at_end()) throw fail("more values than the header's properties");
    }
  }
  if (lines.next_nonblank(line))
    throw line_error(path, lines.number(), "more data than the header declares");
}

// ----------------------------------------------------------------------------- binary data

void read_binary(const std::string& path, std::string_view text, const Header& header,
                 VertexColumns& vertex) {
  const bool file_little = header.format == Format::BinaryLittleEndian;
  const bool swap = file_little != host_is_little_endian();
  const auto* data = reinterpret_cast<const unsigned char*>(text.data()) + header.data_offset;
  const std::size_t size = text.size() - header.data_offset;
  std::size_t pos = 0;

  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const bool is_vertex = e == vertex.element;
    const bool has_list = std::any_of(element.properties.begin(), element.properties.end(),
                                      [](const Property& p) { return p.is_list; });
    std::size_t record = 0;
    for (const Property& p : element.properties) record += type_size(p.type);

    if (is_vertex)
      for (auto& column : vertex.columns) column.resize(static_cast<std::size_t>(element.count));

    if (!has_list && !is_vertex) {
      // Fixed-size records: skip the whole element at once.
      if (record > 0 && element.count > (size - pos) / record)
        throw InputError(path + ": truncated binary data: the file ends within " + element.name +
                         " " + std::to_string((size - pos) / record) + " of " +
                         std::to_string(element.count));
      pos += static_cast<std::size_t>(element.count) * record;
      continue;
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      auto truncated = [&]() -> InputError {
        return InputError(path + ": truncated binary data: the file ends within " +
                          element.name + " " + std::to_string(i) + " of " +
                          std::to_string(element.count));
      };
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        if (property.is_list) {
          const std::size_t count_size = type_size(property.count_type);
          if (size - pos < count_size) throw truncated();
          const double count = load_scalar(property.count_type, data + pos, swap);
          pos += count_size;
          if (count < 0)
            throw InputError(path + ": " + element.name + " " + std::to_string(i) + ": list '" +
                             property.name + "' has a negative count");
          const std::uint64_t items = static_cast<std::uint64_t>(count);
          const std::size_t item_size = type_size(property.type);
          if (items > (size - pos) / item_size) throw truncated();
          pos += static_cast<std::size_t>(items) * item_size;
          continue;
        }
        const std::size_t n = type_size(property.type);
        if (size - pos < n) throw truncated();
        if (is_vertex)
          vertex.columns[vertex.column_of_property[p]][static_cast<std::size_t>(i)] =
              load_scalar(property.type, data + pos, swap);
        pos += n;
      }
    }
  }
  // Bytes after the last element are ignored, as other readers do.
}

}  // namespace

PointCloud read_ply(const std::string& path) { return parse_ply(detail::read_file_contents(path), path); }

PointCloud parse_ply(std::string_view text, const std::string& path) {
  if (text.empty()) throw InputError(path + ": empty file");
  const Header header = parse_header(path, text);

  VertexColumns vertex;
  bool found = false;
  for (std::size_t e = 0; e < header.elements.size(); ++e)
    if (header.elements[e].name == "vertex") {
      vertex.element = e;
      found = true;
    }
  if (!found) throw InputError(path + ": the PLY header declares no 'vertex' element");
  const Element& element = header.elements[vertex.element];
  int axis_property[3] = {-1, -1, -1};
  const char* axis_names[3] = {"x", "y", "z"};
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    if (property.is_list) {
      vertex.column_of_property.push_back(-1);
      for (int a = 0; a < 3; ++a)
        if (property.name == axis_names[a])
          throw line_error(path, element.line,
                           "vertex property '" + property.name + "' is a list, not a coordinate");
      continue;
    }
    for (int a = 0; a < 3; ++a)
      if (property.name == axis_names[a]) axis_property[a] = static_cast<int>(p);
    vertex.column_of_property.push_back(static_cast<int>(vertex.columns.size()));
    vertex.columns.emplace_back();
  }
  for (int a = 0; a < 3; ++a)
    if (axis_property[a] < 0)
      throw line_error(path, element.line,
                       std::string("the vertex element has no '") + axis_names[a] + "' property");

  if (header.format == Format::Ascii) {
    read_ascii(path, text, header, vertex);
  } else {
    check_binary_counts(path, header, text.size() - header.data_offset);
    read_binary(path, text, header, vertex);
  }

  PointCloud cloud;
  const std::size_t n = static_cast<std::size_t>(element.count);
  cloud.positions.resize(static_cast<Eigen::Index>(n), 3);
  bool all_float32 = true;
  for (int a = 0; a < 3; ++a) {
    const std::size_t p = static_cast<std::size_t>(axis_property[a]);
    all_float32 = all_float32 && element.properties[p].type == ScalarType::Float32;
    auto& column = vertex.columns[vertex.column_of_property[p]];
    for (std::size_t i = 0; i < n; ++i) cloud.positions(static_cast<Eigen::Index>(i), a) = column[i];
    std::vector<double>().swap(column);
  }
  cloud.position_type = all_float32 ? ScalarType::Float32 : ScalarType::Float64;
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    if (property.is_list || static_cast<int>(p) == axis_property[0] ||
        static_cast<int>(p) == axis_property[1] || static_cast<int>(p) == axis_property[2])
      continue;
    cloud.properties.push_back(
        {property.name, property.type, std::move(vertex.columns[vertex.column_of_property[p]])});
  }
  return cloud;
}

// ----------------------------------------------------------------------------- writing

namespace {

struct Column {
  std::string name;
  ScalarType type;
  const double* values;  // of a position column: stride 3 (row-major positions)
  std::size_t stride;
};

[[noreturn]] void unrepresentable(const std::string& path, const Column& column, std::size_t i,
                                  double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  throw std::invalid_argument(path + ": cannot write point " + std::to_string(i) + ": '" +
                              column.name + "' value " + std::string(text, result.ptr) +
                              " does not fit its type " + ply_type_name(column.type));
}

template <typename T>
void append_bytes(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (!host_is_little_endian()) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

void append_binary(std::string& out, ScalarType type, double v) {
  switch (type) {
    case ScalarType::Int8: append_bytes(out, static_cast<std::int8_t>(v)); break;
    case ScalarType::UInt8: append_bytes(out, static_cast<std::uint8_t>(v)); break;
    case ScalarType::Int16: append_bytes(out, static_cast<std::int16_t>(v)); break;
    case ScalarType::UInt16: append_bytes(out, static_cast<std::uint16_t>(v)); break;
    case ScalarType::Int32: append_bytes(out, static_cast<std::int32_t>(v)); break;
    case ScalarType::UInt32: append_bytes(out, static_cast<std::uint32_t>(v)); break;
    case ScalarType::Float32: append_bytes(out, static_cast<float>(v)); break;
    case ScalarType::Float64: append_bytes(out, v); break;
  }
}

// Shortest text that reads back as the same value of that type.
void append_text(std::string& out, ScalarType type, double v) {
  char text[40];
  std::to_chars_result result;
  if (type == ScalarType::Float64)
    result = std::to_chars(text, text + sizeof text, v);
  else if (type == ScalarType::Float32)
    result = std::to_chars(text, text + sizeof text, static_cast<float>(v));
  else
    result = std::to_chars(text, text + sizeof text, static_cast<long long>(v));
  out.append(text, result.ptr);
}

// Whether v can be stored in that type without changing it (floats: without overflowing).
bool writable(ScalarType type, double v) {
  if (type == ScalarType::Float64) return true;
  if (type == ScalarType::Float32)
    return !std::isfinite(v) || std::fabs(v) <= std::numeric_limits<float>::max();
  double low, high;
  integer_range(type, low, high);
  return std::isfinite(v) && v == std::floor(v) && v >= low && v <= high;
}

}  // namespace

void write_ply(const std::string& path, const PointCloud& cloud, PlyEncoding encoding) {
  const std::size_t n = cloud.size();
  std::vector<Column> columns;
  // An empty cloud has no storage, and an offset from a null pointer is undefined (found by
  // fuzzing): its columns point into a dummy row, never read.
  static const double no_positions[3] = {0, 0, 0};
  const double* positions = n ? cloud.positions.data() : no_positions;
  columns.push_back({"x", cloud.position_type, positions, 3});
  columns.push_back({"y", cloud.position_type, positions + 1, 3});
  columns.push_back({"z", cloud.position_type, positions + 2, 3});
  for (const PointProperty& property : cloud.properties) {
    if (!is_ply_name(property.name))
      throw std::invalid_argument(path + ": property name " + quoted(property.name) +
                                  " cannot be written to PLY (empty, or holding spaces or control characters)");
    for (const Column& other : columns)
      if (other.name == property.name)
        throw std::invalid_argument(path + ": two properties named '" + property.name + "'");
    if (property.values.size() != n)
      throw std::invalid_argument(path + ": property '" + property.name + "' has " +
                                  std::to_string(property.values.size()) + " values for " +
                                  std::to_string(n) + " points");
    columns.push_back({property.name, property.type, property.values.data(), 1});
  }

  std::string header = "ply\n";
  header += encoding == PlyEncoding::Ascii ? "format ascii 1.0\n"
                                           : "format binary_little_endian 1.0\n";
  header += "comment written by adaseg\n";
  header += "element vertex " + std::to_string(n) + "\n";
  for (const Column& column : columns)
    header += std::string("property ") + ply_type_name(column.type) + " " + column.name + "\n";
  header += "end_header\n";

  AtomicFile file(path);
  std::ostream& out = file.stream();
  out.write(header.data(), static_cast<std::streamsize>(header.size()));

  std::string buffer;
  const std::size_t flush_at = std::size_t{1} << 20;
  buffer.reserve(flush_at + 4096);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Column& column = columns[c];
      const double v = column.values[i * column.stride];
      if (!writable(column.type, v)) unrepresentable(path, column, i, v);
      if (encoding == PlyEncoding::Ascii) {
        if (c) buffer += ' ';
        append_text(buffer, column.type, v);
      } else {
        append_binary(buffer, column.type, v);
      }
    }
    if (encoding == PlyEncoding::Ascii) buffer += '\n';
    if (buffer.size() >= flush_at) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  file.commit();
}

}  // namespace adaseg
