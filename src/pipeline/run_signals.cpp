#include "pipeline/run_signals.h"

#include <csignal>

#include "core/exit_cleanup.h"

namespace nr {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "a signal handler may only touch lock-free atomics");

extern "C" void onStopSignal(int sig) {
  if (g_stop.load()) {
    // The second: the process ends at once, as the signal's default does, with its temporaries
    // removed first.
    ExitCleanup::removeAll();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);  // before the stop: whoever sees the stop reads which signal it was
  g_stop.store(true);
}

}  // namespace

void installRunSignals() {
  struct sigaction stop {};
  stop.sa_handler = onStopSignal;
  sigemptyset(&stop.sa_mask);
  stop.sa_flags = SA_RESTART;
  // A closed terminal (SIGHUP) stops a run as SIGTERM does.
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &stop, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

const std::atomic<bool>& stopRequested() { return g_stop; }
const std::atomic<int>& stopSignal() { return g_signal; }

}  // namespace nr
