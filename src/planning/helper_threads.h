// Owns a planner's helper threads. They live as long as the planner, so that a solve of a few
// milliseconds hands its work to threads that are already running: starting a thread costs
// some 50 us here, and a solve asks its helpers many times (to grow the trees, to test the
// polish's candidates, to search for fewer handoffs). One job at a time per helper.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace nr {

class HelperThreads {
 public:
  explicit HelperThreads(int count);
  // Waits for the jobs under way, then ends the threads.
  ~HelperThreads();
  HelperThreads(const HelperThreads&) = delete;
  HelperThreads& operator=(const HelperThreads&) = delete;

  int size() const { return static_cast<int>(workers_.size()); }
  // Runs `job` on helper i. A job still running there is waited for first (and what it threw
  // is dropped: wait() is where errors are reported).
  void start(int i, std::function<void()> job);
  // Returns once helper i has no job; rethrows what its last job threw, once.
  void wait(int i);
  // Wakes helper i ahead of a job, without waiting for it: for a while after it wakes, a job
  // started there is picked up by a spinning thread rather than a sleeping one.
  void wake(int i);

 private:
  struct Worker {
    std::mutex mutex;
    std::condition_variable wake, done;
    std::function<void()> job;
    bool quit = false;
    bool woken = false;  // asked to look for a job a while
    // Read while spinning, without the lock; written under it.
    std::atomic<bool> posted{false}, busy{false};
    std::exception_ptr error;
    std::thread thread;
  };
  static void loop(Worker& w);
  void stop();
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace nr
