#include "adaseg/io/read_point_cloud.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

namespace adaseg {

namespace detail {

std::string read_file_contents(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    const int error = errno;
    throw InputError(path + ": cannot open file: " + std::strerror(error));
  }
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": is a folder, not a file");
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(path + ": cannot open file: " + std::strerror(error));
  }
  std::string contents;
  if (S_ISREG(info.st_mode) && info.st_size > 0) {
    contents.resize(static_cast<std::size_t>(info.st_size));
    in.read(contents.data(), static_cast<std::streamsize>(contents.size()));
    contents.resize(static_cast<std::size_t>(in.gcount()));
  }
  // Whatever is left (a file that grew, or a pipe with no size).
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    contents.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path + ": reading the file failed");
  if (contents.empty()) throw InputError(path + ": empty file");
  return contents;
}

bool parse_double(std::string_view token, double& value) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  // from_chars takes no leading '+'; a second sign after it must still be refused.
  if (*first == '+') {
    ++first;
    if (first == last || *first == '-' || *first == '+') return false;
  }
  const auto result = std::from_chars(first, last, value);
  // Out of range is reported as an error with value untouched: take the infinity an overflow
  // rounds to, or the zero an underflow rounds to, as strtod would.
  if (result.ec == std::errc::result_out_of_range && result.ptr == last) {
    const std::string_view text(first, static_cast<std::size_t>(last - first));
    const auto e = text.find_first_of("eE");
    const bool underflow = e != std::string_view::npos && e + 1 < text.size() && text[e + 1] == '-';
    const double magnitude = underflow ? 0.0 : HUGE_VAL;
    value = text.front() == '-' ? -magnitude : magnitude;
    return true;
  }
  return result.ec == std::errc() && result.ptr == last;
}

}  // namespace detail

namespace {

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

PointCloud read_point_cloud(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".pcd") return read_pcd(path);
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return read_xyz(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".stl") return read_stl(path);
  throw InputError(path + ": " +
                   (ext.empty() ? std::string("no file extension")
                                : "unsupported file extension '" + ext + "'") +
                   "; supported: .ply, .pcd, .xyz, .txt, .csv, .off, .obj, .stl");
}

}  // namespace adaseg
