#include "uncertainty/loop_task.h"

#include "planning/plan_builder.h"

namespace nr {

RestResult appendRegraspLeg(const RestRequest& q, const HybridState& from, const HybridState& to,
                            Plan& rest) {
  RestResult r;
  SceneQuery query(q.world.scene);
  // Ends the planner could not stand on (as a problem's, they may touch, nothing more) would
  // only run out its time: say why instead.
  for (const auto& [end, name] : {std::make_pair(&from, "from"), std::make_pair(&to, "to")}) {
    const SampleCheck c = q.world.checkState(query, end->needle, end->held, false, nullptr, 0.0);
    if (!c.ok()) {
      r.status = RestStatus::kFailed;
      r.why = std::string("no plan ") + name + " the believed state of " + holderName(end->held) +
              ": " + c.describe();
      return r;
    }
  }
  const PlanningResult result = q.planner.solve(from, to, q.time_limit_s, q.seed, q.stop);
  ++r.solves;
  if (!result.solved) {
    r.status = RestStatus::kFailed;
    r.why = "no plan from the believed grasp " + holderName(from.held);
    return r;
  }
  appendRegrasp(rest, q.planner.primitives(), result);
  r.status = RestStatus::kMade;
  return r;
}

}  // namespace nr
