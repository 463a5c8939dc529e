// Owns the two ways a run ends that are neither bad input nor a bug: the environment refused
// what the run needed (a full disk, a read-only folder, a helper program that failed), which
// the tools report with the system's reason and exit status 5; and a stop asked for by a signal
// (SIGINT, SIGTERM), which unwinds the run so that every temporary is removed on the way out.
#pragma once

#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

namespace nr {

class EnvironmentError : public std::runtime_error {
 public:
  explicit EnvironmentError(const std::string& what) : std::runtime_error(what) {}
  // "could not write PATH: No space left on device", the reason from an errno value.
  static EnvironmentError writing(const std::string& path, int error_number) {
    return EnvironmentError("could not write " + path + ": " + std::strerror(error_number));
  }
};

// Not a runtime_error: a handler that copes with failures of its own work (a video that stops)
// must not swallow a stop.
class Interrupted : public std::exception {
 public:
  const char* what() const noexcept override { return "interrupted"; }
};

}  // namespace nr
