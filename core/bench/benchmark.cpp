// Benchmark (run on demand by scripts/benchmark, never as a test): for one cloud size, the
// seconds of every stage of adaseg::segment next to a reference measured in the same process:
// building the kd-tree and one radius search per point at the same alpha. One line of
// key=value pairs; peak memory is the process's maximum resident set.
#include "adaseg/neighbours.hpp"
#include "adaseg/parallel.hpp"
#include "adaseg/segment.hpp"
#include "adaseg/synthetic.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

using namespace adaseg;
using Clock = std::chrono::steady_clock;

static double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: adaseg_benchmark POINTS [THREADS]\n");
    return 2;
  }
  const std::size_t n = std::strtoull(argv[1], nullptr, 10);
  Params params;
  params.threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const LabelledPoints scene = primitives_scene(n, 0.001, 1);

  auto start = Clock::now();
  Result result;
  try {
    result = segment(scene.points, params);
  } catch (const std::invalid_argument& e) {  // e.g. the neighbour lists would not fit
    std::printf("points=%zu refused: %s\n", n, e.what());
    return 0;
  }
  const double total = seconds_since(start);

  // The reference: a kd-tree over the same points and one radius search per point at alpha.
  Execution execution(params.threads);
  start = Clock::now();
  const NeighbourIndex index(scene.points);
  const double build = seconds_since(start);
  start = Clock::now();
  std::vector<std::size_t> counts(n);
  parallel_for(n, execution, [&](std::size_t i) {
    counts[i] = index.count_within(scene.points.row(static_cast<Eigen::Index>(i)).data(),
                                   result.analysis.radius);
  });
  const double search = seconds_since(start);

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("points=%zu threads=%d alpha=%.6g mean_neighbours=%.1f segments=%zu total=%.3f "
              "reference_build=%.3f reference_search=%.3f peak_mib=%.0f",
              n, execution.threads(), result.analysis.radius, result.analysis.mean_neighbours,
              result.segment_count, total, build, search, usage.ru_maxrss / 1024.0);
  for (const StageTiming& t : result.timings) {
    std::string key = t.stage;
    for (char& c : key)
      if (c == ' ') c = '_';
    std::printf(" %s=%.3f", key.c_str(), t.seconds);
  }
  std::printf("\n");
  return 0;
}
