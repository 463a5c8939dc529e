// Owns checking a transfer, the holder carrying the needle along the straight SE(3) path: its
// samples (MotionPrimitives::transfer) are checked by the one rule of a motion
// (world/motion_check.h). With a partner, a second thread that is idle (the polish's merge, after
// the trees), a long transfer is made and checked in two halves at once, the second on the
// partner's thread and scene query; the half that fails first cancels the other. The halves'
// samples are the whole transfer's (they share the middle one) and each half keeps the rule of a
// motion, so the answer is the whole transfer's.
#pragma once

#include <vector>

#include "core/cancel_token.h"
#include "core/worker_pool.h"
#include "motion/motion_check.h"
#include "motion/motion_primitives.h"

namespace nr {

class TransferChecker {
 public:
  // The second thread: worker 0 of `pool`, asking `query`, which watches `token`.
  struct Partner {
    WorkerPool* pool = nullptr;
    SceneQuery* query = nullptr;
    CancelToken* token = nullptr;
  };
  // A transfer of at least this many steps is checked in halves when there is a partner.
  static constexpr int kHalvedSteps = 32;

  // `query` watches `token` (SceneQuery::setCancel); without a partner, every transfer is
  // checked here, whole.
  TransferChecker(const MotionPrimitives& mp, SceneQuery& query, CancelToken& token,
                  const Partner* partner = nullptr)
      : mp_(mp), query_(query), token_(token), partner_(partner) {}
  // The transfer from `first` to `last` (in MotionPrimitives' canonical order), held by `held`;
  // `ends`: which of them is a problem's end (world/motion_check.h).
  bool check(const Pose& first, const Pose& last, const HeldBy& held, const MotionEnds& ends) const;

 private:
  bool inHalves(const Pose& first, const Pose& last, const HeldBy& held, int steps,
                const MotionEnds& ends) const;
  const MotionPrimitives& mp_;
  SceneQuery& query_;
  CancelToken& token_;
  const Partner* partner_;
  mutable std::vector<WorldSample> samples_[2];  // this thread's, and the partner's half
};

}  // namespace nr
