#include "tasks/task_bench.h"

#include <algorithm>
#include <chrono>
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

}  // namespace nr
