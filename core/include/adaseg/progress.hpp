// Progress reporting and cancellation, shared by every stage and every front end.
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace adaseg {

// Called with the stage's name and the fraction of it done (0..1). Return false to cancel:
// the running stage then stops at its next check and segment() throws Cancelled.
using ProgressCallback = std::function<bool(const std::string& stage, double fraction)>;

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// How a stage runs: its thread count and where it reports. Stages call report() only from
// one thread (the parallel loop does that for them), so callbacks need not be thread-safe.
class Execution {
 public:
  explicit Execution(int threads = 0, ProgressCallback callback = {});

  int threads() const { return threads_; }
  void begin_stage(const std::string& name);
  // A stage made of several passes: the next reports cover [start, end] of the stage.
  void begin_part(double start, double end);
  // Reports and polls for cancellation; returns false once cancelled.
  bool report(double fraction);
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  void throw_if_cancelled() const {
    if (cancelled()) throw Cancelled();
  }

 private:
  int threads_;
  ProgressCallback callback_;
  std::string stage_;
  double part_start_ = 0, part_end_ = 1;
  std::atomic<bool> cancelled_{false};
};

}  // namespace adaseg
