#include "planning/plan_checker.h"

#include <set>
#include <sstream>

namespace nr {

PlanCheck checkPlan(const RegraspContext& ctx, const Plan& plan, const PlanCheckTolerances& tol) {
  PlanCheck r;
  std::set<std::string> kinds;
  auto fail = [&](const std::string& kind, const std::string& sentence) {
    r.ok = false;
    if (kinds.insert(kind).second) r.failures.push_back(sentence);
  };
  SceneQuery& query = ctx.queries.local();
  const TrajectorySample* prev = nullptr;
  for (size_t mi = 0; mi < plan.motions.size(); ++mi) {
    for (const TrajectorySample& s : plan.motions[mi].trajectory) {
      ++r.samples;
      std::ostringstream at;
      at << "motion " << mi << " at t = " << s.t << " s";
      for (int a = 0; a < 2; ++a) {
        int j = -1;
        if (!PsmKinematics::withinLimits(s.q[a], &j))
          fail("limits", at.str() + ": PSM" + std::to_string(a + 1) + " joint " +
                             PsmKinematics::jointName(j) + " is outside its limits");
      }
      if (prev) {
        for (int a = 0; a < 2; ++a) {
          for (int j = 0; j < 6; ++j) {
            const double step = std::abs(s.q[a][j] - prev->q[a][j]);
            if (step > (j == 2 ? tol.max_insertion_step_m : tol.max_joint_step_rad))
              fail("jump", at.str() + ": PSM" + std::to_string(a + 1) + " joint " +
                               PsmKinematics::jointName(j) + " jumps by " + std::to_string(step));
          }
          if (std::abs(s.jaw[a] - prev->jaw[a]) > tol.max_jaw_step)
            fail("jump", at.str() + ": PSM" + std::to_string(a + 1) + " jaw jumps");
        }
        if (s.t < prev->t) fail("time", at.str() + ": time goes backwards");
      }
      prev = &s;
      const int holders = (s.grasp[0] >= 0) + (s.grasp[1] >= 0);
      if (holders == 0) {
        fail("holder", at.str() + ": no arm holds the needle");
        continue;
      }
      Pose needle[2];
      for (int a = 0; a < 2; ++a)
        if (s.grasp[a] >= 0) needle[a] = ctx.needleFromJoints(a + 1, s.q[a], s.grasp[a]);
      const int h = s.grasp[0] >= 0 ? 0 : 1;
      if (holders == 2) {
        if (translationDistance(needle[0], needle[1]) > tol.agree_m ||
            rotationDistance(needle[0], needle[1]) > tol.agree_rad)
          fail("agree", at.str() + ": the needle poses implied by the two holding arms disagree");
        if (ctx.grasps.sector(s.grasp[0]) == ctx.grasps.sector(s.grasp[1]))
          fail("sector", at.str() + ": both grippers hold sector " +
                             std::to_string(ctx.grasps.sector(s.grasp[0])));
      }
      SceneConfig c;
      for (int a = 0; a < 2; ++a) {
        c.q[a] = s.q[a];
        c.jaw[a] = s.jaw[a];
      }
      c.needle = needle[h];
      AllowedContacts allowed;
      allowed.jaws_needle[0] = s.grasp[0] >= 0 || s.at_needle[0];
      allowed.jaws_needle[1] = s.grasp[1] >= 0 || s.at_needle[1];
      std::vector<ContactPair> why;
      if (query.inCollision(c, allowed, &why))
        fail("collision", at.str() + ": " + why.front().body1 +
                              " comes within the 1 mm clearance of " + why.front().body2);
    }
  }
  if (plan.motions.empty() && plan.waypoints.size() > 1) fail("empty", "the plan has no motions");
  return r;
}

}  // namespace nr
