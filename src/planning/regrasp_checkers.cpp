#include "planning/regrasp_checkers.h"

#include <ompl/base/SpaceInformation.h>

#include <array>

#include "world/motion_check.h"

namespace nr {
namespace ob = ompl::base;

RegraspStateValidityChecker::RegraspStateValidityChecker(const ob::SpaceInformationPtr& si,
                                                         const MotionPrimitives& mp,
                                                         SceneQuery& query, CheckCounters& counters)
    : ob::StateValidityChecker(si), mp_(mp), query_(query), counters_(counters) {}

bool RegraspStateValidityChecker::isValid(const ob::State* state) const {
  return isValid(HybridStateSpace::pose(state), HybridStateSpace::heldBy(state));
}

bool ProblemEnds::contains(const Pose& needle, const HeldBy& held) const {
  // OMPL keeps orientations as quaternions: the state read back is the end up to rounding.
  constexpr double kSame = 1e-9;
  for (const HybridState& e : states)
    if (e.held == held && translationDistance(e.needle, needle) < kSame &&
        rotationDistance(e.needle, needle) < kSame)
      return true;
  return false;
}

bool RegraspStateValidityChecker::isValid(const Pose& needle, const HeldBy& held) const {
  if (counters_.abandoned()) return false;
  ++counters_.state_checks;
  const double required = ends_.contains(needle, held) ? 0.0 : SceneModel::kPlanningClearance;
  return mp_.world().checkState(query_, needle, held, false, nullptr, required).ok();
}

RegraspMotionValidator::RegraspMotionValidator(const ob::SpaceInformationPtr& si,
                                               const MotionPrimitives& mp, SceneQuery& query,
                                               CheckCounters& counters, bool plan_routes,
                                               unsigned seed, long route_after,
                                               std::shared_ptr<MotionAnswers> answers)
    : ob::MotionValidator(si),
      mp_(mp),
      query_(query),
      counters_(counters),
      plan_routes_(plan_routes),
      seed_(seed),
      route_after_(route_after),
      answers_(answers ? std::move(answers) : std::make_shared<MotionAnswers>()) {}

RegraspMotionValidator::Key RegraspMotionValidator::keyOf(const Pose& a, const HeldBy& ha,
                                                          const Pose& b, const HeldBy& hb) {
  // The two ends in canonical order, so that a -> b and b -> a share one key.
  const bool swap = ha == hb ? MotionPrimitives::poseBefore(b, a) : hb.arm < ha.arm;
  Key key;
  size_t k = 0;
  for (const auto& [pose, held] : {swap ? std::make_pair(b, hb) : std::make_pair(a, ha),
                                   swap ? std::make_pair(a, ha) : std::make_pair(b, hb)}) {
    const PoseData p = toPoseData(pose);
    for (int i = 0; i < 3; ++i) key[k++] = p.position[i];
    for (int i = 0; i < 4; ++i) key[k++] = p.orientation_wxyz[i];
    key[k++] = held.arm * 1000 + held.grasp;
  }
  return key;
}

bool RegraspMotionValidator::check(const Pose& a, const HeldBy& ha, const Pose& b,
                                   const HeldBy& hb) const {
  if (counters_.abandoned()) return false;  // not remembered: it was not checked
  ++counters_.motion_checks;
  const Key key = keyOf(a, ha, b, hb);
  Answer known;
  if (answers_->find(key, &known) && !(known.unrouted && routing())) {
    answers_->countHit();
    return known.ok;
  }
  const Answer answer = checkSamples(a, ha, b, hb, key);
  // Abandoned meanwhile, its query may have been cancelled: the answer is not one.
  if (counters_.abandoned()) return false;
  answers_->store(key, answer);
  return answer.ok;
}

HandoffRoute RegraspMotionValidator::route(const Pose& a, const HeldBy& ha,
                                           const HeldBy& hb) const {
  const Key key = keyOf(a, ha, a, hb);
  Answer known;
  if (answers_->find(key, &known)) return known.route;
  check(a, ha, a, hb);
  answers_->find(key, &known);
  return known.route;
}

RegraspMotionValidator::Answer RegraspMotionValidator::checkSamples(const Pose& a, const HeldBy& ha,
                                                                    const Pose& b, const HeldBy& hb,
                                                                    const Key& key) const {
  Answer answer;
  if (ha == hb) {
    thread_local std::vector<WorldSample> samples;
    samples.clear();
    const bool swap = MotionPrimitives::poseBefore(b, a);
    const Pose& first = swap ? b : a;
    const Pose& last = swap ? a : b;
    const MotionEnds ends{ends_.contains(first, ha), ends_.contains(last, ha)};
    if (halves_) {
      const int steps = mp_.transferSteps(first, last);
      if (steps >= kHalvedSteps) {
        answer.ok = transferInHalves(first, last, ha, steps, ends);
        return answer;
      }
    }
    if (mp_.transfer(first, last, ha, &samples) != MotionFailure::kNone) return answer;
    answer.ok = nr::checkMotion(mp_.world(), query_, samples, false, ends).ok;
    return answer;
  }
  // A handoff leaves the needle where it is.
  if (translationDistance(a, b) > 1e-9 || rotationDistance(a, b) > 1e-9) return answer;
  const bool swap = hb.arm < ha.arm;
  return checkHandoff(a, swap ? hb : ha, swap ? ha : hb, key);
}

RegraspMotionValidator::Answer RegraspMotionValidator::checkHandoff(const Pose& at,
                                                                    const HeldBy& giver,
                                                                    const HeldBy& receiver,
                                                                    const Key& key) const {
  Answer answer;
  thread_local std::vector<WorldSample> samples, piece;
  // The giver holds at the first sample, the receiver at the last.
  const MotionEnds ends{ends_.contains(at, giver), ends_.contains(at, receiver)};
  // Checked in three pieces, the part at the needle (approach, both holding, retreat) first: a
  // handoff fails mostly there, at the jaws of both instruments, often at the first query, and
  // then its free paths are not walked (nor routed: where it fails the handoff fails whatever
  // its route). Away from a problem's end only: there the handoff's first or last samples keep
  // the end's rules (MotionEnds), which pieces checked alone would not.
  const bool in_pieces = !ends.first && !ends.last;
  // At most both free paths routed: then the handoff holds or it does not.
  for (int attempt = 0; attempt < 3; ++attempt) {
    samples.clear();
    HandoffLayout layout;
    if (mp_.handoff(at, giver, receiver, &samples, answer.route, &layout) != MotionFailure::kNone)
      return Answer{};
    const size_t core_begin = layout.end[receiver.arm - 1];
    const size_t core_end = layout.begin[giver.arm - 1];
    const auto core = [&] {
      piece.assign(samples.begin() + static_cast<long>(core_begin),
                   samples.begin() + static_cast<long>(core_end));
      return nr::checkMotion(mp_.world(), query_, piece).ok;
    };
    MotionCheck c;
    if (in_pieces) {
      // The part at the needle is the same whatever the route: checked once.
      if (attempt == 0 && !core()) return Answer{};
      // Each free path with its step into or out of the part at the needle (every sample and
      // every step of the handoff is in one of the three pieces). They rarely collide: walked
      // from their first sample, without the middle probe.
      piece.assign(samples.begin(), samples.begin() + static_cast<long>(core_begin) + 1);
      c = nr::checkMotion(mp_.world(), query_, piece, false, {}, false);
      if (c.ok) {
        piece.assign(samples.begin() + static_cast<long>(core_end) - 1, samples.end());
        c = nr::checkMotion(mp_.world(), query_, piece, false, {}, false);
        c.step += core_end - 1;
      }
    } else {
      c = nr::checkMotion(mp_.world(), query_, samples, false, ends);
    }
    if (c.ok) {
      answer.ok = true;
      return answer;
    }
    const int arm = layout.freeArmAt(c.step);
    if (arm == 0 || !answer.route.via[arm - 1].empty()) return Answer{};
    if (!routing()) {
      Answer later;
      later.unrouted = plan_routes_;
      return later;
    }
    // Routing pays only if the part at the needle holds.
    if (!in_pieces && !core()) return Answer{};
    // The free path runs between home and the pre-grasp, the other arm holding the needle.
    const HeldBy& who = arm == receiver.arm ? receiver : giver;
    const IkResult pre = mp_.preGrasp(who, at);
    if (!pre.ok()) return Answer{};
    const WorldSample& others = arm == receiver.arm ? samples.front() : samples.back();
    unsigned seed = seed_;
    for (double v : key) seed = seed * 1000003u ^ static_cast<unsigned>(std::hash<double>()(v));
    ++routes_planned_;
    const ArmPathPlanner planner(mp_, query_);
    const auto via = planner.plan(arm, pre.q, others, seed + static_cast<unsigned>(arm));
    if (!via || via->empty()) return Answer{};
    answer.route.via[arm - 1] = *via;
  }
  return Answer{};
}

bool RegraspMotionValidator::transferInHalves(const Pose& first, const Pose& last,
                                              const HeldBy& held, int steps,
                                              const MotionEnds& ends) const {
  const int middle = steps / 2;
  // Set by the half that fails: the other's inverse kinematics and scene query then stop.
  std::atomic<bool> first_failed{false}, second_failed{false};
  SceneQuery& other = *halves_->query;
  // However this half ends (a check may throw), the helper's job, which refers to this frame,
  // is waited for and both queries get their flags back.
  struct Join {
    const Halves& halves;
    SceneQuery& own;
    SceneQuery& other;
    const std::atomic<bool>* own_cancel;
    const std::atomic<bool>* other_cancel;
    std::atomic<bool>& first_failed;
    bool joined = false;
    void wait() {
      joined = true;
      own.setCancel(own_cancel);
      halves.helpers->wait(halves.helper);  // rethrows what the helper threw
      other.setCancel(other_cancel);
    }
    ~Join() {
      if (joined) return;
      first_failed = true;
      try {
        wait();
      } catch (...) {  // this thread's own error is the one on its way
      }
    }
  } join{*halves_, query_, other, query_.cancel(), other.cancel(), first_failed};
  // Samples `from` .. `to` made and checked on `query`, stopping once `stop` is set; sets `failed`
  // when they do not hold (each thread has its own samples).
  const auto half = [&](int from, int to, SceneQuery& query, const MotionEnds& half_ends,
                        const std::atomic<bool>& stop, std::atomic<bool>& failed) {
    thread_local std::vector<WorldSample> samples;
    samples.clear();
    const bool ok =
        mp_.transferPart(first, last, held, from, to, &samples, &stop) == MotionFailure::kNone &&
        nr::checkMotion(mp_.world(), query, samples, false, half_ends).ok;
    if (!ok) failed = true;
    return ok;
  };
  other.setCancel(&first_failed);
  bool second_ok = false;
  halves_->helpers->start(halves_->helper, [&] {
    second_ok =
        half(middle, steps, other, MotionEnds{false, ends.last}, first_failed, second_failed);
  });
  query_.setCancel(&second_failed);
  const bool first_ok =
      half(0, middle, query_, MotionEnds{ends.first, false}, second_failed, first_failed);
  join.wait();
  return first_ok && second_ok;
}

bool RegraspMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = check(HybridStateSpace::pose(s1), HybridStateSpace::heldBy(s1),
                        HybridStateSpace::pose(s2), HybridStateSpace::heldBy(s2));
  if (ok)
    ++valid_;
  else
    ++invalid_;
  return ok;
}

bool RegraspMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                         std::pair<ob::State*, double>& lastValid) const {
  // RRT-Connect never asks where a motion fails; answer conservatively with the start.
  const bool ok = checkMotion(s1, s2);
  if (!ok) {
    if (lastValid.first) si_->copyState(lastValid.first, s1);
    lastValid.second = 0.0;
  }
  return ok;
}

}  // namespace nr
