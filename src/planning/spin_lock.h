// Owns mutual exclusion for the planner threads' shortest critical sections: a fraction of a
// microsecond, entered tens of thousands of times in a solve by two threads at once (the direct
// search's shared pose generator). A contended std::mutex puts the waiter to sleep in the kernel
// (a futex wait), and waking it costs tens of microseconds here, a hundred times the section.
// This lock waits awake: it spins briefly, then yields the core, so that a holder that was
// descheduled (more threads than cores) is not kept off it.
#pragma once

#include <atomic>
#include <thread>

namespace nr {

class SpinLock {
 public:
  void lock() noexcept {
    for (;;) {
      if (!locked_.exchange(true, std::memory_order_acquire)) return;
      // Wait on a plain load (the cache line stays shared while it is held).
      for (int spins = 0; locked_.load(std::memory_order_relaxed); ++spins) {
        if (spins >= kSpinsBeforeYield)
          std::this_thread::yield();
        else
          pause();
      }
    }
  }
  bool try_lock() noexcept { return !locked_.exchange(true, std::memory_order_acquire); }
  void unlock() noexcept { locked_.store(false, std::memory_order_release); }

 private:
  static void pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();  // tells the processor this is a spin-wait
#endif
  }
  // A few microseconds of spinning: longer than a section, shorter than a time slice.
  static constexpr int kSpinsBeforeYield = 256;
  std::atomic<bool> locked_{false};
};

}  // namespace nr
