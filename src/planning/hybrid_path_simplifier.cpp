#include "planning/hybrid_path_simplifier.h"

#include <algorithm>

namespace nr {

bool HybridPathSimplifier::transfer(const HybridState& a, const HybridState& b) const {
  if (translationDistance(a.needle, b.needle) == 0 && rotationDistance(a.needle, b.needle) == 0)
    return true;
  return motions_.check(a.needle, a.held, b.needle, a.held);
}

bool HybridPathSimplifier::chainAt(const Pose& pose, const HeldBy& from, const HeldBy& to,
                                   std::vector<HybridState>* out, int tries_per_stage) const {
  // Depth-first over Table II's candidates; few candidates are valid at one pose, so the
  // search is small. Each stage tries a bounded number of candidates.
  if (from == to) return true;
  int tries = 0;
  for (const HeldBy& c : nextHandoffCandidates(ctx_.grasps, from, to)) {
    if (late()) return false;
    if (!states_.isValid(pose, c)) continue;
    if (++tries > tries_per_stage) break;
    if (!motions_.check(pose, from, pose, c)) continue;
    const size_t mark = out->size();
    out->push_back(HybridState{pose, c});
    if (chainAt(pose, c, to, out, tries_per_stage)) return true;
    out->resize(mark);
  }
  return false;
}

bool HybridPathSimplifier::reduceHandoffs(std::vector<HybridState>& path) const {
  bool changed = false;
  // Widest segments first: the whole path, then shorter ones.
  for (size_t span = path.size() - 1; span >= 1; --span) {
    for (size_t i = 0; i + span < path.size(); ++i) {
      const size_t j = i + span;
      std::vector<HybridState> seg(path.begin() + static_cast<long>(i),
                                   path.begin() + static_cast<long>(j) + 1);
      if (late()) return changed;
      const int spent = countHandoffs(seg);
      const int needed = handoffCount(ctx_.grasps, path[i].held, path[j].held);
      if (spent <= needed) continue;
      // Try to do the needed handoffs at one of the segment's poses (at most kPoses of them,
      // spread along it, ends included).
      constexpr size_t kPoses = 6;
      const size_t stride = std::max<size_t>(1, (j - i + kPoses - 1) / kPoses);
      for (size_t k = i; k <= j; k = (k + stride > j && k != j) ? j : k + stride) {
        if (late()) return changed;
        const Pose& at = path[k].needle;
        if (!states_.isValid(at, path[i].held) || !states_.isValid(at, path[j].held)) continue;
        const HybridState there{at, path[i].held};
        if (!transfer(path[i], there)) continue;
        std::vector<HybridState> chain;
        if (!chainAt(at, path[i].held, path[j].held, &chain)) continue;
        if (!transfer(HybridState{at, path[j].held}, path[j])) continue;
        // i -> there (transfer), the chain at `there`, -> j (transfer); every piece checked.
        std::vector<HybridState> repl{path[i]};
        if (k != i) repl.push_back(there);
        repl.insert(repl.end(), chain.begin(), chain.end());
        if (k != j)
          repl.push_back(path[j]);
        else if (!(repl.back().held == path[j].held) ||
                 translationDistance(repl.back().needle, path[j].needle) != 0)
          repl.push_back(path[j]);
        path.erase(path.begin() + static_cast<long>(i), path.begin() + static_cast<long>(j) + 1);
        path.insert(path.begin() + static_cast<long>(i), repl.begin(), repl.end());
        changed = true;
        // The path changed shape: start over on it (each pass removes a handoff, so this ends).
        return reduceHandoffs(path) || true;
      }
    }
    if (span == 1) break;
  }
  return changed;
}

bool HybridPathSimplifier::mergeTransfers(std::vector<HybridState>& path) const {
  if (path.size() < 3) return false;
  const size_t before = path.size();
  std::vector<HybridState> out{path.front()};
  size_t i = 0;
  while (i + 1 < path.size()) {
    if (late()) {
      out.insert(out.end(), path.begin() + static_cast<long>(i) + 1, path.end());
      break;
    }
    // The furthest waypoint that the same holder reaches from i with one valid transfer.
    size_t same_end = i;
    while (same_end + 1 < path.size() && path[same_end + 1].held == path[i].held) ++same_end;
    size_t next = i + 1;
    for (size_t k = same_end; k > i + 1; --k) {
      if (motions_.check(path[i].needle, path[i].held, path[k].needle, path[k].held)) {
        next = k;
        break;
      }
    }
    out.push_back(path[next]);
    i = next;
  }
  path.swap(out);
  return path.size() != before;
}

Joints DirectPoses::draw() {
  std::lock_guard<std::mutex> lock(mutex_);
  return PsmKinematics::uniformWithinLimits(rng_);
}

bool HybridPathSimplifier::fewestHandoffs(std::vector<HybridState>& path, DirectPoses& poses,
                                          const Connect& connect) const {
  if (path.size() < 2) return false;
  const HybridState start = path.front(), goal = path.back();
  if (countHandoffs(path) <= handoffCount(ctx_.grasps, start.held, goal.held)) return false;
  // A pose is drawn until both holders hold there; a bound on the draws keeps an infeasible
  // pair of grasps from spinning.
  constexpr int kDrawsPerPose = 2000;
  // A leg: the straight transfer, else a planned one.
  auto leg = [&](const HybridState& a, const HybridState& b, std::vector<HybridState>* out) {
    if (transfer(a, b)) return true;
    return connect && !late() && connect(a, b, out);
  };
  while (poses.left() && !late()) {
    Pose at;
    bool found = false;
    for (int draw = 0; draw < kDrawsPerPose && !found; ++draw) {
      at = ctx_.needleFromJoints(start.held.arm, poses.draw(), start.held.grasp);
      // The goal holder's reach first: no query when it cannot.
      found = states_.isValid(at, goal.held) && states_.isValid(at, start.held);
    }
    if (!found || !poses.take()) return false;
    // The handoffs at the pose are what is rare (a few in a hundred poses pass): they are
    // checked first, and the legs, which may be planned, only for a pose that has them.
    // A fresh pose deserves a wider look at its chains than a pose along the path.
    constexpr int kTriesPerStage = 8;
    std::vector<HybridState> chain;
    if (!chainAt(at, start.held, goal.held, &chain, kTriesPerStage)) continue;
    std::vector<HybridState> replaced{start};
    if (!leg(start, HybridState{at, start.held}, &replaced)) continue;
    replaced.push_back(HybridState{at, start.held});
    replaced.insert(replaced.end(), chain.begin(), chain.end());
    if (!leg(HybridState{at, goal.held}, goal, &replaced)) continue;
    replaced.push_back(goal);
    path.swap(replaced);
    return true;
  }
  return false;
}

}  // namespace nr
