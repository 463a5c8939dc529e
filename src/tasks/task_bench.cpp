#include "tasks/task_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ostream>

namespace nr {

void refuseFlags(const BenchOptions& o, const std::string& mode,
                 const std::vector<std::string>& flags) {
  for (const std::string& f : flags)
    if (std::find(o.given.begin(), o.given.end(), f) != o.given.end())
      throw InputError(f, "", "does not apply with " + mode);
}

void printSettings(std::ostream& out, const BenchOptions& o) {
  const PlannerConfig& config = o.s.configs.front();
  out << ", config " << config.name << ", limit " << o.s.time_limit_s << " s, " << o.s.threads
      << " thread(s), " << config.planner_threads << " planner thread(s) per solve\n\n";
}

void Bench::run(const TrialRunner& runner, const std::atomic<bool>&) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Record> results = runner(o_.s, 0, 1);
  finish(std::move(results),
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

Trial Trial::drawn(Problem p, const std::string& task, size_t i) {
  Trial t;
  t.problem = std::move(p);
  t.problem.file = task + " trial " + std::to_string(i);
  char number[16];
  std::snprintf(number, sizeof(number), "%03zu", i);
  t.save_as = task + "_trial" + number + ".json";
  return t;
}

void requireTissuePad(const World& world, const std::string& flag, const std::string& verb) {
  if (!world.scene->tissuePad())
    throw InputError(world.scene->path(), flag, "the scene has no tissue_pad to " + verb);
}

}  // namespace nr
