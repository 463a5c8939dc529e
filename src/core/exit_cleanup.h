// Owns what a process removes when a signal ends it at once (a second SIGINT or SIGTERM): the
// temporaries that are in use now (staged folders, temporary files, locks), each registered while
// it exists. The removal uses async-signal-safe system calls only, so that a signal handler may
// run it; a folder is removed with what it holds, a few levels deep.
#pragma once

#include <string>

namespace nr {

// A temporary registered for as long as it lives; not registered when every slot is taken (the
// unwinding of a first signal removes it all the same).
class ExitCleanup {
 public:
  enum class Kind { kFile, kFolder };
  ExitCleanup(const std::string& path, Kind kind);
  ~ExitCleanup();
  ExitCleanup(const ExitCleanup&) = delete;
  ExitCleanup& operator=(const ExitCleanup&) = delete;
  void release();  // no longer a temporary: committed

  // Removes every registered temporary. Async-signal-safe.
  static void removeAll();

 private:
  int slot_ = -1;
};

}  // namespace nr
