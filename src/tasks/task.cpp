#include "tasks/task.h"

#include "tasks/task_bench.h"

namespace nr {

std::string RunOutcome::firstFailure() const {
  if (!plan) return "no plan found";
  if (check && !check->ok) return "plan check: " + check->failures.front();
  if (verdict && !verdict->verified) return verdict->failures.front();
  return "";
}

int TaskRun::handoffsNeeded(const GraspSet& grasps, const Plan* given) const {
  const HeldBy& from =
      given && !given->waypoints.empty() ? given->waypoints.front().held : start_.held;
  return handoffCount(grasps, from, goal_.held);
}

std::vector<Monitor*> TaskRun::monitors(const Plan&, const VerifyTolerances&) { return {}; }

VerifyTolerances TaskRun::tolerances(bool noisy) const {
  return noisy ? VerifyTolerances::underNoise() : VerifyTolerances{};
}

void TaskRun::report(const RunOutcome&, Report&) const {}

void TaskRun::describe(const RunOutcome&, std::ostream&) const {}

std::unique_ptr<TrialSet> Task::trials(const World& world, const BenchSettings& s) const {
  return trials_(world, s);
}

std::unique_ptr<Bench> Task::bench(const BenchOptions& o) const { return bench_(o); }

}  // namespace nr
