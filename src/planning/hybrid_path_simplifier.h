// Owns shortening solved hybrid paths without ever adding a handoff: a segment whose holders are
// fewer handoffs apart (Table I) than the path spends between them is replaced, when the motions
// check, by a transfer to one of its poses, the minimal chain of handoffs there, and a transfer
// on; then chains of transfers under one holder are merged into one. Every new motion is
// checked by the same motion validator as the planner's.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <random>
#include <vector>

#include "core/cancel_token.h"
#include "planning/regrasp_checkers.h"

namespace nr {

// The direct search's poses (HybridPathSimplifier::fewestHandoffs): joint vectors drawn from one
// generator in one order, handed out to whichever thread asks next, and a budget of poses to
// try. One thread sees exactly the draws it would with the generator to itself; several share
// them, so that together they try the poses one would, sooner.
class DirectPoses {
 public:
  DirectPoses(std::mt19937 rng, int attempts) : rng_(rng), left_(attempts) {}
  // False once the budget is spent.
  bool left() const { return left_.load() > 0; }
  Joints draw();
  // Counts a pose to try against the budget; false if it was already spent.
  bool take() { return left_.fetch_sub(1) > 0; }

 private:
  std::mutex mutex_;
  std::mt19937 rng_;
  std::atomic<int> left_;
};

class HybridPathSimplifier {
 public:
  // `deadline` bounds the work: past it, or once `*cancel` is cancelled (another thread won),
  // no new replacement is started (each one is whole and checked, so stopping between them
  // leaves a valid path).
  HybridPathSimplifier(
      const World& ctx, const RegraspStateValidityChecker& states,
      const RegraspMotionValidator& motions,
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
      const CancelToken* cancel = nullptr)
      : ctx_(ctx), states_(states), motions_(motions), deadline_(deadline), cancel_(cancel) {}

  // Returns true when the path changed. The result starts and ends where the input did.
  bool reduceHandoffs(std::vector<HybridState>& path) const;
  bool mergeTransfers(std::vector<HybridState>& path) const;
  // Joins two states of one holder by transfers only, appending the states strictly between
  // (a planned leg); false when it found none.
  using Connect =
      std::function<bool(const HybridState&, const HybridState&, std::vector<HybridState>*)>;
  // When the path spends more handoffs than Table I needs between its ends: fresh poses where
  // the start and the goal holder both hold the needle (drawn from the start arm's joints from
  // `poses`), each tried for the minimal chain of handoffs there, then joined to the start and
  // the goal by a straight transfer or, failing that, by `connect`, until one checks or the
  // budget of poses is spent. True when it replaced the path. Several threads may search at
  // once on one `poses`, each with its own simplifier.
  bool fewestHandoffs(std::vector<HybridState>& path, DirectPoses& poses,
                      const Connect& connect = {}) const;

  // reduceHandoffs tries candidates in a fixed order and takes the first that checks. A FirstOf
  // finds that first one: the first i in [0, n) for which test(i, s) holds (n if none), `s` being
  // the simplifier of the thread that tests i. Without one, this simplifier tests them in order;
  // the polish hands some to the solve's other threads, each with a simplifier on its own
  // checkers (path_polish.h).
  using Test = std::function<bool(size_t, const HybridPathSimplifier&)>;
  using FirstOf = std::function<size_t(size_t, const Test&)>;
  void setFirstOf(FirstOf first_of) { first_of_ = std::move(first_of); }

 private:
  size_t firstOf(size_t n, const Test& test) const;
  // Whether the handoffs path[i] -> path[j] spends can all happen at path[k]'s pose, joined to
  // path[i] and path[j] by transfers: the checked replacement of path[i..j] in `out`.
  bool replacementAt(const std::vector<HybridState>& path, size_t i, size_t j, size_t k,
                     std::vector<HybridState>* out) const;
  // Merges the run path[first..last] of one holder: the indices it keeps, in `kept`.
  void mergeRun(const std::vector<HybridState>& path, size_t first, size_t last,
                std::vector<size_t>* kept) const;
  // The minimal holder chain from `from` to `to` at `pose`, each step a checked handoff.
  bool chainAt(const Pose& pose, const HeldBy& from, const HeldBy& to,
               std::vector<HybridState>* out, int tries_per_stage = 3) const;
  bool transfer(const HybridState& a, const HybridState& b) const;
  const World& ctx_;
  const RegraspStateValidityChecker& states_;
  const RegraspMotionValidator& motions_;
  std::chrono::steady_clock::time_point deadline_;
  const CancelToken* cancel_;
  FirstOf first_of_;
  bool late() const {
    return (cancel_ && cancel_->cancelled()) || std::chrono::steady_clock::now() > deadline_;
  }
};

}  // namespace nr
