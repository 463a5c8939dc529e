#include "planning/problem_states.h"

#include "io/input_error.h"

namespace nr {

HybridWaypoint resolveState(const RegraspContext& ctx, const StateSpec& spec,
                            const std::string& file, const std::string& field) {
  HybridWaypoint w;
  w.held = HeldBy{spec.arm, spec.grasp};
  Joints q;
  if (spec.joints) {
    int j = -1;
    if (!PsmKinematics::withinLimits(*spec.joints, &j))
      throw InputError(file, field + ".joints[" + std::to_string(j) + "]",
                       std::string(PsmKinematics::jointName(j)) + " is outside its limits");
    q = *spec.joints;
    w.needle = ctx.needleFromJoints(spec.arm, q, spec.grasp);
  } else {
    w.needle = toPose(*spec.needle);
    const IkResult ik = PsmKinematics::inverse(ctx.tipInBase(spec.arm, w.needle, spec.grasp));
    if (!ik.ok())
      throw InputError(file, field + ".needle",
                       "PSM" + std::to_string(spec.arm) +
                           " cannot hold the needle there with grasp " +
                           std::to_string(spec.grasp) + ": " + describe(ik));
    q = ik.q;
  }
  SceneConfig c;
  c.q[spec.arm - 1] = q;
  c.needle = w.needle;
  std::vector<ContactPair> why;
  if (ctx.queries.local().inCollision(c, AllowedContacts::holding(spec.arm), &why))
    throw InputError(
        file, field,
        "state is in collision: " + why.front().body1 + " touches " + why.front().body2);
  if (!ctx.needleInView(w.needle))
    throw InputError(file, field,
                     "the needle is outside the endoscope's view (planning keeps it in view)");
  return w;
}

}  // namespace nr
