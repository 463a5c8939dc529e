#include "world/plan_checker.h"

#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "world/motion_check.h"

namespace nr {

WorldSample worldSampleOf(const World& world, const TrajectorySample& s) {
  WorldSample w;
  static_cast<ArmsState&>(w) = s;
  const int h = s.holder();
  if (h != 0 && world.grasps.contains(s.grasp[h - 1]))
    w.needle = world.needleFromJoints(h, s.q[h - 1], s.grasp[h - 1]);
  return w;
}

PlanCheck checkPlan(const World& world, const Plan& plan, const PlanCheckTolerances& tol) {
  PlanCheck r;
  std::set<std::string> kinds;
  auto fail = [&](const std::string& kind, const std::string& sentence) {
    r.ok = false;
    if (kinds.insert(kind).second) r.failures.push_back(sentence);
  };
  SceneQuery& query = world.queries.local();
  const long queries0 = query.queries();
  const TrajectorySample* prev = nullptr;
  WorldSample prev_world;
  bool prev_ok = false;
  PartDistances prev_distances;
  auto kindOf = [](Fault f) { return "fault " + std::to_string(static_cast<int>(f)); };
  // The plan's first and last samples are the problem's start and goal, which may lie inside
  // the clearance: the stretches next to them are checked by their own rule, the rest densely.
  std::vector<WorldSample> all;
  // A drive's samples are held to its circle (and may be in the tissue pad along it).
  std::vector<std::unique_ptr<NeedleDrive>> drives;
  for (size_t mi = 0; mi < plan.motions.size(); ++mi) {
    const Motion& m = plan.motions[mi];
    const NeedleDrive* drive = nullptr;
    if (m.type == Motion::Type::kDrive) {
      try {
        drives.push_back(std::make_unique<NeedleDrive>(m.stitch, kNeedleRadius));
        drive = drives.back().get();
      } catch (const std::invalid_argument& e) {
        fail("drive",
             "motion " + std::to_string(mi) + " is not a drive the needle can make: " + e.what());
      }
    }
    for (const TrajectorySample& s : m.trajectory) {
      all.push_back(worldSampleOf(world, s));
      all.back().drive = drive;
    }
  }
  size_t lo = 0, hi = all.empty() ? 0 : all.size() - 1;
  for (const bool from_last : {false, true}) {
    if (all.empty()) break;
    size_t clear = 0;
    const MotionCheck end = checkEndStretch(world, query, all, from_last, &clear, true);
    if (!end.ok) {
      fail(kindOf(end.why.fault), std::string("next to the ") + (from_last ? "goal" : "start") +
                                      ", sample " + std::to_string(end.step) + ": " +
                                      end.why.describe());
      continue;
    }
    (from_last ? hi : lo) = clear;
  }
  size_t index = 0;
  for (size_t mi = 0; mi < plan.motions.size(); ++mi) {
    for (const TrajectorySample& s : plan.motions[mi].trajectory) {
      ++r.samples;
      const size_t g = index++;
      std::ostringstream at;
      at << "motion " << mi << " at t = " << s.t << " s";
      bool jumped = false;
      if (prev) {
        for (int a = 0; a < 2; ++a) {
          for (int j = 0; j < 6; ++j) {
            const double step = std::abs(s.q[a][j] - prev->q[a][j]);
            if (step > (j == 2 ? tol.max_insertion_step_m : tol.max_joint_step_rad)) {
              jumped = true;
              fail("jump", at.str() + ": PSM" + std::to_string(a + 1) + " joint " +
                               PsmKinematics::jointName(j) + " jumps by " + std::to_string(step));
            }
          }
          if (std::abs(s.jaw[a] - prev->jaw[a]) > tol.max_jaw_step) {
            jumped = true;
            fail("jump", at.str() + ": PSM" + std::to_string(a + 1) + " jaw jumps");
          }
        }
        if (s.t < prev->t) fail("time", at.str() + ": time goes backwards");
      }
      const WorldSample& w = all[g];
      if (g < lo || g > hi) {
        // Checked as part of an end's stretch, the steps to its neighbours too.
        prev = &s;
        prev_world = w;
        prev_ok = false;
        continue;
      }
      const SampleCheck c =
          world.check(query, w, true, SceneModel::kPlanningClearance, /*distances=*/true);
      PartDistances distances;
      if (c.ok()) distances = partDistances(query);
      if (!c.ok()) {
        fail(kindOf(c.fault), at.str() + ": " + c.describe());
      } else if (prev && prev_ok && !jumped) {
        // The inside of the step from the previous sample (both ends valid).
        const MotionCheck inside =
            checkStep(world, query, prev_world, w, prev_distances, distances, true);
        if (!inside.ok)
          fail(kindOf(inside.why.fault),
               at.str() + ", inside the step from the sample before: " + inside.why.describe());
      }
      prev = &s;
      prev_world = w;
      prev_ok = c.ok();
      prev_distances.swap(distances);
    }
  }
  if (plan.motions.empty() && plan.waypoints.size() > 1) fail("empty", "the plan has no motions");
  r.queries = query.queries() - queries0;
  return r;
}

}  // namespace nr
