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

#include "planning/regrasp_checkers.h"
#include "planning/regrasp_planner.h"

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
  // `deadline` bounds the work: past it no new replacement is started (each one is whole and
  // checked, so stopping between them leaves a valid path).
  HybridPathSimplifier(
      const World& ctx, const RegraspStateValidityChecker& states,
      const RegraspMotionValidator& motions,
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
      const CheckCounters* counters = nullptr)
      : ctx_(ctx), states_(states), motions_(motions), deadline_(deadline), counters_(counters) {}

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

 private:
  // The minimal holder chain from `from` to `to` at `pose`, each step a checked handoff.
  bool chainAt(const Pose& pose, const HeldBy& from, const HeldBy& to,
               std::vector<HybridState>* out, int tries_per_stage = 3) const;
  bool transfer(const HybridState& a, const HybridState& b) const;
  const World& ctx_;
  const RegraspStateValidityChecker& states_;
  const RegraspMotionValidator& motions_;
  std::chrono::steady_clock::time_point deadline_;
  const CheckCounters* counters_;  // its search was abandoned (another won): stop too
  bool late() const {
    return (counters_ && counters_->abandoned()) || std::chrono::steady_clock::now() > deadline_;
  }
};

}  // namespace nr
