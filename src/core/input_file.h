// Owns reading the files a user names (problems, plans, scenes and what a scene refers to):
// only regular files, at most kMaxInputBytes, opened without blocking, so that a device, a FIFO,
// a folder or a huge file is refused with a reason instead of hanging or filling memory.
#pragma once

#include <cstddef>
#include <string>

namespace nr {

inline constexpr size_t kMaxInputBytes = size_t{64} << 20;  // 64 MiB

// Why `path` names no file at all ("" when it does): it is empty, or holds a NUL, where the
// system would cut it short and open another file than the one named. For inputs and outputs.
std::string pathNameProblem(const std::string& path);
// Why `path` cannot be read as an input file ("" when it can): empty or holding a NUL, missing,
// unreadable, not a regular file (a symbolic link is followed), or larger than `max_bytes`.
std::string inputFileProblem(const std::string& path, size_t max_bytes = kMaxInputBytes);
// The whole file; throws InputError(path, "", reason) for the reasons above.
std::string readInputFile(const std::string& path, size_t max_bytes = kMaxInputBytes);

}  // namespace nr
