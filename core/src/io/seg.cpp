// Princeton Segmentation Benchmark .seg files: one integer label per face, a line each.
#include "adaseg/io/read_point_cloud.hpp"

#include "text.hpp"

namespace adaseg {

using namespace io_text;

std::vector<int> read_seg(const std::string& path) { return parse_seg(detail::read_file_contents(path), path); }

std::vector<int> parse_seg(std::string_view text, const std::string& path) {
  if (text.empty()) throw InputError(path + ": empty file");
  std::vector<int> labels;
  Lines lines(text);
  std::string_view raw;
  while (lines.next(raw)) {
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    // A leading '+' is allowed, as Python's int() allows it; a sign after it is not.
    const bool plus = line.front() == '+' && line.size() > 1 && line[1] != '-';
    int value = 0;
    if (!parse_integer(line.substr(plus ? 1 : 0), value))
      throw line_error(path, lines.number(), quoted(line) + " is not a 32-bit integer");
    labels.push_back(value);
  }
  if (labels.empty()) throw InputError(path + ": no labels, only blank lines");
  return labels;
}

}  // namespace adaseg
