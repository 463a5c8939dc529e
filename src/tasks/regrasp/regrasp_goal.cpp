#include "tasks/regrasp/regrasp_goal.h"

#include "io/problem_file.h"

namespace nr {

GoalCodec regraspGoalCodec() {
  GoalCodec c;
  c.task = RegraspGoal::kTask;
  c.read = [](const JsonReader& r, const nlohmann::json& goal, int grasp_count) {
    return std::make_shared<const RegraspGoal>(readState(r, goal, "goal", grasp_count));
  };
  c.write = [](const TaskGoal& g) { return stateJson(dynamic_cast<const RegraspGoal&>(g).state); };
  return c;
}

}  // namespace nr
