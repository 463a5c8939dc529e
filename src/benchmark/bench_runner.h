// Owns running benchmark trials like the paper's Table IV: for each configuration and handoff
// case, seeded random problems (the same problems for every configuration), each put through
// the pipeline (plan; with execute also re-check, execute, verify). Trials run on worker
// threads; each result depends only on its seed, never on the schedule.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "core/bench_results.h"
#include "core/problem.h"
#include "core/worker_pool.h"
#include "planning/planner_config.h"
#include "uncertainty/grasp_noise.h"
#include "world/world.h"

namespace nr {

struct BenchSettings {
  std::vector<PlannerConfig> configs;
  std::vector<int> cases{1, 2, 3};
  int trials = 100;
  unsigned seed = 1;
  double time_limit_s = 60;
  int threads = 1;
  bool execute = false;
  std::string write_problems_dir;  // when set, every generated problem is saved there
  // When not empty: these problems instead of drawn ones (the case of each is its Table I
  // count; `trials` and `seed` then do not apply).
  std::vector<Problem> problems;
  NoiseSettings noise;  // every executed trial under this grasp-error model (off: none)
};

// What a benchmark runs: regrasp problems (a goal holder), or running sutures.
enum class ProblemKind { kRegrasp, kSuture };

// The problem files in a folder (*.json, in name order), read and checked; InputError names
// the folder or the file. All must name the same scene and be of `kind`.
std::vector<Problem> loadProblemFolder(const std::string& dir, int grasp_count,
                                       ProblemKind kind = ProblemKind::kRegrasp);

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

class Pipeline;

class BenchRunner {
 public:
  BenchRunner(const World& world, BenchSettings settings);
  // Runs every trial; stops starting new ones once `stop` is set. Results are in a fixed order
  // (config, case, trial); unfinished ones have finished = false.
  std::vector<TrialResult> run(const std::atomic<bool>& stop, const ProgressFn& progress = {});
  // Only jobs `which` (indices into the fixed order), their results in that order: a job's
  // result depends on its index alone, so any split of the jobs gives the same results.
  std::vector<TrialResult> run(const std::vector<size_t>& which, const std::atomic<bool>& stop,
                               const ProgressFn& progress = {});
  size_t jobCount() const { return jobs().size(); }
  static unsigned problemSeed(unsigned seed, int handoffs, int trial);
  // One trial: of configuration `config` and Table I case `handoffs`, number `trial`; on a given
  // problem, or (null) one drawn from the trial's seed.
  struct Job {
    size_t config;
    int handoffs, trial;
    const Problem* given;
  };

 private:
  std::vector<Job> jobs() const;
  TrialResult trial(Pipeline& pipeline, const Job& job, const std::atomic<bool>& stop) const;
  const World& world_;
  BenchSettings s_;
};

// Whether a plan with more handoffs than Table I's N could have had N, by sampling: for each
// level of a shortest route (the k-th handoff from the start holder, between holders that are
// k-1 and k handoffs from it and N-k from the goal's), poses drawn from the giving arm's joints
// where some step of that level has both holders holding at once (collision-free, in view), and
// of those the first few tried as a handoff motion (free paths routed as the planner would).
struct DirectProbe {
  int states = 0;   // both-holding states found, at the scarcest level
  int motions = 0;  // handoff motions that checked, at the scarcest level
  bool infeasible() const { return states == 0; }
};
DirectProbe probeDirect(const World& world, const HybridState& start, const HybridState& goal,
                        int draws_per_level, unsigned seed);

// The cost of one scene query, measured now on states like the planner's (one arm holding the
// needle somewhere in reach, the other at home), each with its own allowed contacts.
struct QueryCost {
  // The planner's own two kinds: validity only (clearance models) and with distances (the
  // motion checks' anchors, planning models to the query margins).
  double clearance_query_us = 0, distance_query_us = 0;
  double full_query_us = 0;  // plain mj_kinematics + mj_collision on the physics model
  // One of the planner's queries on average, in the mix of kinds a run asked.
  double planner_query_us(double distance_share) const {
    return (1 - distance_share) * clearance_query_us + distance_share * distance_query_us;
  }
};
std::vector<WorldSample> costModelSamples(const World& world, int count, unsigned seed);
QueryCost measureQueryCost(const World& world, const std::vector<WorldSample>& samples);

}  // namespace nr
