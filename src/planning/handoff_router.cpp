#include "planning/handoff_router.h"

#include <functional>

#include "core/seeds.h"
#include "planning/arm_path_planner.h"

namespace nr {

bool HandoffRouter::coreHolds(const HandoffLayout& layout, const HeldBy& giver,
                              const HeldBy& receiver) const {
  const auto begin = samples_.begin();
  piece_.assign(begin + static_cast<long>(layout.endOf(receiver.arm)),
                begin + static_cast<long>(layout.beginOf(giver.arm)));
  return checkMotion(mp_.world(), query_, piece_).ok;
}

MotionCheck HandoffRouter::freePaths(const HandoffLayout& layout, const HeldBy& giver,
                                     const HeldBy& receiver) const {
  // Each free path with its step into or out of the part at the needle (every sample and every
  // step of the handoff is in one of the three pieces). They rarely collide: walked from their
  // first sample, without the middle probe.
  const size_t core_begin = layout.endOf(receiver.arm), core_end = layout.beginOf(giver.arm);
  piece_.assign(samples_.begin(), samples_.begin() + static_cast<long>(core_begin) + 1);
  MotionCheck c = checkMotion(mp_.world(), query_, piece_, false, {}, false);
  if (!c.ok) return c;
  piece_.assign(samples_.begin() + static_cast<long>(core_end) - 1, samples_.end());
  c = checkMotion(mp_.world(), query_, piece_, false, {}, false);
  c.step += core_end - 1;
  return c;
}

MotionAnswer HandoffRouter::check(const Pose& at, const HeldBy& giver, const HeldBy& receiver,
                                  const MotionEnds& ends, const MotionKey& key,
                                  const NeedleDrive* in_tissue) const {
  // Checked in three pieces, the part at the needle (approach, both holding, retreat) first: a
  // handoff fails mostly there, at the jaws of both instruments, often at the first query, and
  // then its free paths are not walked (nor routed: where it fails the handoff fails whatever
  // its route). Away from a problem's end only: there the handoff's first or last samples keep
  // the end's rules (MotionEnds), which pieces checked alone would not.
  const bool in_pieces = !ends.first && !ends.last;
  MotionAnswer answer;
  // At most both free paths routed: then the handoff holds or it does not.
  for (int attempt = 0; attempt < 3; ++attempt) {
    samples_.clear();
    HandoffLayout layout;
    if (mp_.handoff(at, giver, receiver, &samples_, answer.route, &layout, in_tissue) !=
        MotionFailure::kNone)
      return MotionAnswer{};
    // The part at the needle is the same whatever the route: checked once.
    if (in_pieces && attempt == 0 && !coreHolds(layout, giver, receiver)) return MotionAnswer{};
    const MotionCheck c = in_pieces ? freePaths(layout, giver, receiver)
                                    : checkMotion(mp_.world(), query_, samples_, false, ends);
    if (c.ok) {
      answer.ok = true;
      return answer;
    }
    const int arm = layout.freeArmAt(c.step);
    if (arm == 0 || !answer.route.of(arm).empty()) return MotionAnswer{};
    if (!routing()) {
      MotionAnswer later;
      later.unrouted = plan_routes_;
      return later;
    }
    // Routing pays only if the part at the needle holds.
    if (!in_pieces && !coreHolds(layout, giver, receiver)) return MotionAnswer{};
    if (!route(arm, at, giver, receiver, key, &answer.route)) return MotionAnswer{};
  }
  return MotionAnswer{};
}

bool HandoffRouter::route(int arm, const Pose& at, const HeldBy& giver, const HeldBy& receiver,
                          const MotionKey& key, HandoffRoute* route) const {
  // The free path runs between home and the pre-grasp, the other arm holding the needle.
  const HeldBy& who = arm == receiver.arm ? receiver : giver;
  const IkResult pre = mp_.preGrasp(who, at);
  if (!pre.ok()) return false;
  const WorldSample& others = arm == receiver.arm ? samples_.front() : samples_.back();
  unsigned seed = seed_;
  for (double v : key)
    seed = seed * kFoldMultiplier ^ static_cast<unsigned>(std::hash<double>()(v));
  ++routes_planned_;
  const ArmPathPlanner planner(mp_, query_);
  const auto via = planner.plan(arm, pre.q, others, seed + static_cast<unsigned>(arm));
  if (!via || via->empty()) return false;
  route->of(arm) = *via;
  return true;
}

}  // namespace nr
