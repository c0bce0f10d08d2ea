// The adaseg command line: converts files and flags, calls adaseg::segment, writes results.
// It holds no algorithm.
#include "adaseg/colours.hpp"
#include "adaseg/io/decision_graph.hpp"
#include "adaseg/io/read_point_cloud.hpp"
#include "adaseg/io/atomic_file.hpp"
#include "adaseg/metrics.hpp"
#include "adaseg/option_words.hpp"
#include "adaseg/segment.hpp"
#include "adaseg/synthetic.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace adaseg;

namespace {

constexpr const char* version = "0.1.0";

const char* usage = R"(usage:
  adaseg segment IN -o OUT.ply [options]     segment a point cloud, write labels and colours
  adaseg evaluate IN --truth NAME [options]  segment and compare with a per-point property
  adaseg synthetic OUT.ply [--points N] [--noise F] [--seed S]
                                             a test scene (planes, box, cylinder, sphere)
                                             with its true parts in the property 'part'
  adaseg --help | --version

IN: .ply (ASCII/binary), .pcd (ASCII/binary), .xyz/.txt/.csv, .off/.obj/.stl (mesh vertices).

options:
  -o, --output FILE        PLY with an int 'label' (-1: unassigned), a colour per segment
                           and every property of the input (clashing ones renamed input_*)
  --sigma S|auto           normal threshold on the 1 - |cos| scale, 0 < S <= 1; smaller
                           gives more segments (default 0.005, about 5.7 degrees); auto:
                           sigma-factor times the cloud's own normal spread
  --threads N              worker threads (default: all cores)
  --stats FILE.json        alpha, sigma, segment sizes, seeds and seconds per stage
  --decision-graph FILE    the decision graph (rho against delta, seeds marked) as SVG, and
                           beside it FILE with .csv: index,density,diversity,score,label,is_seed
  --ascii                  write ASCII PLY (default: binary little endian)
  -f, --force              overwrite existing output files
  -q, --quiet              no progress on stderr
  --truth NAME             (evaluate) the per-point property holding the true parts

advanced (the paper's ambiguous readings; defaults measured, see docs/algorithm.md):
  --normals pca|robust|ceres        Eq. 8 solver, used with --relocation off (default pca)
  --residual-scale X                lambda = 1/(X alpha)^2 in Eqs. 8-9 (default 0.25)
  --reweighting welsch|stationary   robust solver's weights (default welsch)
  --relocation off|on               noise relocation, Eq. 9; its plane fit gives the normals
                                    (default on)
  --curvature-gain one|printed      G in Eq. 12 (default one)
  --connectivity mutual|own         reading of Sect. 4.2 (default mutual)
  --reference current|segment       normal compared with: current seed or segment's first
  --small-segments merge|unassign|keep   (default merge)
  --min-segment X                   small = fewer than X mean neighbourhoods (default 2)
  --sigma-factor X                  with --sigma auto: X times the normal spread (default 2)
)";

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted.store(true); }

struct Options {
  std::string command, input, output, stats, decision_graph, truth;
  std::size_t points = 20000;
  double noise = 0.0;
  std::uint64_t seed = 1;
  bool ascii = false, force = false, quiet = false;
  Params params;
};

template <class Enum>
Enum parse_choice(const std::string& flag, const std::string& value) {
  try {
    return parse_option<Enum>(flag, value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

double parse_number(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty()) throw UsageError(flag + ": '" + value + "' is not a number");
  return x;
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw UsageError("no command given");
  o.command = args[0];
  if (o.command != "segment" && o.command != "evaluate" && o.command != "synthetic")
    throw UsageError("unknown command '" + o.command + "'");
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--output") o.output = value();
    else if (a == "--sigma") {
      const std::string& v = value();
      if (v == "auto") o.params.sigma.reset();
      else o.params.sigma = parse_number(a, v);
    }
    else if (a == "--threads") {
      const double t = parse_number(a, value());
      if (t < 1 || t != static_cast<int>(t)) throw UsageError("--threads must be a positive whole number");
      o.params.threads = static_cast<int>(t);
    } else if (a == "--stats") o.stats = value();
    else if (a == "--decision-graph") o.decision_graph = value();
    else if (a == "--truth") o.truth = value();
    else if (a == "--points" || a == "--seed") {
      const double x = parse_number(a, value());
      if (x < 1 || x != static_cast<double>(static_cast<std::uint64_t>(x)))
        throw UsageError(a + " must be a positive whole number");
      (a == "--points" ? o.points : o.seed) = static_cast<std::uint64_t>(x);
    } else if (a == "--noise") {
      o.noise = parse_number(a, value());
      if (!(o.noise >= 0 && o.noise < 1)) throw UsageError("--noise is a fraction of the diagonal in [0, 1)");
    }
    else if (a == "--ascii") o.ascii = true;
    else if (a == "-f" || a == "--force") o.force = true;
    else if (a == "-q" || a == "--quiet") o.quiet = true;
    else if (a == "--normals")
      o.params.normal_method = parse_choice<NormalMethod>(a, value());
    else if (a == "--residual-scale") o.params.robust_normals.residual_scale = parse_number(a, value());
    else if (a == "--reweighting")
      o.params.robust_normals.reweighting = parse_choice<Reweighting>(a, value());
    else if (a == "--relocation")
      o.params.relocation = parse_choice<NoiseRelocation>(a, value());
    else if (a == "--curvature-gain")
      o.params.curvature_gain = parse_choice<CurvatureGain>(a, value());
    else if (a == "--connectivity")
      o.params.connectivity = parse_choice<ConnectivityRule>(a, value());
    else if (a == "--reference")
      o.params.normal_reference = parse_choice<NormalReference>(a, value());
    else if (a == "--small-segments")
      o.params.small_segments = parse_choice<SmallSegmentPolicy>(a, value());
    else if (a == "--min-segment") o.params.min_segment_neighbourhoods = parse_number(a, value());
    else if (a == "--sigma-factor") o.params.sigma_factor = parse_number(a, value());
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else if (o.input.empty()) o.input = a;
    else throw UsageError("unexpected argument '" + a + "'");
  }
  if (o.command == "synthetic") {
    if (o.input.empty()) throw UsageError("synthetic needs OUT.ply");
    o.output = o.input;
    o.input.clear();
    return o;
  }
  if (o.input.empty()) throw UsageError("no input file given");
  if (o.command == "segment" && o.output.empty()) throw UsageError("segment needs -o OUT.ply");
  if (o.command == "evaluate" && o.truth.empty()) throw UsageError("evaluate needs --truth NAME");
  try {
    validate(o.params);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return o;
}

std::string with_extension(const std::string& path, const std::string& extension) {
  return fs::path(path).replace_extension(extension).string();
}

// Outputs are checked before any work: never the input, never an existing file unless
// --force, and their folder must exist.
void check_outputs(const Options& o, const std::vector<std::string>& outputs) {
  std::error_code ec;
  for (const std::string& out : outputs) {
    if (fs::exists(out, ec) && fs::exists(o.input, ec) && fs::equivalent(out, o.input, ec))
      throw std::runtime_error(out + ": is the input file; choose another output");
    if (fs::exists(out, ec) && !o.force)
      throw std::runtime_error(out + ": exists (use --force to overwrite)");
    const fs::path folder = fs::path(out).parent_path();
    if (!folder.empty() && !fs::is_directory(folder, ec))
      throw std::runtime_error(out + ": folder " + folder.string() + " does not exist");
  }
}

// A bar on a terminal, one line per stage otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO)) {}
  ~ProgressPrinter() { end_line(); }
  bool operator()(const std::string& stage, double fraction) {
    if (interrupted.load()) return false;
    if (quiet_) return true;
    if (stage != stage_) {
      end_line();
      stage_ = stage;
      if (!terminal_) std::cerr << "adaseg: " << stage << std::endl;
    }
    if (terminal_) {
      const auto now = std::chrono::steady_clock::now();
      if (fraction < 1.0 && now - last_ < std::chrono::milliseconds(100)) return true;
      last_ = now;
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::fprintf(stderr, "\r%-22s [%s%s] %3d%%", stage.c_str(), std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), static_cast<int>(fraction * 100));
      std::fflush(stderr);
      open_line_ = true;
    }
    return true;
  }

 private:
  void end_line() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }
  bool quiet_, terminal_;
  bool open_line_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void write_stats(const std::string& path, const Options& o, const Result& r, double seconds,
                 std::optional<double> ari) {
  std::vector<std::size_t> sizes(r.segment_count, 0);
  std::size_t unassigned = 0;
  for (int l : r.labels) l >= 0 ? ++sizes[l] : ++unassigned;
  const Analysis& a = r.analysis;
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out.precision(10);
  out << "{\n  \"input\": " << json_string(o.input) << ",\n  \"points\": " << a.point_count
      << ",\n  \"finite_points\": " << a.finite_points.size() << ",\n  \"initial_radius\": " << a.initial_radius
      << ",\n  \"radius\": " << a.radius << ",\n  \"mean_neighbours\": " << a.mean_neighbours
      << ",\n  \"normal_spread\": " << a.normal_spread << ",\n  \"sigma\": " << r.sigma
      << ",\n  \"sigma_automatic\": " << (o.params.sigma ? "false" : "true")
      << ",\n  \"segments\": " << r.segment_count << ",\n  \"unassigned\": " << unassigned;
  if (ari) out << ",\n  \"adjusted_rand_index\": " << *ari;
  out << ",\n  \"segment_sizes\": [";
  for (std::size_t k = 0; k < sizes.size(); ++k) out << (k ? ", " : "") << sizes[k];
  out << "],\n  \"seeds\": [";
  for (std::size_t k = 0; k < r.seeds.size(); ++k) out << (k ? ", " : "") << r.seeds[k];
  out << "],\n  \"seconds\": {";
  for (std::size_t k = 0; k < r.timings.size(); ++k)
    out << (k ? ", " : "") << json_string(r.timings[k].stage) << ": " << r.timings[k].seconds;
  out << "},\n  \"total_seconds\": " << seconds << "\n}\n";
  file.commit();
}

void write_segmented_ply(const std::string& path, PointCloud cloud, const Result& r, bool ascii) {
  // Input properties whose names the output uses are kept, renamed.
  for (auto& property : cloud.properties)
    if (property.name == "label" || property.name == "red" || property.name == "green" ||
        property.name == "blue")
      property.name = "input_" + property.name;
  std::vector<double> label(r.labels.begin(), r.labels.end());
  std::vector<double> red(r.labels.size()), green(r.labels.size()), blue(r.labels.size());
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    const Rgb c = segment_colour(r.labels[i]);
    red[i] = c[0], green[i] = c[1], blue[i] = c[2];
  }
  cloud.set_property("label", ScalarType::Int32, std::move(label));
  cloud.set_property("red", ScalarType::UInt8, std::move(red));
  cloud.set_property("green", ScalarType::UInt8, std::move(green));
  cloud.set_property("blue", ScalarType::UInt8, std::move(blue));
  write_ply(path, cloud, ascii ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian);
}

int write_synthetic(const Options& o) {
  check_outputs(o, {o.output});
  const LabelledPoints scene = primitives_scene(o.points, o.noise, o.seed);
  PointCloud cloud;
  cloud.positions = scene.points;
  cloud.position_type = ScalarType::Float32;
  cloud.set_property("part", ScalarType::Int32, std::vector<double>(scene.labels.begin(), scene.labels.end()));
  write_ply(o.output, cloud, o.ascii ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian);
  if (!o.quiet) std::cerr << "adaseg: wrote " << o.output << " (" << o.points << " points, 10 parts)\n";
  return 0;
}

int run(const Options& o) {
  if (o.command == "synthetic") return write_synthetic(o);
  std::vector<std::string> outputs;
  if (!o.output.empty()) outputs.push_back(o.output);
  if (!o.stats.empty()) outputs.push_back(o.stats);
  if (!o.decision_graph.empty()) {
    outputs.push_back(o.decision_graph);
    outputs.push_back(with_extension(o.decision_graph, ".csv"));
  }
  check_outputs(o, outputs);

  const auto start = std::chrono::steady_clock::now();
  PointCloud cloud = read_point_cloud(o.input);
  std::vector<int> truth;
  if (o.command == "evaluate") {
    const PointProperty* t = cloud.find_property(o.truth);
    if (!t) throw std::runtime_error(o.input + ": has no property '" + o.truth + "'");
    truth.assign(t->values.begin(), t->values.end());
  }
  ProgressPrinter printer(o.quiet);
  Result result;
  try {
    result = segment(cloud.positions, o.params, [&](const std::string& s, double f) { return printer(s, f); });
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(o.input + ": " + e.what());
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::optional<double> ari;
  if (!truth.empty()) ari = adjusted_rand_index(truth, result.labels);

  if (!o.output.empty()) write_segmented_ply(o.output, cloud, result, o.ascii);
  if (!o.decision_graph.empty()) {
    DecisionGraphData graph{result.analysis.density, result.analysis.diversity, result.analysis.score,
                            result.labels, {}};
    for (std::size_t s : result.seeds) graph.segment_seeds.push_back(static_cast<int>(s));
    write_decision_graph_svg(o.decision_graph, graph,
                             "Decision graph: " + fs::path(o.input).filename().string());
    write_decision_graph_csv(with_extension(o.decision_graph, ".csv"), graph);
  }
  if (!o.stats.empty()) write_stats(o.stats, o, result, elapsed.count(), ari);

  if (!o.quiet || o.command == "evaluate") {
    std::ostream& out = o.command == "evaluate" ? std::cout : std::cerr;
    out << "adaseg: " << result.analysis.point_count << " points, alpha " << result.analysis.radius
        << ", sigma " << result.sigma << (o.params.sigma ? "" : " (automatic)") << ", "
        << result.segment_count << " segments";
    if (ari) out << ", adjusted Rand index " << *ari;
    out << ", " << elapsed.count() << " s\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << usage;
    return 0;
  }
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "adaseg " << version << "\n";
    return 0;
  }
  try {
    return run(parse(argc, argv));
  } catch (const UsageError& e) {
    std::cerr << "adaseg: " << e.what() << "\n\n" << usage;
    return 2;
  } catch (const Cancelled&) {
    std::cerr << "\nadaseg: interrupted; nothing was written\n";
    return 130;
  } catch (const std::exception& e) {
    std::cerr << "adaseg: error: " << e.what() << "\n";
    return 1;
  }
}
