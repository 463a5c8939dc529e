#include "tasks/suture/throw_choice.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "core/input_error.h"
#include "motion/motion_check.h"
#include "planning/handoff_router.h"

namespace nr {

namespace {

std::string radText(double r) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.1f rad", r);
  return s;
}

bool better(const ThrowPair& a, const ThrowPair& b) {
  if (a.score() != b.score()) return a.score() > b.score();
  return a.manipulability() > b.manipulability();
}

}  // namespace

ThrowChooser::ThrowChooser(const World& world, MotionResolution res)
    : world_(world), mp_(world, res), drives_(world, res), query_(world.scene) {}

std::vector<DriveCandidate> ThrowChooser::feasible(
    int arm, int grasp, const std::function<DriveCandidate(const HeldBy&)>& judge,
    std::string* why) const {
  std::vector<DriveCandidate> ok;
  DriveCandidate furthest;
  bool any = false;
  for (int a : kArmNumbers) {
    if (arm != 0 && a != arm) continue;
    // Extra grasps only when asked for by index: a choice is among the grid's.
    const int n = grasp >= 0 ? world_.grasps.size() : world_.grasps.plannable();
    for (int g = 0; g < n; ++g) {
      if (grasp >= 0 && g != grasp) continue;
      DriveCandidate c = judge(HeldBy{a, g});
      if (c.feasible) {
        ok.push_back(std::move(c));
      } else if (!any || c.reached > furthest.reached) {
        furthest = std::move(c);
        any = true;
      }
    }
  }
  std::stable_sort(ok.begin(), ok.end(), [](const DriveCandidate& x, const DriveCandidate& y) {
    if (x.margin != y.margin) return x.margin > y.margin;
    return x.manipulability > y.manipulability;
  });
  if (ok.empty()) *why = any ? furthest.failure : "no holder is allowed";
  return ok;
}

bool ThrowChooser::tipHandoff(const NeedleDrive& d, const HeldBy& driver, const HeldBy& puller,
                              unsigned seed, HandoffRoute* route, std::string* why) {
  const Pose at = d.needleAt(d.psiEnd());
  // The router checks a handoff in its canonical direction (the lower-numbered arm giving); the
  // samples and the routes are the same either way.
  const HeldBy& lower = driver.arm < puller.arm ? driver : puller;
  const HeldBy& higher = driver.arm < puller.arm ? puller : driver;
  HandoffRouter router(mp_, query_, no_motion_checks_, true, 0);
  router.startSolve(seed);
  const MotionAnswer answer =
      router.check(at, lower, higher, MotionEnds{}, motionKey(at, lower, at, higher), &d);
  if (answer.ok) {
    *route = answer.route;
    return true;
  }
  // Why, from the straight handoff (the router says only that it found no way).
  const std::string who =
      "the tip handoff from " + holderName(driver) + " to " + holderName(puller);
  std::vector<WorldSample> samples;
  const MotionFailure f = mp_.handoff(at, driver, puller, &samples, {}, nullptr, &d);
  if (f == MotionFailure::kIllegalHandoff) {
    *why = who + " is no handoff: the two hold on one arm or in one arc sector";
    return false;
  }
  if (f != MotionFailure::kNone) {
    // Both hold the needle there (each passed its own motion's check): what fails is a way in
    // or out, 12 mm back along a tool's axis.
    for (const auto& [h, role] :
         {std::make_pair(puller, "the puller"), std::make_pair(driver, "the driver")}) {
      const IkResult pre = mp_.preGrasp(h, at);
      if (!pre.ok()) {
        *why = who + " cannot be made: " + role + "'s pre-grasp, " +
               std::to_string(static_cast<int>(mp_.resolution().pregrasp_back_m * 1000)) +
               " mm back along its tool axis, is not reachable (" + describe(pre) + ")";
        return false;
      }
    }
    *why = who +
           " cannot be made: a tool's straight way between the needle and its pre-grasp "
           "leaves its joint limits or jumps";
    return false;
  }
  const MotionCheck m = checkMotion(world_, query_, samples, true);
  *why = who + ": " +
         (m.ok ? std::string("its free path is blocked and no route around was found")
               : m.why.describe());
  return false;
}

ThrowChooser::Attempt ThrowChooser::pairs(const ThrowGoal& goal, const NeedleDrive& d,
                                          unsigned seed) {
  // Pullers first: the pull fails most often, and a driver is wanted only on an arm that
  // leaves the other one a puller.
  Attempt a;
  const std::vector<DriveCandidate> pullers = feasible(
      goal.puller_arm, goal.puller_grasp, [&](const HeldBy& h) { return drives_.checkPull(d, h); },
      &a.why);
  if (pullers.empty()) return a;
  a.stage = Attempt::kPullers;
  int driver_arm = goal.driver_arm;
  const bool one_arm = std::all_of(pullers.begin(), pullers.end(), [&](const DriveCandidate& c) {
    return c.held.arm == pullers.front().held.arm;
  });
  if (one_arm) {
    const int other = otherArm(pullers.front().held.arm);
    if (driver_arm != 0 && driver_arm != other) {
      a.why = "every feasible puller is on PSM" + std::to_string(pullers.front().held.arm) +
              ", the driver's arm, and one arm cannot both drive and pull";
      return a;
    }
    driver_arm = other;
  }
  const std::vector<DriveCandidate> drivers = feasible(
      driver_arm, goal.driver_grasp, [&](const HeldBy& h) { return drives_.check(d, h); }, &a.why);
  if (drivers.empty()) return a;
  a.stage = Attempt::kDrivers;
  std::vector<ThrowPair> candidates;
  for (const DriveCandidate& dr : drivers)
    for (const DriveCandidate& pu : pullers)
      if (dr.held.arm != pu.held.arm) candidates.push_back(ThrowPair{dr, pu, {}});
  std::stable_sort(candidates.begin(), candidates.end(), better);
  // The tip handoff decides the rest, in rank order: the first kRankedPairs that pass are the
  // best feasible pairs.
  std::string first_why;
  for (ThrowPair& p : candidates) {
    std::string w;
    if (tipHandoff(d, p.driver.held, p.puller.held, seed, &p.route, &w)) {
      a.pairs.push_back(std::move(p));
      if (static_cast<int>(a.pairs.size()) == kRankedPairs) break;
    } else if (first_why.empty()) {
      first_why = w;
    }
  }
  if (a.pairs.empty()) a.why = first_why;
  return a;
}

ThrowChoice ThrowChooser::choose(const ThrowGoal& goal, int number, unsigned seed,
                                 const std::string& file) {
  const auto t0 = std::chrono::steady_clock::now();
  ThrowChoice c;
  // When no psi_out admits a pair, the one that came closest says why: the furthest stage, at
  // the smallest psi_out that reached it; with no puller at any, the largest (the shortest pull,
  // the most tip grasps).
  Attempt closest;
  double closest_psi_out = psiOut(0);
  for (int k = 0; k < kPsiOutSteps; ++k) {
    c.drive = std::make_shared<const NeedleDrive>(goal.spec, kNeedleRadius, psiOut(k));
    Attempt a = pairs(goal, *c.drive, seed);
    if (!a.pairs.empty()) {
      c.ranking = std::move(a.pairs);
      c.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return c;
    }
    if (k == 0 || a.stage > closest.stage ||
        (a.stage == Attempt::kNone && closest.stage == Attempt::kNone)) {
      closest = std::move(a);
      closest_psi_out = psiOut(k);
    }
  }
  throw InfeasibleThrow(
      file, number,
      "no (driver, puller) pair on different arms can make this throw at any psi_out "
      "in [0.5, 1.2] rad; closest at psi_out " +
          radText(closest_psi_out) + ", " + closest.describe());
}

std::string ThrowChooser::Attempt::describe() const {
  switch (stage) {
    case kNone:
      return "no puller can take the whole pull; the best, " + why;
    case kPullers:
      return "pullers can, but no driver on the other arm can take the whole drive; the best, " +
             why;
    case kDrivers:
      return "drivers and pullers can, but no tip handoff between them can be made; the best, " +
             why;
  }
  return why;
}

}  // namespace nr
