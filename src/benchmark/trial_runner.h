// Owns running a task's benchmark trials (tasks/task_bench.h) through the pipeline: jobs on worker
// threads (this one among them), each thread with its own pipelines, one per planner
// configuration; each trial's problem saved when asked, its result recorded by its task. A
// trial's result depends on its index alone, never on the schedule. It never asks which task.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "core/record.h"
#include "core/worker_pool.h"
#include "tasks/task_bench.h"

namespace nr {

using ProgressFn = std::function<void(int done, int total)>;

// Runs jobs 0 .. count-1 on `threads` threads, this one among them (a WorkerPool). Each thread
// first makes its own worker with `make_worker()` (its pipelines, its executor), then calls it
// with the next job until none is left or `stop` is set; `progress` is told after every job,
// under a lock. An error on any thread stops the others taking jobs and is rethrown here once
// all have ended.
template <class MakeWorker>
void runJobs(size_t count, int threads, const std::atomic<bool>& stop, const ProgressFn& progress,
             const MakeWorker& make_worker) {
  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  const int n = std::max(1, threads);
  WorkerPool pool(n - 1);
  pool.run(
      n,
      [&](int) {
        auto job = make_worker();
        while (!stop && !failed) {
          const size_t i = next++;
          if (i >= count) break;
          job(i);
          const int d = ++done;
          if (!progress) continue;
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(d, static_cast<int>(count));
        }
      },
      [&] { failed = true; });
}

// Trials `which` of the task's set for `s` (indices into its fixed order; allTrials() for every
// one), their results in that order. Stops starting trials once `stop` is set: those not run
// give no record worth reading (`finished` false).
std::vector<Record> runTrials(const World& world, const Task& task, const BenchSettings& s,
                              const std::vector<size_t>& which, const std::atomic<bool>& stop,
                              const ProgressFn& progress = {});
// 0 .. the set's count - 1.
std::vector<size_t> allTrials(const World& world, const Task& task, const BenchSettings& s);

}  // namespace nr
