#include "adaseg/progress.hpp"

#include <omp.h>

namespace adaseg {

Execution::Execution(int threads, ProgressCallback callback)
    : threads_(threads > 0 ? threads : omp_get_max_threads()), callback_(std::move(callback)) {}

void Execution::begin_stage(const std::string& name) {
  stage_ = name;
  report(0.0);
  throw_if_cancelled();
}

bool Execution::report(double fraction) {
  if (callback_ && !cancelled() && !callback_(stage_, fraction))
    cancelled_.store(true, std::memory_order_relaxed);
  return !cancelled();
}

}  // namespace adaseg
