#include "planning/helper_threads.h"

#include <chrono>

namespace nr {

HelperThreads::HelperThreads(int count) {
  try {
    for (int i = 0; i < count; ++i) {
      workers_.push_back(std::make_unique<Worker>());
      Worker& w = *workers_.back();
      w.thread = std::thread([&w] { loop(w); });
    }
  } catch (...) {
    stop();  // the threads started so far
    throw;
  }
}

HelperThreads::~HelperThreads() { stop(); }

void HelperThreads::stop() {
  for (auto& w : workers_) {
    if (!w->thread.joinable()) continue;
    {
      std::lock_guard<std::mutex> lock(w->mutex);
      w->quit = true;
    }
    w->wake.notify_one();
    w->thread.join();
  }
}

namespace {

// A solve's next job often follows within a fraction of a millisecond (the polish tests one
// candidate list after another), and a helper's job ends soon after the first thread asks it
// to: both sides look a while before sleeping, as waking a sleeping thread costs tens of
// microseconds.
template <typename Ready>
void spinUntil(Ready ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
  while (!ready() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
}

}  // namespace

void HelperThreads::loop(Worker& w) {
  for (;;) {
    spinUntil([&w] { return w.posted.load(std::memory_order_acquire); });
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(w.mutex);
      w.wake.wait(lock, [&w] { return w.posted.load() || w.quit || w.woken; });
      w.woken = false;
      if (!w.posted.load()) {
        if (w.quit) return;  // nothing left to run
        continue;            // woken ahead of a job: look for it a while
      }
      job = std::move(w.job);
      w.posted = false;
    }
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(w.mutex);
      w.error = error;
      w.busy = false;
    }
    w.done.notify_all();
  }
}

void HelperThreads::start(int i, std::function<void()> job) {
  Worker& w = *workers_.at(static_cast<size_t>(i));
  {
    std::unique_lock<std::mutex> lock(w.mutex);
    w.done.wait(lock, [&w] { return !w.busy.load(); });
    w.error = nullptr;
    w.job = std::move(job);
    w.busy = true;
    w.posted.store(true, std::memory_order_release);
  }
  w.wake.notify_one();
}

void HelperThreads::wake(int i) {
  Worker& w = *workers_.at(static_cast<size_t>(i));
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    w.woken = true;
  }
  w.wake.notify_one();
}

void HelperThreads::wait(int i) {
  Worker& w = *workers_.at(static_cast<size_t>(i));
  spinUntil([&w] { return !w.busy.load(std::memory_order_acquire); });
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(w.mutex);
    w.done.wait(lock, [&w] { return !w.busy.load(); });
    std::swap(error, w.error);
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace nr
