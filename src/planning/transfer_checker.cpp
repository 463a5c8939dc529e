#include "planning/transfer_checker.h"

namespace nr {

bool TransferChecker::check(const Pose& first, const Pose& last, const HeldBy& held,
                            const MotionEnds& ends) const {
  if (partner_) {
    const int steps = mp_.transferSteps(first, last);
    if (steps >= kHalvedSteps) return inHalves(first, last, held, steps, ends);
  }
  std::vector<WorldSample>& samples = samples_[0];
  samples.clear();
  if (mp_.transfer(first, last, held, &samples) != MotionFailure::kNone) return false;
  return checkMotion(mp_.world(), query_, samples, false, ends).ok;
}

bool TransferChecker::inHalves(const Pose& first, const Pose& last, const HeldBy& held, int steps,
                               const MotionEnds& ends) const {
  const int middle = steps / 2;
  CancelToken& other = *partner_->token;
  other.reset();  // the partner's last job may have ended cancelled
  // Half k: samples `from` .. `to`, made and checked on its thread's query, which watches `mine`;
  // a half that fails cancels the other's.
  bool ok[2] = {false, false};
  auto half = [&](int k) {
    const int from = k == 0 ? 0 : middle, to = k == 0 ? middle : steps;
    SceneQuery& query = k == 0 ? query_ : *partner_->query;
    CancelToken& mine = k == 0 ? token_ : other;
    const MotionEnds half_ends{k == 0 && ends.first, k == 1 && ends.last};
    std::vector<WorldSample>& samples = samples_[k];
    samples.clear();
    ok[k] =
        mp_.transferPart(first, last, held, from, to, &samples, &mine) == MotionFailure::kNone &&
        checkMotion(mp_.world(), query, samples, false, half_ends).ok;
    if (!ok[k]) (k == 0 ? other : token_).cancel();
  };
  partner_->pool->run(2, half, [&] {
    token_.cancel();
    other.cancel();
  });
  // Both halves have ended: this thread's checks go on (its query answers again).
  token_.reset();
  other.reset();
  return ok[0] && ok[1];
}

}  // namespace nr
