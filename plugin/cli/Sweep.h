#pragma once
// flexmech sweep: a grid of overrides, each point one run with its own record,
// on the local cores or, under mpirun, across MPI ranks.
#include <atomic>
#include <string>
#include <vector>

#include "Commands.h"

namespace flexmech::cli {

struct SweepOptions {
  std::vector<std::string> vary;  ///< path=v1,v2,... ; several make a grid
  int jobs = 1;                   ///< threads per process (1 per rank under MPI)
  bool resume = false;            ///< skip points whose records are complete
};

/// Work shared by the processes of a sweep: hands out point indices.
class WorkQueue {
 public:
  virtual ~WorkQueue() = default;
  /// The next point index to run (>= count when none are left). Thread-safe.
  virtual long next() = 0;
  virtual int getRank() const { return 0; }
  virtual int getNumRanks() const { return 1; }
  /// Waits until every process has finished its points.
  virtual void waitForAll() {}
};

/// The queue of one process: points handed out to its threads in order.
class LocalWorkQueue final : public WorkQueue {
 public:
  long next() override { return next_++; }

 private:
  std::atomic<long> next_{0};
};

/// --vary path=v1,v2,...: the values are TOML values separated by commas (no
/// arrays). Several --vary make a grid; points run in parallel on --jobs threads
/// (independent Simbody systems; results equal the same points run one by one).
/// Runs the sweep; every process calls it with its queue. Rank 0 writes
/// OUTDIR/summary.csv from the point records once all are done.
int sweepCommand(const Common& c, const SweepOptions& options, WorkQueue& queue);

}  // namespace flexmech::cli
