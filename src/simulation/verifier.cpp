#include "simulation/verifier.h"

namespace nr {

std::vector<Monitor*> Verifier::monitors(const SceneModel& scene,
                                         const std::vector<Monitor*>& extra) {
  all_ = {&needle_, &hold_, &contact_, &saturation_, &tracking_, &final_};
  if (scene.tissuePad()) all_.push_back(&tissue_);
  all_.insert(all_.end(), extra.begin(), extra.end());
  return all_;
}

Verdict Verifier::verdict(const VerifyGoal& goal, const GraspSet& grasps, double sim_time_s) {
  Verdict v;
  v.sim_time_s = sim_time_s;
  final_.setGoal(goal, grasps[goal.held.grasp].needle_in_tip);
  for (const Monitor* m : all_) m->judge(v);
  v.verified = v.failures.empty();
  return v;
}

Verdict executeAndVerify(Executor& executor, const Plan& plan, const VerifyGoal& goal,
                         const GraspSet& grasps, const ExecutionOptions& o) {
  Verifier verifier(plan, o.tolerances);
  try {
    const double t = executor.run(plan, grasps, verifier.monitors(executor.scene(), o.monitors), o);
    return verifier.verdict(goal, o.supervisor ? o.supervisor->grasps() : grasps, t);
  } catch (const SimulationDiverged& e) {
    // What the monitors saw before is of a state that then blew up: the divergence is the
    // verdict.
    Verdict v;
    v.sim_time_s = e.time();
    v.failures.push_back(e.what());
    return v;
  }
}

}  // namespace nr
