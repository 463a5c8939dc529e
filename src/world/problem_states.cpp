#include "world/problem_states.h"

#include "core/input_error.h"

namespace nr {

HybridState resolveState(const World& world, SceneQuery& query, const StateSpec& spec,
                         const std::string& file, const std::string& field) {
  HybridState w;
  w.held = HeldBy{spec.arm, spec.grasp};
  SampleCheck c;
  std::string where = field;
  if (spec.joints) {
    int j = -1;
    if (!PsmKinematics::withinLimits(*spec.joints, &j))
      throw InputError(file, field + ".joints[" + std::to_string(j) + "]",
                       std::string(PsmKinematics::jointName(j)) + " is outside its limits");
    w.needle = world.needleFromJoints(spec.arm, *spec.joints, spec.grasp);
    c = world.check(query, world.holding(w.held, *spec.joints, w.needle), true, 0.0);
  } else {
    w.needle = toPose(*spec.needle);
    c = world.checkState(query, w.needle, w.held, true, nullptr, 0.0);
    where = field + ".needle";
  }
  switch (c.fault) {
    case Fault::kNone:
      return w;
    case Fault::kUnreachable:
      throw InputError(file, where,
                       "PSM" + std::to_string(spec.arm) +
                           " cannot hold the needle there with grasp " +
                           std::to_string(spec.grasp) + ": " + describe(c.ik));
    case Fault::kCollision:
      throw InputError(file, field, "state is in collision: " + c.describe());
    case Fault::kOutOfView:
      throw InputError(file, field,
                       "the needle is outside the endoscope's view (planning keeps it in view)");
    default:
      throw InputError(file, field, c.describe());
  }
}

}  // namespace nr
