// The one parallel loop every per-point stage uses: OpenMP over blocks of points, progress
// from the first thread, cancellation polled between blocks. Each index is processed
// independently, so results do not depend on the thread count.
#pragma once

#include "adaseg/progress.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace adaseg {

template <class Body>
void parallel_for(std::size_t n, Execution& execution, Body&& body) {
  constexpr std::size_t block = 512;
  const std::ptrdiff_t blocks = static_cast<std::ptrdiff_t>((n + block - 1) / block);
  const int threads = execution.threads() > 0 ? execution.threads() : omp_get_max_threads();
  std::size_t done_blocks = 0;  // counted by thread 0 only; a progress estimate
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    if (execution.cancelled()) continue;
    const std::size_t first = static_cast<std::size_t>(b) * block;
    const std::size_t last = std::min(n, first + block);
    for (std::size_t i = first; i < last; ++i) body(i);
    if (omp_get_thread_num() == 0) {
      done_blocks = static_cast<std::size_t>(b) + 1;
      execution.report(static_cast<double>(done_blocks) / static_cast<double>(blocks));
    }
  }
  execution.throw_if_cancelled();
}

}  // namespace adaseg
