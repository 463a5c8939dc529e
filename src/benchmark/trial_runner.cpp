#include "benchmark/trial_runner.h"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/run_errors.h"
#include "pipeline/pipeline.h"
#include "tasks/goals.h"

namespace nr {

namespace {

Record runOne(Pipeline& pipeline, const World& world, const TrialSet& set, size_t i, const Trial& t,
              const std::atomic<bool>& stop) {
  try {
    const PipelineRun run = pipeline.run(t.problem, world.scene->path(), {}, &stop);
    TrialOutcome o;
    o.run = &run;
    o.task = run.task.get();
    o.stopped = stop.load();
    return set.result(i, t, o);
  } catch (const Interrupted&) {
    return set.result(i, t, TrialOutcome{});  // not a result
  } catch (const InputError& e) {
    if (!set.refusalIsResult(e)) throw;
    TrialOutcome o;
    o.refused = &e;
    return set.result(i, t, o);
  }
}

}  // namespace

std::vector<size_t> allTrials(const World& world, const Task& task, const BenchSettings& s) {
  std::vector<size_t> every(task.trials(world, s)->count());
  for (size_t i = 0; i < every.size(); ++i) every[i] = i;
  return every;
}

std::vector<Record> runTrials(const World& world, const Task& task, const BenchSettings& s,
                              const std::vector<size_t>& which, const std::atomic<bool>& stop,
                              const ProgressFn& progress) {
  if (s.configs.empty()) throw std::invalid_argument("no planner configuration to run");
  const std::unique_ptr<TrialSet> set = task.trials(world, s);
  for (size_t i : which)
    if (i >= set->count())
      throw std::out_of_range("no " + std::string(task.name()) + " trial " + std::to_string(i));
  if (!s.write_problems_dir.empty()) std::filesystem::create_directories(s.write_problems_dir);
  std::vector<Record> results(which.size());
  runJobs(which.size(), s.threads, stop, progress, [&] {
    // One pipeline per configuration and thread: each owns its planner and executor.
    std::vector<std::unique_ptr<Pipeline>> pipelines;
    for (const PlannerConfig& c : s.configs) {
      pipelines.push_back(std::make_unique<Pipeline>(world, c, s.execute));
      pipelines.back()->setNoise(s.noise);
      pipelines.back()->setThread(s.thread);
    }
    return [&, pipelines = std::move(pipelines)](size_t k) {
      const Trial t = set->trial(which[k]);
      if (!s.write_problems_dir.empty() && !t.save_as.empty())
        writeProblem(s.write_problems_dir + "/" + t.save_as, t.problem);
      results[k] = runOne(*pipelines[t.config], world, *set, which[k], t, stop);
    };
  });
  return results;
}

}  // namespace nr
