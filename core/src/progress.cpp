#include "adaseg/progress.hpp"

#include <omp.h>

namespace adaseg {

Execution::Execution(int threads, ProgressCallback callback)
    : threads_(threads > 0 ? threads : omp_get_max_threads()), callback_(std::move(callback)) {}

void Execution::begin_stage(const std::string& name) {
  stage_ = name;
  part_start_ = 0;
  part_end_ = 1;
  report(0.0);
  throw_if_cancelled();
}

void Execution::begin_part(double start, double end) {
  part_start_ = start;
  part_end_ = end;
}

bool Execution::report(double fraction) {
  const double overall = part_start_ + fraction * (part_end_ - part_start_);
  if (callback_ && !cancelled() && !callback_(stage_, overall))
    cancelled_.store(true, std::memory_order_relaxed);
  return !cancelled();
}

}  // namespace adaseg
