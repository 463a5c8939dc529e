#include "core/worker_pool.h"

#include <stdexcept>

namespace nr {

WorkerPool::WorkerPool(int workers) {
  for (int i = 0; i < workers; ++i) {
    workers_.push_back(std::make_unique<Worker>());
    Worker& w = *workers_.back();
    w.thread = std::thread([&w] { loop(w); });
  }
}

WorkerPool::~WorkerPool() {
  for (auto& w : workers_) {
    {
      std::lock_guard<std::mutex> lock(w->mutex);
      w->quit = true;
    }
    w->wake.notify_one();
    w->thread.join();
  }
}

void WorkerPool::loop(Worker& w) {
  std::unique_lock<std::mutex> lock(w.mutex);
  for (;;) {
    w.wake.wait(lock, [&w] { return w.busy || w.quit; });
    if (!w.busy) return;
    lock.unlock();
    w.job();  // never throws: run() wraps every job
    lock.lock();
    w.job = nullptr;
    w.busy = false;
    w.done.notify_all();
  }
}

void WorkerPool::run(int n, const std::function<void(int)>& job,
                     const std::function<void()>& on_error) {
  if (n > workers() + 1) throw std::invalid_argument("WorkerPool::run: more jobs than threads");
  std::mutex error_mutex;
  std::exception_ptr error;
  auto guarded = [&](int i) {
    try {
      job(i);
    } catch (...) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
      if (on_error) on_error();
    }
  };
  for (int i = 1; i < n; ++i) {
    Worker& w = *workers_[static_cast<size_t>(i - 1)];
    {
      std::lock_guard<std::mutex> lock(w.mutex);
      w.job = [&guarded, i] { guarded(i); };
      w.busy = true;
    }
    w.wake.notify_one();
  }
  if (n > 0) guarded(0);
  for (int i = 1; i < n; ++i) {
    Worker& w = *workers_[static_cast<size_t>(i - 1)];
    std::unique_lock<std::mutex> lock(w.mutex);
    w.done.wait(lock, [&w] { return !w.busy; });
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace nr
