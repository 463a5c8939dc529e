#include "benchmark/bench_runner.h"

#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "io/problem_file.h"
#include "planning/plan_builder.h"
#include "planning/plan_checker.h"
#include "planning/problem_generator.h"
#include "planning/problem_states.h"
#include "simulation/executor.h"
#include "simulation/verifier.h"

namespace nr {

BenchRunner::BenchRunner(const RegraspContext& ctx, BenchSettings settings)
    : ctx_(ctx), s_(std::move(settings)) {}

unsigned BenchRunner::problemSeed(unsigned seed, int handoffs, int trial) {
  // A fixed mix (splitmix-style) so neighbouring trials get unrelated generators.
  unsigned long long x = (static_cast<unsigned long long>(seed) << 32) ^
                         (static_cast<unsigned long long>(handoffs) << 24) ^
                         static_cast<unsigned>(trial);
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return static_cast<unsigned>(x ^ (x >> 31));
}

std::vector<TrialResult> BenchRunner::run(const std::atomic<bool>& stop,
                                          const ProgressFn& progress) {
  struct Job {
    size_t config;
    int handoffs, trial;
  };
  std::vector<Job> jobs;
  for (size_t c = 0; c < s_.configs.size(); ++c)
    for (int n : s_.cases)
      for (int t = 0; t < s_.trials; ++t) jobs.push_back(Job{c, n, t});
  std::vector<TrialResult> results(jobs.size());
  std::vector<std::unique_ptr<RegraspPlanner>> planners;
  for (const PlannerConfig& c : s_.configs)
    planners.push_back(std::make_unique<RegraspPlanner>(ctx_, c));
  if (!s_.write_problems_dir.empty()) std::filesystem::create_directories(s_.write_problems_dir);

  std::atomic<size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    std::unique_ptr<Executor> executor;
    while (!stop) {
      const size_t i = next++;
      if (i >= jobs.size()) break;
      const Job& job = jobs[i];
      TrialResult& r = results[i];
      r.config = s_.configs[job.config].name;
      r.handoffs_needed = job.handoffs;
      r.trial = job.trial;
      r.problem_seed = problemSeed(s_.seed, job.handoffs, job.trial);
      ProblemGenerator gen(ctx_, r.problem_seed);
      const Problem problem = gen.generate(job.handoffs);
      if (!s_.write_problems_dir.empty() && job.config == 0) {
        char name[64];
        std::snprintf(name, sizeof(name), "/handoffs%d_trial%03d.json", job.handoffs, job.trial);
        saveProblem(s_.write_problems_dir + name, problem);
      }
      const HybridWaypoint start = resolveState(ctx_, problem.start, "generated", "start");
      const HybridWaypoint goal = resolveState(ctx_, problem.goal, "generated", "goal");
      const RegraspPlanner& planner = *planners[job.config];
      const PlanningResult pr = planner.solve(start, goal, s_.time_limit_s, problem.seed, &stop);
      r.solved = pr.solved;
      r.time_s = pr.time_s;
      r.tree_nodes = pr.tree_nodes;
      r.state_checks = pr.state_checks;
      r.motion_checks = pr.motion_checks;
      r.samples_checked = pr.samples_checked;
      r.plan_handoffs = pr.handoffs();
      if (pr.solved && s_.execute) {
        if (!executor) executor = std::make_unique<Executor>(ctx_.scene);
        const Plan plan = buildPlan(planner.primitives(), pr, ctx_.scene->path());
        const PlanCheck check = checkPlan(ctx_, plan);
        const Verdict v = verify(executor->run(plan, ctx_.grasps), goal.held, ctx_.grasps);
        r.executed = true;
        r.executed_ok = check.ok && v.verified;
        if (!check.ok)
          r.failure = "plan check: " + check.failures.front();
        else if (!v.verified)
          r.failure = v.failures.front();
      }
      // An interrupted solve is not a result.
      r.finished = !(stop && !pr.solved);
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, static_cast<int>(jobs.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, s_.threads); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return results;
}

}  // namespace nr
