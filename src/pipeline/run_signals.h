// Owns how a tool's process answers signals, set once by its main(): the first SIGINT, SIGTERM or
// SIGHUP asks the run to stop (it unwinds at its next check, removing its temporaries, and the
// tool exits 128 + the signal); a second ends the process at once, after removing the temporaries
// in use (core/exit_cleanup.h). SIGPIPE and SIGXFSZ are ignored,
// so that a helper program that died or a file-size limit is an error the run reports with its
// reason, not a signal that kills it.
#pragma once

#include <atomic>

namespace nr {

void installRunSignals();
// Set by the first SIGINT, SIGTERM or SIGHUP.
const std::atomic<bool>& stopRequested();
// Which signal asked (0: none).
const std::atomic<int>& stopSignal();

}  // namespace nr
