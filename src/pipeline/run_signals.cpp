#include "pipeline/run_signals.h"

#include <csignal>

namespace nr {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "a signal handler may only touch lock-free atomics");

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

}  // namespace

void installRunSignals() {
  struct sigaction stop {};
  stop.sa_handler = onStopSignal;
  sigemptyset(&stop.sa_mask);
  // One-shot: the handler is reset to the default as it runs, so a second signal ends at once.
  stop.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

const std::atomic<bool>& stopRequested() { return g_stop; }
const std::atomic<int>& stopSignal() { return g_signal; }

}  // namespace nr
