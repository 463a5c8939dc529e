#include "tasks/stitch/stitch_goal.h"

namespace nr {

using nlohmann::json;

namespace {

std::shared_ptr<const TaskGoal> readStitchGoal(const JsonReader& r, const json& j,
                                               int grasp_count) {
  r.onlyKnownKeys(j, "goal", {"stitch", "arm", "grasp"});
  auto g = std::make_shared<StitchGoal>();
  const json& s = r.object(j["stitch"], "goal.stitch");
  r.onlyKnownKeys(s, "goal.stitch", {"entry", "exit", "normal"});
  g->spec.entry = r.point(r.field(s, "goal.stitch", "entry"), "goal.stitch.entry");
  g->spec.exit = r.point(r.field(s, "goal.stitch", "exit"), "goal.stitch.exit");
  if (s.contains("normal")) g->spec.normal = r.point(s["normal"], "goal.stitch.normal");
  if (j.contains("arm")) g->arm = static_cast<int>(r.integer(j["arm"], "goal.arm", 1, 2));
  if (j.contains("grasp"))
    g->grasp = static_cast<int>(r.integer(j["grasp"], "goal.grasp", 0, grasp_count - 1));
  return g;
}

json stitchGoalJson(const TaskGoal& goal) {
  const StitchGoal& g = dynamic_cast<const StitchGoal&>(goal);
  json j = {{"stitch",
             {{"entry", toJson(g.spec.entry)},
              {"exit", toJson(g.spec.exit)},
              {"normal", toJson(g.spec.normal)}}}};
  if (g.arm != 0) j["arm"] = g.arm;
  if (g.grasp >= 0) j["grasp"] = g.grasp;
  return j;
}

}  // namespace

GoalCodec stitchGoalCodec() {
  return GoalCodec{StitchGoal::kTask, "stitch", &readStitchGoal, &stitchGoalJson};
}

}  // namespace nr
