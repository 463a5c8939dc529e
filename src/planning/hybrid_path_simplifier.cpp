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

size_t HybridPathSimplifier::firstOf(size_t n, const Test& test) const {
  if (first_of_) return first_of_(n, test);
  for (size_t i = 0; i < n; ++i)
    if (test(i, *this)) return i;
  return n;
}

bool HybridPathSimplifier::replacementAt(const std::vector<HybridState>& path, size_t i, size_t j,
                                         size_t k, std::vector<HybridState>* out) const {
  if (late()) return false;
  const Pose& at = path[k].needle;
  if (!states_.isValid(at, path[i].held) || !states_.isValid(at, path[j].held)) return false;
  const HybridState there{at, path[i].held};
  if (!transfer(path[i], there)) return false;
  std::vector<HybridState> chain;
  if (!chainAt(at, path[i].held, path[j].held, &chain)) return false;
  if (!transfer(HybridState{at, path[j].held}, path[j])) return false;
  // i -> there (transfer), the chain at `there`, -> j (transfer); every piece checked.
  out->assign({path[i]});
  if (k != i) out->push_back(there);
  out->insert(out->end(), chain.begin(), chain.end());
  if (k != j)
    out->push_back(path[j]);
  else if (!(out->back().held == path[j].held) ||
           translationDistance(out->back().needle, path[j].needle) != 0)
    out->push_back(path[j]);
  return true;
}

bool HybridPathSimplifier::reduceHandoffs(std::vector<HybridState>& path) const {
  if (path.size() < 3) return false;  // one step spends what it needs
  struct Candidate {
    size_t i, j, k;
  };
  bool changed = false;
  // Each replacement removes a handoff, so this ends.
  for (;;) {
    // Widest segments first: the whole path, then shorter ones. The needed handoffs are tried
    // at one of the segment's poses (at most kPoses of them, spread along it, ends included).
    std::vector<Candidate> candidates;
    for (size_t span = path.size() - 1; span >= 1; --span) {
      for (size_t i = 0; i + span < path.size(); ++i) {
        const size_t j = i + span;
        const std::vector<HybridState> seg(path.begin() + static_cast<long>(i),
                                           path.begin() + static_cast<long>(j) + 1);
        if (countHandoffs(seg) <= handoffCount(ctx_.grasps, path[i].held, path[j].held)) continue;
        constexpr size_t kPoses = 6;
        const size_t stride = std::max<size_t>(1, (j - i + kPoses - 1) / kPoses);
        for (size_t k = i; k <= j; k = (k + stride > j && k != j) ? j : k + stride)
          candidates.push_back(Candidate{i, j, k});
      }
      if (span == 1) break;
    }
    std::vector<std::vector<HybridState>> replacements(candidates.size());
    const size_t found = firstOf(candidates.size(), [&](size_t c, const HybridPathSimplifier& s) {
      const Candidate& x = candidates[c];
      return s.replacementAt(path, x.i, x.j, x.k, &replacements[c]);
    });
    if (found == candidates.size()) return changed;
    // The path changed shape: start over on it.
    const Candidate& x = candidates[found];
    path.erase(path.begin() + static_cast<long>(x.i), path.begin() + static_cast<long>(x.j) + 1);
    path.insert(path.begin() + static_cast<long>(x.i), replacements[found].begin(),
                replacements[found].end());
    changed = true;
  }
}

void HybridPathSimplifier::mergeRun(const std::vector<HybridState>& path, size_t first, size_t last,
                                    std::vector<size_t>* kept) const {
  kept->assign({first});
  size_t i = first;
  while (i < last) {
    if (late()) {
      for (size_t k = i + 1; k <= last; ++k) kept->push_back(k);
      return;
    }
    // The furthest waypoint of the run that i reaches with one valid transfer.
    size_t next = i + 1;
    for (size_t k = last; k > i + 1; --k)
      if (motions_.check(path[i].needle, path[i].held, path[k].needle, path[k].held)) {
        next = k;
        break;
      }
    kept->push_back(next);
    i = next;
  }
}

bool HybridPathSimplifier::mergeTransfers(std::vector<HybridState>& path) const {
  if (path.size() < 3) return false;
  // The runs of one holder: a merge never crosses a handoff, so each run is merged on its own
  // (one after another: with helpers, each long transfer is checked in halves on two threads,
  // RegraspMotionValidator::setHalves).
  std::vector<HybridState> out;
  std::vector<size_t> kept;
  for (size_t a = 0; a < path.size();) {
    size_t b = a;
    while (b + 1 < path.size() && path[b + 1].held == path[a].held) ++b;
    mergeRun(path, a, b, &kept);
    for (size_t k : kept) out.push_back(path[k]);
    a = b + 1;
  }
  const bool changed = out.size() != path.size();
  path.swap(out);
  return changed;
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
