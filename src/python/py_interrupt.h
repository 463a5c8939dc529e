// Owns Ctrl-C during a long call of the module. Python's own SIGINT handler only marks the signal
// for its eval loop, which does not run while C++ plans or executes with the GIL released; so,
// for the call, on the main thread, SIGINT sets a stop flag the pipeline checks, and the call
// then raises KeyboardInterrupt. Elsewhere (a Dask worker's thread, SIGINT ignored) nothing
// changes.
#pragma once

#include <pybind11/pybind11.h>
#include <pythread.h>

#include <atomic>
#include <csignal>

namespace nr::py {

class SigintStop {
 public:
  // Made with the GIL held.
  SigintStop() {
    namespace pyb = pybind11;
    const unsigned long main_id =
        pyb::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
    if (PyThread_get_thread_ident() != main_id) return;
    struct sigaction now {};
    if (sigaction(SIGINT, nullptr, &now) != 0 || now.sa_handler == SIG_IGN) return;
    flag().store(false);
    struct sigaction ours {};
    ours.sa_handler = [](int) { flag().store(true); };
    sigemptyset(&ours.sa_mask);
    ours.sa_flags = SA_RESTART;
    installed_ = sigaction(SIGINT, &ours, &previous_) == 0;
  }
  ~SigintStop() {
    if (installed_) sigaction(SIGINT, &previous_, nullptr);
  }
  SigintStop(const SigintStop&) = delete;
  SigintStop& operator=(const SigintStop&) = delete;
  // What the pipeline checks: null when Ctrl-C is left as it was.
  const std::atomic<bool>* stop() const { return installed_ ? &flag() : nullptr; }

 private:
  static std::atomic<bool>& flag() {
    static std::atomic<bool> f{false};
    return f;
  }
  struct sigaction previous_ {};
  bool installed_ = false;
};

}  // namespace nr::py
