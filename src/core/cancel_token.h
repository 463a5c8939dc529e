// Owns a flag that ends one thread's work early: while it is set, that thread's validity checks
// answer "invalid" and its scene queries answer "collides" at once, so a thread whose work has
// become moot (another thread connected the trees, found the way, or a half of a motion failed)
// stops within one query instead of one motion check. Each thread of a solve owns one, bound to
// its checks and its query once; whoever hands the thread a job re-arms it, and whoever makes
// the job moot cancels it. What a check concludes while its token is set is not an answer: the
// caller drops it.
#pragma once

#include <atomic>

namespace nr {

class CancelToken {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_release); }
  void reset() { cancelled_.store(false, std::memory_order_release); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace nr
