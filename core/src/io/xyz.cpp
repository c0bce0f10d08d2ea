// Delimited text point clouds (.xyz, .txt, .csv): one point per line, columns separated by
// whitespace or commas, '#' comments, an optional header line of column names.
#include "adaseg/io/read_point_cloud.hpp"

#include "text.hpp"

#include <cctype>
#include <string_view>
#include <vector>

namespace adaseg {

using namespace io_text;

namespace {

std::string_view unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

// The fields of a line: split on commas if it has any (each field trimmed, empty ones kept so
// that they can be refused), otherwise on runs of whitespace.
std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> out;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      const auto stop = comma == std::string_view::npos ? line.size() : comma;
      out.push_back(unquote(trim(line.substr(start, stop - start))));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return out;
  }
  for (const auto token : split(line)) out.push_back(unquote(token));
  return out;
}

// Columns may hold UTF-8 (names above all): messages keep its bytes.
std::string quoted_utf8(std::string_view text) { return quoted(text, /*keep_non_ascii=*/true); }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

PointCloud read_xyz(const std::string& path) { return parse_xyz(detail::read_file_contents(path), path); }

PointCloud parse_xyz(std::string_view text, const std::string& path) {
  if (text.empty()) throw InputError(path + ": empty file");
  auto fail = [&](std::size_t line, const std::string& what) {
    return line_error(path, line, what);
  };

  std::vector<std::string> names;            // per column, from the header if there is one
  bool have_header = false;
  std::size_t first_line = 0;                // the header, or the first data row
  std::vector<std::vector<double>> columns;  // per column, per point
  std::size_t rows = 0;

  const bool bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0;  // UTF-8 byte order mark
  Lines lines(text, bom ? 3 : 0);
  std::string_view raw;
  while (lines.next(raw)) {
    const std::size_t number = lines.number();
    std::size_t k = 0;
    if (!looks_like_text(raw, k))
      throw fail(number, "binary data (byte " +
                             std::to_string(static_cast<unsigned char>(raw[k])) + " in column " +
                             std::to_string(k + 1) + "), not a text point file");
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = fields_of(line);

    if (first_line == 0) {
      first_line = number;
      bool any_number = false;
      double v;
      for (auto f : fields) any_number = any_number || detail::parse_double(f, v);
      if (!any_number) {
        // A header of column names.
        have_header = true;
        for (std::size_t c = 0; c < fields.size(); ++c) {
          if (fields[c].empty())
            throw fail(number, "header column " + std::to_string(c + 1) + " has no name");
          // "point id" becomes the property point_id: PLY names hold no spaces (and no
          // control bytes, which looks_like_text has refused), and what is read is written.
          std::string name(fields[c]);
          for (char& ch : name)
            if (is_blank(ch)) ch = '_';
          for (const auto& other : names)
            if (other == name) throw fail(number, "two columns named " + quoted_utf8(name));
          names.push_back(std::move(name));
        }
        columns.resize(names.size());
        continue;
      }
      if (fields.size() < 3)
        throw fail(number, std::to_string(fields.size()) +
                               " values; need at least 3 columns (x y z)");
      for (std::size_t c = 0; c < fields.size(); ++c)
        names.push_back(c == 0 ? "x" : c == 1 ? "y" : c == 2 ? "z" : "column_" + std::to_string(c));
      columns.resize(names.size());
    }

    if (fields.size() != columns.size())
      throw fail(number, std::to_string(fields.size()) + " values, but " +
                             (have_header ? "the header on line " : "the first row, line ") +
                             std::to_string(first_line) + ", has " +
                             std::to_string(columns.size()) + " columns");
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double value = 0;
      if (fields[c].empty()) throw fail(number, "column " + std::to_string(c + 1) + " is empty");
      if (!detail::parse_double(fields[c], value))
        throw fail(number, "column " + std::to_string(c + 1) + ": " + quoted_utf8(fields[c]) +
                               " is not a number");
      columns[c].push_back(value);
    }
    ++rows;
  }
  if (first_line == 0) throw InputError(path + ": no data (only blank or comment lines)");

  int axis[3] = {-1, -1, -1};
  const char* axis_names[3] = {"x", "y", "z"};
  for (std::size_t c = 0; c < names.size(); ++c)
    for (int a = 0; a < 3; ++a)
      if (lower(names[c]) == axis_names[a]) {
        if (axis[a] >= 0)
          throw fail(first_line, std::string("two columns named '") + axis_names[a] + "'");
        axis[a] = static_cast<int>(c);
      }
  for (int a = 0; a < 3; ++a)
    if (axis[a] < 0)
      throw fail(first_line, std::string("the header names no '") + axis_names[a] +
                                 "' column (a header must name x, y and z)");
  if (rows == 0) throw InputError(path + ": a header but no data rows");

  PointCloud cloud;
  cloud.position_type = ScalarType::Float64;
  cloud.positions.resize(static_cast<Eigen::Index>(rows), 3);
  for (int a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < rows; ++i)
      cloud.positions(static_cast<Eigen::Index>(i), a) = columns[axis[a]][i];
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (static_cast<int>(c) == axis[0] || static_cast<int>(c) == axis[1] ||
        static_cast<int>(c) == axis[2])
      continue;
    cloud.set_property(names[c], ScalarType::Float64, std::move(columns[c]));
  }
  return cloud;
}

}  // namespace adaseg
