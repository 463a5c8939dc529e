#include "simulation/verifier.h"

#include <algorithm>

namespace nr {

std::vector<Monitor*> Verifier::monitors(const std::vector<Monitor*>& extra) {
  extra_ = extra;
  std::vector<Monitor*> all{&needle_, &hold_, &contact_, &saturation_, &tracking_, &final_};
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

Verdict Verifier::verdict(const VerifyGoal& goal, const GraspSet& grasps, double sim_time_s) {
  Verdict v;
  v.sim_time_s = sim_time_s;
  final_.setGoal(goal, grasps[goal.held.grasp].needle_in_tip);
  for (const Monitor* m :
       std::vector<const Monitor*>{&needle_, &hold_, &contact_, &saturation_, &tracking_, &final_})
    m->judge(v);
  for (const Monitor* m : extra_) m->judge(v);
  v.verified = v.failures.empty();
  // A failure of the run as a whole (a drop, a contact, one sector held twice) is no throw's
  // own, and no throw of such a run counts as verified.
  const bool run_wide = std::any_of(v.failures.begin(), v.failures.end(),
                                    [](const std::string& f) { return f.rfind("throw ", 0) != 0; });
  if (run_wide)
    for (Verdict::Throw& t : v.throws) t.verified = false;
  return v;
}

Verdict executeAndVerify(Executor& executor, const Plan& plan, const VerifyGoal& goal,
                         const GraspSet& grasps, const FrameHook& frames, FaultHook* faults,
                         const std::vector<Monitor*>& extra, const std::atomic<bool>* stop,
                         RunSupervisor* supervisor) {
  const VerifyTolerances tol = supervisor ? supervisor->tolerances() : VerifyTolerances{};
  Verifier verifier(tol);
  // In a scene with a tissue pad, the stitch's checks too.
  StitchMonitor stitch(plan, tol.stitch_m);
  std::vector<Monitor*> all = extra;
  if (executor.scene().tissuePad()) all.push_back(&stitch);
  const double t =
      executor.run(plan, grasps, verifier.monitors(all), frames, faults, stop, supervisor);
  return verifier.verdict(goal, supervisor ? supervisor->grasps() : grasps, t);
}

}  // namespace nr
