// Text helpers shared by the readers (PLY, PCD, XYZ, OFF/OBJ/STL); private to the library.
//
// White space here is ' ', '\t', '\r', '\f' and '\v'. Not '\n': the readers take the text a line
// at a time (Lines), so a line never holds one, and where a whole file is looked at the caller
// says what a '\n' means.
#pragma once

#include "adaseg/io/read_point_cloud.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace adaseg::io_text {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline bool is_blank_line(std::string_view line) {
  return std::all_of(line.begin(), line.end(), is_blank);
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Whitespace-separated tokens of one line, taken one at a time.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}
  bool next(std::string_view& token) {
    while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
    if (pos_ >= line_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !is_blank(line_[pos_])) ++pos_;
    token = line_.substr(start, pos_ - start);
    return true;
  }
  bool at_end() {
    while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
    return pos_ >= line_.size();
  }

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
};

// All the whitespace-separated tokens of one line (none is empty).
inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  Tokens tokens(line);
  std::string_view t;
  while (tokens.next(t)) out.push_back(t);
  return out;
}

// Lines of a text from byte offset on, numbered from first_line, without their "\n" or "\r\n".
class Lines {
 public:
  explicit Lines(std::string_view text, std::size_t offset = 0, std::size_t first_line = 1)
      : text_(text), pos_(offset), number_(first_line - 1) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const auto end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++number_;
    return true;
  }
  // The next line with something other than white space on it.
  bool next_nonblank(std::string_view& line) {
    while (next(line))
      if (!is_blank_line(line)) return true;
    return false;
  }
  std::size_t number() const { return number_; }  // of the line last returned
  std::size_t offset() const { return pos_; }      // just after the line last returned

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_;
};

// An excerpt for an error message: the first 60 bytes between single quotes ("..." before the
// closing one if there are more), control bytes shown as '?'; so are the bytes above 126 unless
// keep_non_ascii (which keeps UTF-8 names readable).
inline std::string quoted(std::string_view text, bool keep_non_ascii = false) {
  std::string s(text.substr(0, 60));
  for (char& c : s) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 32 || b == 127 || (b > 127 && !keep_non_ascii)) c = '?';
  }
  return "'" + s + (text.size() > 60 ? "...'" : "'");
}

// Whether a property name can be written to a PLY header (whose lines are split on white
// space): not empty, no white space, no control byte. The writer's rule, so the readers keep
// only such names: whatever is read can be written (found by fuzzing).
inline bool is_ply_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name)
    if (static_cast<unsigned char>(c) <= 32 || static_cast<unsigned char>(c) == 127) return false;
  return true;
}

// Whether the bytes look like text: no control characters other than white space and '\n'.
// If not, bad_offset is where the first one is.
inline bool looks_like_text(std::string_view text, std::size_t& bad_offset) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 32 && c != '\n' && !is_blank(text[i])) || c == 127) {
      bad_offset = i;
      return false;
    }
  }
  return true;
}

// Parses the whole of token as a decimal integer of type Int (no '+'; a '-' only for signed
// types); false if it is empty, out of range or anything is left over.
template <typename Int>
bool parse_integer(std::string_view token, Int& value) {
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && result.ec == std::errc() && result.ptr == token.data() + token.size();
}

inline bool is_number(std::string_view token) {
  double v;
  return detail::parse_double(token, v);
}

// "<path>: line <line>: <what>".
inline InputError line_error(const std::string& path, std::size_t line, const std::string& what) {
  return InputError(path + ": line " + std::to_string(line) + ": " + what);
}

// The file ended before all the rows its header declares: "<path>: truncated: the header
// declares <declared> <what>, but the file ends after <after> (line <line>)".
inline InputError truncated_error(const std::string& path, std::uint64_t declared,
                                  const std::string& what, std::uint64_t after, std::size_t line) {
  return InputError(path + ": truncated: the header declares " + std::to_string(declared) + " " +
                    what + ", but the file ends after " + std::to_string(after) + " (line " +
                    std::to_string(line) + ")");
}

// For the binary readers.
inline bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

}  // namespace adaseg::io_text
