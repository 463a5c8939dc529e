// Owns writing a file whole or not at all: write to a temporary name beside the target, then
// rename over it on commit(); a writer that is destroyed without commit() removes its temp file.
// What the system refuses (a full disk, a read-only folder) is an EnvironmentError that names
// the file and gives the system's reason.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/exit_cleanup.h"

namespace nr {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Unique in this process and among processes: "<path>.tmp.<pid>.<n>".
  const std::string& tempPath() const { return temp_; }
  void commit();  // throws EnvironmentError when the rename fails

 private:
  std::string path_, temp_;
  ExitCleanup cleanup_;  // the temp file, removed if a signal ends the process at once
  bool committed_ = false;
};

// Writes text whole or not at all. Throws EnvironmentError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& text);

// Why an output may not be renamed onto `path` ("" when it may): it exists and is not a regular
// file (a folder, a device such as /dev/null, a FIFO, a socket, a symbolic link), which the
// rename would replace. AtomicFile::commit() asks it again and throws InputError.
std::string replaceableProblem(const std::string& path);
// Whether an errno value is the system refusing (a read-only or full file system, no inodes left,
// a quota, an I/O error) rather than the user naming the wrong place: EnvironmentError, exit 5.
bool systemRefused(int error_number);

// Why a file could not be made at `path` ("" when it can): replaceableProblem, its folder is
// missing or not writable. Probed with a temporary file of a unique name beside it, removed at
// once: no file of the user's is opened. What the system refuses (systemRefused) is thrown as
// EnvironmentError.
std::string unwritableFileProblem(const std::string& path);
// Why files cannot be made in folder `dir` ("" when they can), after making it and its parents;
// what the system refuses is thrown as EnvironmentError.
std::string unwritableFolderProblem(const std::string& dir);

// The folders missing on the way to `dir`, outermost first, noted before an output's folder is
// made: removed, innermost first and only while empty, unless keep() is called, so that a run
// that ends otherwise (a stop, an error) leaves no folder of its own making.
class MadeFolders {
 public:
  explicit MadeFolders(const std::string& dir);
  ~MadeFolders();
  MadeFolders(const MadeFolders&) = delete;
  MadeFolders& operator=(const MadeFolders&) = delete;
  void keep() { missing_.clear(); }

 private:
  std::vector<std::string> missing_;
};

}  // namespace nr
