// The decision graph as an SVG scatter plot and as a CSV table.
#include "adaseg/io/decision_graph.hpp"

#include "adaseg/colours.hpp"
#include "adaseg/io/atomic_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaseg {

namespace {

// Checks the sizes agree; returns, per point, whether it is a seed.
std::vector<char> check_and_mark_seeds(const std::string& path, const DecisionGraphData& g) {
  const auto n = static_cast<std::size_t>(g.density.size());
  auto bad = [&](const std::string& what) {
    return std::invalid_argument(path + ": decision graph: " + what);
  };
  if (static_cast<std::size_t>(g.diversity.size()) != n)
    throw bad(std::to_string(g.diversity.size()) + " diversities for " + std::to_string(n) +
              " densities");
  if (g.score.size() != 0 && static_cast<std::size_t>(g.score.size()) != n)
    throw bad(std::to_string(g.score.size()) + " scores for " + std::to_string(n) + " points");
  if (!g.labels.empty() && g.labels.size() != n)
    throw bad(std::to_string(g.labels.size()) + " labels for " + std::to_string(n) + " points");
  std::vector<char> seed(n, 0);
  for (std::size_t k = 0; k < g.segment_seeds.size(); ++k) {
    const int s = g.segment_seeds[k];
    if (s < 0) continue;  // a segment without a seed point
    if (static_cast<std::size_t>(s) >= n)
      throw bad("the seed of segment " + std::to_string(k) + " is point " + std::to_string(s) +
                ", beyond the " + std::to_string(n) + " points");
    seed[static_cast<std::size_t>(s)] = 1;
  }
  return seed;
}

void append_number(std::string& out, double v) {
  char text[40];
  const auto result = std::to_chars(text, text + sizeof text, v);
  out.append(text, result.ptr);
}

// Fixed-point text with that many decimals, independent of the locale.
std::string fixed(double v, int decimals) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, v, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) return "0";
  std::string s(text, result.ptr);
  if (s == "-0" || s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-');
  return s;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string hex_colour(const Rgb& rgb) {
  static const char digits[] = "0123456789abcdef";
  std::string out = "#";
  for (auto channel : rgb) {
    out += digits[channel >> 4];
    out += digits[channel & 15];
  }
  return out;
}

// A linear axis over [lo, hi] widened to round ticks 1, 2 or 5 times a power of ten.
struct Axis {
  double lo = 0, hi = 1, step = 0.2;
  int decimals = 1;
  bool scientific = false;
};

Axis nice_axis(double lo, double hi) {
  if (!(lo <= hi)) lo = 0, hi = 1;
  // Density and diversity are non-negative: show the origin unless the data sit far from it.
  if (lo >= 0 && lo < 0.5 * hi) lo = 0;
  if (hi - lo <= 0) {
    const double pad = lo == 0 ? 1.0 : 0.1 * std::fabs(lo);
    lo -= pad;
    hi += pad;
  }
  Axis axis;
  const double rough = (hi - lo) / 5.0;
  const double power = std::pow(10.0, std::floor(std::log10(rough)));
  const double fraction = rough / power;
  const double nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
  axis.step = nice * power;
  axis.lo = std::floor(lo / axis.step + 1e-9) * axis.step;
  axis.hi = std::ceil(hi / axis.step - 1e-9) * axis.step;
  if (axis.hi <= axis.lo) axis.hi = axis.lo + axis.step;
  const double magnitude = std::max(std::fabs(axis.lo), std::fabs(axis.hi));
  axis.scientific = magnitude >= 1e6 || axis.step < 1e-4;
  axis.decimals = std::max(0, -static_cast<int>(std::floor(std::log10(axis.step) + 1e-9)));
  return axis;
}

std::vector<double> ticks(const Axis& axis) {
  std::vector<double> out;
  const auto count = static_cast<int>(std::llround((axis.hi - axis.lo) / axis.step));
  for (int i = 0; i <= count; ++i) out.push_back(axis.lo + i * axis.step);
  return out;
}

std::string tick_label(const Axis& axis, double v) {
  if (!axis.scientific) return fixed(v, axis.decimals);
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, v, std::chars_format::scientific, 2);
  return std::string(text, result.ptr);
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

void finite_range(const Eigen::VectorXd& v, double& lo, double& hi) {
  lo = HUGE_VAL;
  hi = -HUGE_VAL;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
  if (lo > hi) lo = 0, hi = 1;
}

}  // namespace

void write_decision_graph_svg(const std::string& path, const DecisionGraphData& graph,
                              const std::string& title) {
  const std::vector<char> is_seed = check_and_mark_seeds(path, graph);
  const auto n = static_cast<std::size_t>(graph.density.size());

  const double width = 800, height = 600;
  const double left = 90, right = 30, top = 60, bottom = 75;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double lo, hi;
  finite_range(graph.density, lo, hi);
  const Axis ax = nice_axis(lo, hi);
  finite_range(graph.diversity, lo, hi);
  const Axis ay = nice_axis(lo, hi);
  // Non-finite values are pinned to the edge of the plot so that every seed stays visible.
  auto sx = [&](double v) {
    if (std::isnan(v)) v = ax.lo;
    const double t = std::clamp((v - ax.lo) / (ax.hi - ax.lo), 0.0, 1.0);
    return left + t * plot_w;
  };
  auto sy = [&](double v) {
    if (std::isnan(v)) v = ay.lo;
    const double t = std::clamp((v - ay.lo) / (ay.hi - ay.lo), 0.0, 1.0);
    return top + (1.0 - t) * plot_h;
  };

  std::size_t seeds = 0;
  for (char s : is_seed) seeds += s ? 1 : 0;
  // Very large clouds: a deterministic sample of the ordinary points, every seed.
  const std::size_t limit = 200000;
  const std::size_t ordinary = n - seeds;
  const bool sample = ordinary > limit;
  const double keep_fraction = sample ? static_cast<double>(limit) / static_cast<double>(ordinary) : 1.0;
  const auto threshold = static_cast<std::uint64_t>(keep_fraction * 18446744073709551615.0);

  std::string svg;
  svg.reserve(4096 + std::min(ordinary, limit) * 24);
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fixed(width, 0) +
         "\" height=\"" + fixed(height, 0) + "\" viewBox=\"0 0 " + fixed(width, 0) + " " +
         fixed(height, 0) + "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + fixed(width / 2, 1) + "\" y=\"30\" text-anchor=\"middle\" font-size=\"18\">" +
         xml_escape(title) + "</text>\n";
  std::string subtitle = std::to_string(n) + " points, " + std::to_string(seeds) + " seeds";
  if (sample) subtitle += " (a deterministic sample of " + std::to_string(limit) +
                          " ordinary points shown)";
  svg += "<text x=\"" + fixed(width / 2, 1) + "\" y=\"48\" text-anchor=\"middle\" font-size=\"11\" "
         "fill=\"#555555\">" + subtitle + "</text>\n";

  // Grid, ticks and labels.
  svg += "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  for (double v : ticks(ax))
    svg += "<line x1=\"" + fixed(sx(v), 2) + "\" y1=\"" + fixed(top, 2) + "\" x2=\"" +
           fixed(sx(v), 2) + "\" y2=\"" + fixed(top + plot_h, 2) + "\"/>\n";
  for (double v : ticks(ay))
    svg += "<line x1=\"" + fixed(left, 2) + "\" y1=\"" + fixed(sy(v), 2) + "\" x2=\"" +
           fixed(left + plot_w, 2) + "\" y2=\"" + fixed(sy(v), 2) + "\"/>\n";
  svg += "</g>\n";
  svg += "<rect x=\"" + fixed(left, 2) + "\" y=\"" + fixed(top, 2) + "\" width=\"" +
         fixed(plot_w, 2) + "\" height=\"" + fixed(plot_h, 2) +
         "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  svg += "<g font-size=\"11\" fill=\"#333333\">\n";
  for (double v : ticks(ax)) {
    const std::string x = fixed(sx(v), 2);
    svg += "<line x1=\"" + x + "\" y1=\"" + fixed(top + plot_h, 2) + "\" x2=\"" + x + "\" y2=\"" +
           fixed(top + plot_h + 5, 2) + "\" stroke=\"#333333\"/>";
    svg += "<text x=\"" + x + "\" y=\"" + fixed(top + plot_h + 18, 2) +
           "\" text-anchor=\"middle\">" + tick_label(ax, v) + "</text>\n";
  }
  for (double v : ticks(ay)) {
    const std::string y = fixed(sy(v), 2);
    svg += "<line x1=\"" + fixed(left - 5, 2) + "\" y1=\"" + y + "\" x2=\"" + fixed(left, 2) +
           "\" y2=\"" + y + "\" stroke=\"#333333\"/>";
    svg += "<text x=\"" + fixed(left - 8, 2) + "\" y=\"" + fixed(sy(v) + 4, 2) +
           "\" text-anchor=\"end\">" + tick_label(ay, v) + "</text>\n";
  }
  svg += "</g>\n";
  svg += "<text x=\"" + fixed(left + plot_w / 2, 2) + "\" y=\"" + fixed(height - 25, 2) +
         "\" text-anchor=\"middle\" font-size=\"14\">\xCF\x81 (representativeness, Eq. 4)</text>\n";
  svg += "<text transform=\"translate(" + fixed(28, 2) + " " + fixed(top + plot_h / 2, 2) +
         ") rotate(-90)\" text-anchor=\"middle\" font-size=\"14\">"
         "\xCE\xB4 (diversity, Eqs. 5\xE2\x80\x93" "6)</text>\n";

  // Ordinary points: dots as round-capped zero-length strokes, a few thousand per path.
  svg += "<g fill=\"none\" stroke=\"#9a9a9a\" stroke-width=\"2.4\" stroke-linecap=\"round\">\n";
  std::size_t in_path = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (is_seed[i]) continue;
    if (sample && splitmix64(i) > threshold) continue;
    if (std::isnan(graph.density[static_cast<Eigen::Index>(i)]) ||
        std::isnan(graph.diversity[static_cast<Eigen::Index>(i)]))
      continue;
    if (in_path == 0) svg += "<path d=\"";
    svg += 'M';
    svg += fixed(sx(graph.density[static_cast<Eigen::Index>(i)]), 2);
    svg += ' ';
    svg += fixed(sy(graph.diversity[static_cast<Eigen::Index>(i)]), 2);
    svg += "h0.01";
    if (++in_path == 5000) {
      svg += "\"/>\n";
      in_path = 0;
    }
  }
  if (in_path) svg += "\"/>\n";
  svg += "</g>\n";

  // Seeds last, on top: one circle each in its segment's colour, numbered when few.
  svg += "<g stroke=\"#202020\" stroke-width=\"1.2\">\n";
  std::string labels;
  for (std::size_t k = 0; k < graph.segment_seeds.size(); ++k) {
    const int s = graph.segment_seeds[k];
    if (s < 0) continue;
    const std::string cx = fixed(sx(graph.density[s]), 2), cy = fixed(sy(graph.diversity[s]), 2);
    svg += "<circle cx=\"" + cx + "\" cy=\"" + cy + "\" r=\"5.5\" fill=\"" +
           hex_colour(segment_colour(static_cast<int>(k))) + "\"/>\n";
    if (seeds <= 30)
      labels += "<text x=\"" + fixed(sx(graph.density[s]) + 7, 2) + "\" y=\"" +
                fixed(sy(graph.diversity[s]) - 7, 2) + "\">" + std::to_string(k) + "</text>\n";
  }
  svg += "</g>\n";
  if (!labels.empty()) svg += "<g font-size=\"11\" fill=\"#202020\">\n" + labels + "</g>\n";
  svg += "</svg>\n";

  AtomicFile file(path);
  file.stream().write(svg.data(), static_cast<std::streamsize>(svg.size()));
  file.commit();
}

void write_decision_graph_csv(const std::string& path, const DecisionGraphData& graph) {
  const std::vector<char> is_seed = check_and_mark_seeds(path, graph);
  const auto n = static_cast<std::size_t>(graph.density.size());
  AtomicFile file(path);
  std::ostream& out = file.stream();
  std::string buffer = "index,density,diversity,score,label,is_seed\n";
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const double rho = graph.density[e], delta = graph.diversity[e];
    const double score = graph.score.size() ? graph.score[e] : std::log(rho) + std::log(delta);
    buffer += std::to_string(i);
    buffer += ',';
    append_number(buffer, rho);
    buffer += ',';
    append_number(buffer, delta);
    buffer += ',';
    append_number(buffer, score);
    buffer += ',';
    buffer += std::to_string(graph.labels.empty() ? -1 : graph.labels[i]);
    buffer += is_seed[i] ? ",1\n" : ",0\n";
    if (buffer.size() > (1u << 20)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  file.commit();
}

}  // namespace adaseg
