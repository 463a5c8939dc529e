// The throw choice's second resort (throw_choice.h): a throw no single driver and puller can
// make, made with re-grips in the tissue (docs/DESIGN.md, "Regrasps in the tissue"). The pull is
// a path along the needle's turn psi; the tip holders' reach over it comes from IK alone, and
// the world is asked only of the chains that reach lets through, best first.
#include <algorithm>
#include <map>
#include <tuple>

#include "motion/motion_check.h"
#include "planning/arm_path_planner.h"
#include "tasks/suture/throw_choice.h"

namespace nr {

namespace {

// Re-grips only while this much of the needle's turn is left before its tail leaves the exit
// (3.6 mm of the 12 mm needle's wire still in the tissue): the tissue must hold it.
constexpr double kTissueHoldsRad = 0.3;
// A re-grip takes a grasp this far past the exit (6 mm of wire): jaws that open nearer than that
// come within the clearance of the pad.
constexpr double kRegripKeepOutRad = 0.5;
// Drivers per arm, and chains, that the world is asked of before the psi_out is given up.
constexpr int kDriversPerArm = 4;
constexpr size_t kSplitsKept = 200;
constexpr int kWorldTries = 200;

// One tip holder's IK over every pull pose.
struct TipReach {
  HeldBy held;
  size_t first_usable = 0;      // the first pose whose psi lets its jaws clear of the exit
  size_t first_regrip = 0;      // the first where its open jaws can come in clear of the pad
  std::vector<size_t> run_end;  // the last pose of the run from i (no failure, no jump); npos
  std::vector<double> margin;   // the joint-limit margin at each pose
  static constexpr size_t kNone = static_cast<size_t>(-1);
  double least(size_t a, size_t b) const {
    return *std::min_element(margin.begin() + static_cast<long>(a),
                             margin.begin() + static_cast<long>(b) + 1);
  }
};

TipReach reachOf(const MotionPrimitives& mp, const NeedleDrive& d, const std::vector<Pose>& poses,
                 const HeldBy& h) {
  const World& world = mp.world();
  TipReach r;
  r.held = h;
  const size_t n = poses.size();
  const double arc = world.grasps[h.grasp].params.arc;
  auto firstPast = [&](double keep_out) {
    for (size_t i = 0; i < n; ++i)
      if (arc > NeedleDrive::kPi - (d.pullPsi(i) - d.beta()) + keep_out) return i;
    return n;
  };
  r.first_usable = firstPast(NeedleDrive::kJawKeepOut);
  r.first_regrip = firstPast(kRegripKeepOutRad);
  r.run_end.assign(n, TipReach::kNone);
  r.margin.assign(n, -1);
  std::vector<Joints> q(n);
  std::vector<char> ok(n, 0);
  for (size_t i = r.first_usable; i < n; ++i) {
    const IkResult ik = world.holdingJoints(h.arm, poses[i], h.grasp);
    ok[i] = ik.ok();
    if (!ok[i]) continue;
    q[i] = ik.q;
    r.margin[i] = jointLimitMargin(ik.q);
  }
  for (size_t i = n; i-- > r.first_usable;) {
    if (!ok[i]) continue;
    r.run_end[i] = i + 1 < n && ok[i + 1] && mp.continuous(q[i], q[i + 1]) ? r.run_end[i + 1] : i;
  }
  return r;
}

// A chain the reach lets through: a driver, the first puller (its part from pose 0 to m), and
// the one it re-grips to at m (t2 < 0: none, the first pulls the whole).
struct Chain {
  int driver, t1, t2;
  size_t m;
  int regrips;
  double score;
};

}  // namespace

bool ThrowChooser::regripClear(const NeedleDrive& d, const Pose& at, int arm, int from, int to,
                               unsigned seed, std::vector<Joints>* route) {
  std::vector<WorldSample> s;
  RegripLayout layout;
  route->clear();
  if (mp_.regrip(d, at, arm, from, to, &s, {}, &layout) != MotionFailure::kNone) return false;
  // From the first sample on: where the first fault lies says whether a route can help.
  const MotionCheck straight = checkMotion(world_, query_, s, false, MotionEnds{}, false);
  if (straight.ok) return true;
  // Blocked between the pre-grasps only (the step from the first one on): the arm path
  // planner's way round.
  if (straight.step + 1 < layout.across_begin || straight.step + 1 >= layout.across_end)
    return false;
  const Joints& from_pre = s[layout.across_begin - 1].joints(arm);
  const Joints& to_pre = s[layout.across_end - 1].joints(arm);
  // The planner's ends must keep its rule (jaws closed, away from the needle): OMPL waits for a
  // valid goal otherwise.
  WorldSample others = s[layout.across_begin];
  for (const Joints* q : {&from_pre, &to_pre}) {
    WorldSample end = others;
    end.joints(arm) = *q;
    if (!world_.check(query_, end).ok()) return false;
  }
  const std::optional<std::vector<Joints>> via =
      ArmPathPlanner(mp_, query_).plan(arm, from_pre, to_pre, others, seed);
  if (!via) return false;
  s.clear();
  if (mp_.regrip(d, at, arm, from, to, &s, *via) != MotionFailure::kNone ||
      !checkMotion(world_, query_, s, false).ok)
    return false;
  *route = *via;
  return true;
}

size_t ThrowChooser::pullPartReach(const NeedleDrive& d, const HeldBy& h, size_t a, size_t b) {
  std::vector<WorldSample> s;
  if (mp_.pullPart(d, h, d.pullPsi(a), d.pullPsi(b), &s) != MotionFailure::kNone || s.empty())
    return a - 1;
  // From the first sample on: a probe of the middle would report a later fault than the first.
  const MotionCheck c = checkMotion(world_, query_, s, false, MotionEnds{}, false);
  return c.ok ? b : a + c.step - 1;
}

namespace {

// Every tip grasp of the arms the goal allows, reached over the pull's poses.
std::vector<TipReach> tipReaches(const MotionPrimitives& mp, const NeedleDrive& d,
                                 const std::vector<Pose>& poses, int arm) {
  std::vector<TipReach> tips;
  for (int a : kArmNumbers) {
    if (arm != 0 && a != arm) continue;
    for (int g = 0; g < mp.world().grasps.plannable(); ++g)
      tips.push_back(reachOf(mp, d, poses, HeldBy{a, g}));
  }
  return tips;
}

// The pull's splits, by IK alone: a first puller t1 from the start (as far as `clear[t1]`, where
// the world lets it) taking the whole pull (t2 < 0), or to pose m where t2 (on either arm, the
// handoff rules allowing) takes over to the end; m for the best least margin of the two. Best
// first, kSplitsKept at most.
std::vector<Chain> splitsOf(const std::vector<TipReach>& tips, const std::vector<size_t>& clear,
                            size_t last, size_t hold_until, const GraspSet& grasps) {
  std::vector<Chain> splits;
  for (size_t i = 0; i < tips.size(); ++i) {
    const TipReach& t1 = tips[i];
    if (clear[i] == TipReach::kNone) continue;
    if (clear[i] == last) splits.push_back({-1, int(i), -1, last, 0, t1.least(0, last)});
    const size_t e1 = std::min(clear[i], hold_until);
    for (size_t j = 0; j < tips.size(); ++j) {
      const TipReach& t2 = tips[j];
      if (j == i || (t2.held.arm != t1.held.arm && !isLegalHandoff(grasps, t1.held, t2.held)))
        continue;
      double best = -1;
      size_t best_m = 0;
      double prefix = t1.margin[0];
      for (size_t m = 1; m <= e1; ++m) {
        prefix = std::min(prefix, t1.margin[m]);
        if (m < t2.first_regrip || t2.run_end[m] != last) continue;
        const double s = std::min(prefix, t2.least(m, last));
        if (s > best) best = s, best_m = m;
      }
      if (best >= 0) splits.push_back({-1, int(i), int(j), best_m, 1, best});
    }
  }
  std::stable_sort(splits.begin(), splits.end(),
                   [](const Chain& x, const Chain& y) { return x.score > y.score; });
  if (splits.size() > kSplitsKept) splits.resize(kSplitsKept);
  return splits;
}

// The world's answers for one psi_out's chains, each asked once: `asked` counts the questions.
class ChainAnswers {
 public:
  ChainAnswers(ThrowChooser& chooser, const NeedleDrive& d, const std::vector<Pose>& poses,
               const std::vector<TipReach>& tips, unsigned seed)
      : chooser_(chooser), d_(d), poses_(poses), tips_(tips), seed_(seed) {}
  bool part(int t, size_t a, size_t b) {
    return ask(parts_, std::make_tuple(t, a, b),
               [&] { return chooser_.pullPartReach(d_, tips_[size_t(t)].held, a, b) == b; });
  }
  // A handoff in the tissue at pose m (`route` its free paths).
  bool handoff(size_t m, const HeldBy& from, const HeldBy& to, HandoffRoute* route) {
    return ask(handoffs_, std::make_tuple(from.arm, from.grasp, to.grasp, m), route,
               [&] { return chooser_.handoffInTissue(d_, poses_[m], from, to, seed_, route); });
  }
  bool regrip(size_t m, int arm, int from, int to, std::vector<Joints>* route) {
    return ask(regrips_, std::make_tuple(arm, from, to, m), route,
               [&] { return chooser_.regripClear(d_, poses_[m], arm, from, to, seed_, route); });
  }
  int asked() const { return asked_; }

 private:
  template <typename Key, typename F>
  bool ask(std::map<Key, bool>& cache, const Key& key, F question) {
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    ++asked_;
    return cache[key] = question();
  }
  template <typename Key, typename Route, typename F>
  bool ask(std::map<Key, std::optional<Route>>& cache, const Key& key, Route* route, F question) {
    auto it = cache.find(key);
    if (it == cache.end()) {
      ++asked_;
      it = cache.emplace(key, std::nullopt).first;
      if (question()) it->second = *route;
    }
    if (it->second) *route = *it->second;
    return it->second.has_value();
  }
  ThrowChooser& chooser_;
  const NeedleDrive& d_;
  const std::vector<Pose>& poses_;
  const std::vector<TipReach>& tips_;
  unsigned seed_;
  int asked_ = 0;
  std::map<std::tuple<int, size_t, size_t>, bool> parts_;
  std::map<std::tuple<int, int, int, size_t>, std::optional<HandoffRoute>> handoffs_;
  std::map<std::tuple<int, int, int, size_t>, std::optional<std::vector<Joints>>> regrips_;
};

// Whether chain c's changes of hands and parts keep the world's rule (its driver's drive asked
// before), and its pair when they do.
std::optional<ThrowPair> madeChain(const Chain& c, const DriveCandidate& driver,
                                   const std::vector<TipReach>& tips, const NeedleDrive& d,
                                   size_t last, ChainAnswers& world) {
  const TipReach& t1 = tips[size_t(c.t1)];
  ThrowPair p;
  p.driver = driver;
  p.puller.held = t1.held;
  p.puller.feasible = true;
  p.puller.margin = t1.least(0, c.m);
  if (c.t2 >= 0) {
    const TipReach& t2 = tips[size_t(c.t2)];
    PullRegrip mid{d.pullPsi(c.m), t2.held, {}, {}};
    const bool changed =
        t2.held.arm == t1.held.arm
            ? world.regrip(c.m, t2.held.arm, t1.held.grasp, t2.held.grasp, &mid.route)
            : world.handoff(c.m, t1.held, t2.held, &mid.handoff);
    if (!changed || !world.part(c.t2, c.m, last)) return std::nullopt;
    p.regrips.push_back(std::move(mid));
    p.regrip_margin = t2.least(c.m, last);
  }
  const bool tip =
      driver.held.arm == t1.held.arm
          ? world.regrip(0, t1.held.arm, driver.held.grasp, t1.held.grasp, &p.tip_route)
          : world.handoff(0, driver.held, t1.held, &p.route);
  if (!tip) return std::nullopt;
  return p;
}

}  // namespace

std::optional<ThrowPair> ThrowChooser::withRegrips(const ThrowGoal& goal, const NeedleDrive& d,
                                                   unsigned seed) {
  const std::vector<Pose> poses = d.pullPoses();
  const size_t last = poses.size() - 1;
  const size_t hold_until = d.pullIndex(NeedleDrive::kPi + d.beta() - kTissueHoldsRad);
  const std::vector<TipReach> tips = tipReaches(mp_, d, poses, goal.puller_arm);
  // Where the world lets each first puller pull from the start: most fail within a few
  // samples, at the pad.
  std::vector<size_t> clear(tips.size(), TipReach::kNone);
  for (size_t i = 0; i < tips.size(); ++i) {
    const TipReach& t = tips[i];
    if (t.first_usable == 0 && t.run_end[0] != TipReach::kNone &&
        (goal.puller_grasp < 0 || t.held.grasp == goal.puller_grasp))
      // A run that ends in the lift is asked only as far as a re-grip can take over.
      clear[i] = pullPartReach(d, t.held, 0,
                               t.run_end[0] == last ? last : std::min(t.run_end[0], hold_until));
  }
  const std::vector<Chain> splits = splitsOf(tips, clear, last, hold_until, world_.grasps);
  Holders drivers(drives_, d, DriveChecker::Motion::kDrive, goal.driver_arm, goal.driver_grasp);
  std::vector<Chain> chains;
  int per_arm[3] = {0, 0, 0};
  for (int di : drivers.rankedMade()) {
    const int a = drivers.candidate(di).held.arm;
    if (per_arm[a]++ >= kDriversPerArm) continue;
    for (Chain c : splits) {
      c.driver = di;
      c.regrips += a == tips[size_t(c.t1)].held.arm ? 1 : 0;
      if (c.regrips == 0) continue;  // the plain choice's: it refused it
      c.score = std::min(c.score, drivers.candidate(di).margin);
      chains.push_back(c);
    }
  }
  std::stable_sort(chains.begin(), chains.end(), [](const Chain& x, const Chain& y) {
    if (x.regrips != y.regrips) return x.regrips < y.regrips;
    return x.score > y.score;
  });
  ChainAnswers world(*this, d, poses, tips, seed);
  for (const Chain& c : chains) {
    if (world.asked() >= kWorldTries) break;
    if (!drivers.feasible(c.driver)) continue;
    std::optional<ThrowPair> p = madeChain(c, drivers.candidate(c.driver), tips, d, last, world);
    if (p) return p;
  }
  return std::nullopt;
}

}  // namespace nr
