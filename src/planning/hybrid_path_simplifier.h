// Owns shortening solved hybrid paths without ever adding a handoff: a segment whose holders are
// fewer handoffs apart (Table I) than the path spends between them is replaced, when the motions
// check, by a transfer to one of its poses, the minimal chain of handoffs there, and a transfer
// on; then chains of transfers under one holder are merged into one. Every new motion is
// checked by the same motion validator as the planner's.
#pragma once

#include <chrono>
#include <vector>

#include "planning/regrasp_checkers.h"
#include "planning/regrasp_planner.h"

namespace nr {

class HybridPathSimplifier {
 public:
  // `deadline` bounds the work: past it no new replacement is started (each one is whole and
  // checked, so stopping between them leaves a valid path).
  HybridPathSimplifier(
      const World& ctx, const RegraspStateValidityChecker& states,
      const RegraspMotionValidator& motions,
      std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max())
      : ctx_(ctx), states_(states), motions_(motions), deadline_(deadline) {}

  // Returns true when the path changed. The result starts and ends where the input did.
  bool reduceHandoffs(std::vector<HybridState>& path) const;
  bool mergeTransfers(std::vector<HybridState>& path) const;

 private:
  // The minimal holder chain from `from` to `to` at `pose`, each step a checked handoff.
  bool chainAt(const Pose& pose, const HeldBy& from, const HeldBy& to,
               std::vector<HybridState>* out) const;
  bool transfer(const HybridState& a, const HybridState& b) const;
  const World& ctx_;
  const RegraspStateValidityChecker& states_;
  const RegraspMotionValidator& motions_;
  std::chrono::steady_clock::time_point deadline_;
  bool late() const { return std::chrono::steady_clock::now() > deadline_; }
};

}  // namespace nr
