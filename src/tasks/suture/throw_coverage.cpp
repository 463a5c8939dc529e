// The throw choice's last word on a refused throw (throw_choice.h): where along the throw's psi
// no holder keeps the world's rule at all, whatever the others do. A holder covers a psi when
// it holds the needle there within its joint limits, its jaws clear of the tissue, and that
// instant keeps the one rule (the other arm at home). A gap in that cover is what no dVRK with
// these grasps can make, re-grips or not; a throw covered throughout is refused for the joins
// (the wrist running out within one holder's part, or no way in for the next).
#include <algorithm>

#include "core/number_text.h"
#include "tasks/suture/throw_choice.h"

namespace nr {

namespace {

// The holders that may hold the needle at one instant of the throw: a driver (its jaws out of
// the tissue for the whole drive) or, in the pull, a tip grasp whose jaws clear the exit at
// `psi`. A goal's puller grasp limits only who takes the tip: re-grips may take any other.
std::vector<HeldBy> holdersAt(const World& world, const ThrowGoal& goal, const NeedleDrive& d,
                              bool in_pull, double psi) {
  std::vector<HeldBy> out;
  const int arm = in_pull ? goal.puller_arm : goal.driver_arm;
  const int only = in_pull ? -1 : goal.driver_grasp;
  for (int a : kArmNumbers) {
    if (arm != 0 && a != arm) continue;
    for (int g = 0; g < world.grasps.plannable(); ++g) {
      if (only >= 0 && g != only) continue;
      const double arc = world.grasps[g].params.arc;
      const bool clear = in_pull ? d.clearOfExit(arc, psi) : d.usable(arc);
      if (clear) out.push_back({a, g});
    }
  }
  return out;
}

}  // namespace

ThrowChooser::Cover ThrowChooser::coverAt(const ThrowGoal& goal, const NeedleDrive& d,
                                          const Pose& pose, double psi, bool in_pull) {
  // The holders within their limits, the largest margin first: the one the refusal names.
  struct Within {
    double margin;
    HeldBy held;
    WorldSample sample;
  };
  std::vector<Within> within;
  for (const HeldBy& h : holdersAt(world_, goal, d, in_pull, psi)) {
    const IkResult ik = world_.holdingJoints(h.arm, pose, h.grasp);
    if (!ik.ok()) continue;
    WorldSample s = world_.holding(h, ik.q, pose);
    s.drive = &d;
    s.lifting = in_pull;
    within.push_back({jointLimitMargin(ik.q), h, s});
  }
  std::stable_sort(within.begin(), within.end(),
                   [](const Within& x, const Within& y) { return x.margin > y.margin; });
  for (const Within& w : within)
    if (world_.check(query_, w.sample).ok()) return {true, ""};
  if (within.empty())
    return {false, std::string("no ") + (in_pull ? "tip grasp clear of the exit" : "driver") +
                       " the goal allows holds the needle there within its joint limits"};
  const Within& best = within.front();
  return {false, "the best, " + holderName(best.held) + ", " +
                     world_.check(query_, best.sample, true).describe()};
}

ThrowChooser::Gap ThrowChooser::firstGap(const ThrowGoal& goal, const NeedleDrive& d) {
  // The throw's instants in order: the drive's, then the pull's (its lift at psi_pull).
  struct Instant {
    Pose pose;
    double psi;
    bool in_pull;
  };
  std::vector<Instant> instants;
  for (double psi : d.samplePsis()) instants.push_back({d.needleAt(psi), psi, false});
  size_t turns = 0;
  const std::vector<Pose> pull = d.pullPoses(&turns);
  for (size_t i = 1; i < pull.size(); ++i)  // the first is the drive's last
    instants.push_back({pull[i], i < turns ? d.pullPsi(i) : d.psiPull(), true});
  size_t first = instants.size(), last = 0;
  std::string why;
  for (size_t i = 0; i < instants.size(); ++i) {
    const Instant& t = instants[i];
    const Cover c = coverAt(goal, d, t.pose, t.psi, t.in_pull);
    if (c.covered) {
      if (first < instants.size()) break;  // the first gap ends here
      continue;
    }
    if (first == instants.size()) first = i, why = c.why;
    last = i;
  }
  const std::string at = "at psi_out " + significant(d.psiOut()) + " rad";
  if (first == instants.size())
    return {0, at + " some holder keeps the world's rule at every psi from " +
                   significant(instants.front().psi) + " to " + significant(d.psiPull()) +
                   " rad: what fails is the joins (a holder's wrist running out within its "
                   "part, or no way in for the next)"};
  const Instant &a = instants[first], &b = instants[last];
  const std::string part =
      a.in_pull ? (a.psi == d.psiPull() ? "the pull's lift" : "the pull") : "the drive";
  return {last - first + 1, at + " no holder keeps the world's rule from psi " +
                                significant(a.psi) + " to " + significant(b.psi) + " rad (" + part +
                                "); at " + significant(a.psi) + " rad " + why};
}

std::string ThrowChooser::uncovered(const ThrowGoal& goal) {
  // The psi_out with the shortest gap: a throw covered throughout at one is refused for its
  // joins alone.
  Gap best{0, ""};
  for (int k = 0; k < kPsiOutSteps; ++k) {
    Gap g = firstGap(goal, NeedleDrive(goal.spec, kNeedleRadius, psiOut(k)));
    if (g.instants == 0) return g.text;
    if (best.text.empty() || g.instants < best.instants) best = std::move(g);
  }
  return best.text;
}

}  // namespace nr
